#pragma once
// The PINN's training dataset (paper Sec. IV-B; docs/data.md): simulated trots under
// payloads drawn uniformly, generated in parallel and deterministically.
//
// Per instance i (of `instances`), attempt a (0, then 1, 2, … after falls):
//   payload   m_p ~ U[payload.mass], CoM offset x, y ~ U[payload.com_offset_xy], z fixed,
//             from the stream (seed, i): the same for every attempt, so replacing a fallen
//             attempt keeps the payload distribution uniform;
//   commands  yaw₀, forward speed, height, pitch ~ U[ranges], pushes (count, force, duration,
//             one per equal slot of the recorded window), from the stream (seed, i, a); with
//             excitation.speed_interval, new speeds ~ U[speed] every U[speed_interval] s of the
//             trot (their own stream);
//   dither    with excitation.force_dither: a band-limited random force d (ForceDither, its own
//             stream (seed, i, a)) added during the record to the commanded force of every leg
//             the controller has in stance and in contact, as joint efforts −J_Fᵀ d (the leg
//             controller's stance law); the recorded u_cmd includes it;
//   run       a fresh robot standing at heading yaw₀ with the payload → identification phase
//             (OPI: control::IdentificationController until its identifier is done; or the
//             truth) → the trotting controller (experiments::make_controller, its model given
//             ω̂, the truth or nothing per controller.mass_model) → `duration` s recorded at
//             `sample_rate` from the first tick the controller reports tracking.
//   A fall (experiments' criteria: height, tilt, torso contact, divergence) discards the
//   attempt; it is logged and the next attempt runs, up to replacement.max_attempts.
//
// Determinism: each instance depends only on (config, i, a); workers (one Simulator and
// controller each) share nothing; the file is written in index order by one thread and has
// no timestamps. The same configuration gives byte-identical files for any thread count,
// and merging the shards of a run gives the unsharded file byte for byte.
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dynamics/srb_model.hpp"
#include "experiments/force_dither.hpp"
#include "experiments/scenario.hpp"
#include "pinn/dataset.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

struct Range {
  double lo = 0.0, hi = 0.0;  // closed interval, lo ≤ hi
  double at(double u) const { return lo + (hi - lo) * u; }  // u ∈ [0, 1)
};

struct DatagenPayloadConfig {
  Range mass_kg{25.0, 100.0};         // kg, uniform (paper: 25–100)
  Range com_offset_xy_m{-0.05, 0.05};  // m, x and y of the CoM offset, torso frame, uniform each
  double com_offset_z_m = 0.0;        // m, height of the payload CoM above the torso origin
};

struct DatagenIdentificationConfig {
  // opi: the paper's OPI phase (control::IdentificationController); truth: ω̂ = ω (an oracle,
  // e.g. for ablations or when OPI is not the subject).
  std::string method = "opi";
  double max_time = 3.0;  // s, longest identification phase (opi)
};

struct DatagenControllerConfig {
  std::string name = "cmpc";  // a controller experiments::make_controller provides
  // What the trotting controller's model knows of the payload: nominal (nothing), estimate
  // (the identified ω̂, as an adaptive controller would) or true (the simulator's payload).
  std::string mass_model = "estimate";
  // The controller's settings: `recording` — the untuned in-class settings that recorded the
  // shipped datasets (cmpc without the CoM footholds; docs/data.md); `tuned` — the scenario
  // runner's tuned defaults (docs/tuning.md), to record data under the controllers as they run.
  std::string defaults = "recording";
};

struct ExcitationConfig {
  Range yaw_rad{2.95, 2.95};      // rad, initial heading (paper: 2.95)
  Range speed_mps{0.0, 0.3};      // m/s, forward speed command of the trot
  // s between in-episode speed commands, each drawn from speed_mps; [0, 0]: one speed per instance
  Range speed_interval_s{0.0, 0.0};
  Range height_m{0.36, 0.40};     // m, base height command
  Range pitch_rad{-0.10, 0.0};    // rad, pitch command
  int pushes = 2;                 // pushes per instance, ≥ 0, one per equal slot of the record
  Range push_force_N{40.0, 120.0};   // N, horizontal magnitude (direction uniform)
  Range push_duration_s{0.1, 0.2};   // s
  double push_margin_s = 1.0;     // s, no push in the first and last margin of the record
  ForceDitherConfig force_dither;  // random stance-force dither during the record; default off
};

struct DatagenConfig {
  std::string file;                // the YAML it was read from
  std::string robot;               // MJCF path as written in the file
  std::string robot_path;          // resolved path (exists)
  std::int64_t seed = 1;           // ≥ 0
  int instances = 100;             // ≥ 1 (paper: 100)
  double duration = 10.0;          // s recorded per instance (paper: 10)
  double sample_rate = 100.0;      // Hz (paper: 100); must divide the 1 kHz control rate
  DatagenPayloadConfig payload;
  DatagenIdentificationConfig identification;
  DatagenControllerConfig controller;
  GaitConfig gait;                 // the trot
  ExcitationConfig excitation;
  int max_attempts = 10;           // per instance, ≥ 1 (replacement.max_attempts)
  double fall_height_fraction = 0.5;  // fell if base height < this × commanded height
  double fall_tilt_rad = 0.8;         // fell if |roll| or |pitch| > this
  double start_timeout = 5.0;      // s, longest wait for the controller to start tracking

  // Throws InputError(file, "<key>", "expected …, got …").
  void validate() const;
  // Canonical YAML of every setting (stored in the dataset; equal strings ⇔ same settings).
  std::string to_yaml() const;
};

// Reads and validates a datagen configuration (docs/data.md). Unknown keys are errors.
DatagenConfig load_datagen_config(const std::string& file);
DatagenConfig parse_datagen_config(const ConfigNode& root);

// One attempt's draw.
struct InstanceDraw {
  std::int64_t index = 0, attempt = 0;
  std::int64_t seed = 0;          // the attempt's seed (from config seed, index, attempt), 63 bits
  PayloadConfig payload;          // truth (mass, CoM offset; default box inertia)
  double yaw0 = 0.0, speed = 0.0, height = 0.0, pitch = 0.0;
  // New speed commands at times after the trot start (excitation.speed_interval), from the
  // stream (seed, index, attempt, "sped"): the other draws do not depend on them.
  std::vector<locomotion::SpeedChange> speed_changes;
  std::vector<pinn::PushRecord> pushes;  // times relative to the record start
};
InstanceDraw draw_instance(const DatagenConfig& config, std::int64_t index, std::int64_t attempt);

// How much of the commanded force variation the dither is, over the sample intervals on
// which a leg had the dither applied for the whole interval, per world axis x, y, z. With d̄
// and c̄ the interval means of the dither and of the controller's own command (u_cmd − d̄),
// deviations are taken from each (instance, leg)'s mean, so the payload and the legs' shares
// of the weight do not count as variation. Sums, so that instances pool.
struct DitherStats {
  std::int64_t intervals = 0;        // leg-intervals counted
  Vec3 m2_d = Vec3::Zero();          // N², Σ (d̄ − mean)²
  Vec3 m2_c = Vec3::Zero();          // N², Σ (c̄ − mean)² of the controller's own command
  Vec3 m2_cd = Vec3::Zero();         // N², Σ (c̄ − mean)(d̄ − mean): the controller's reaction
  std::int64_t changes = 0;          // leg-interval pairs (consecutive, both counted)
  Vec3 sum_dd2 = Vec3::Zero(), sum_dc2 = Vec3::Zero();  // Σ (Δd̄)², Σ (Δc̄)² over 1 / sample_rate
  std::int64_t ticks = 0, saturated_ticks = 0;  // dithered leg-ticks; of them with an effort limit hit
  void add(const DitherStats& o);
  // {intervals, sigma_dither_N, sigma_controller_N, sigma_command_N (of u_cmd = c + d),
  //  correlation (of c and d), variance_share, rms_change_dither_N, rms_change_controller_N,
  //  saturated_fraction}: σ = sqrt(m2 / intervals), share = var(d) / var(c + d) per axis, RMS
  //  of the changes over one sample interval.
  nlohmann::json to_json() const;
};

struct InstanceOutcome {
  bool fell = false;
  double fell_time_s = -1.0;   // s, simulation time of the fall
  std::string fell_phase;      // "identification" | "locomotion"
  pinn::InstanceRecord record;  // complete if !fell
  double sim_time_s = 0.0;     // s simulated (identification included)
  double wall_time_s = 0.0;    // s of wall clock
  // (n × 12) N, world: the dither's part of record.u_cmd, mean over each interval (empty
  // without a dither; not stored in the dataset).
  std::vector<double> u_dither;
  DitherStats dither;
};

// Runs one attempt on `simulator` (reset by the call; its model must be config.robot_path).
// Throws InputError for a controller the build does not provide or a controller that never
// starts tracking. `progress(f)`, if set, is called now and then with the fraction done.
InstanceOutcome simulate_instance(const DatagenConfig& config, const InstanceDraw& draw, sim::Simulator& simulator,
                                  const std::function<void(double)>& progress = {});

// "i/n" of --shard: this run does the instances i, i + n, i + 2n, …
struct Shard {
  int index = 0, count = 1;
};
// Throws InputError("", "--shard", "expected i/n with 0 <= i < n, got '…'").
Shard parse_shard(const std::string& text);

struct DatagenOptions {
  std::string out;            // the .h5 written (atomically)
  std::string metrics_out;    // metrics JSON; empty: beside `out` (D.h5 → D.metrics.json)
  int threads = 0;            // worker threads, 0: the hardware's concurrency
  Shard shard;
  bool progress = true;       // progress bar / lines on stderr
  bool log_falls = true;      // one stderr line per fallen attempt
};

// metrics_out of the options, or `out` with .h5 replaced by .metrics.json.
std::string metrics_path(const std::string& out, const std::string& metrics_out);

struct DatagenResult {
  nlohmann::json metrics;     // what the metrics JSON holds
  std::int64_t instances = 0, replaced = 0;
  double wall_time_s = 0.0;
};

// Generates the shard's instances and writes options.out and the metrics JSON. Throws
// InputError for bad options or configuration, std::runtime_error if an instance falls in
// all its attempts (nothing is written then).
DatagenResult generate_dataset(const DatagenConfig& config, const DatagenOptions& options);

// Merges shard files of one run into `out` (atomically) and its metrics JSON; with every
// shard given, the result is byte-identical to the unsharded file. Throws InputError for
// missing files, foreign layouts, mixed configurations, duplicate or missing instances.
nlohmann::json merge_datasets(const std::vector<std::string>& inputs, const std::string& out,
                              const std::string& metrics_out = "");

// How well a physics model explains training pairs: the RMS over the pairs of the error of
// the model's prediction (one RK4 step over T with the pair's u, r_c and ω̂ held) against the
// label x(T), per state block, beside the RMS change of that block over the windows (the
// error of predicting no change).
struct PairResidual {
  std::size_t pairs = 0;
  Vec4 rms_error = Vec4::Zero();   // of ‖x̂(T) − x(T)‖ per block [p m, Θ rad, v m/s, ω rad/s]
  Vec4 rms_change = Vec4::Zero();  // of ‖x(T) − x₀‖ per block, same units
};
// `payload` composite: each pair's prediction uses the composite body of `model`'s robot and
// the pair's m̂_p = w[0] at r_p (needs TrainingPairs::r_p); paper: `model` with ω̂ = w.
PairResidual pair_model_residual(const pinn::TrainingPairs& pairs, const dynamics::SrbModel& model,
                                 const dynamics::PayloadPhysics& payload = {});

// `pinnpc data check`: the SRB model's residual on the pairs of every instance of `dataset`
// for each input source (commanded, measured), hold (mean, start) and window length; writes
// OUT/metrics.json. `robot_mjcf` gives the nominal robot parameters (empty: the dataset's
// robot, resolved from the working directory); `payload` how the identified payload enters
// the model (paper: ω̂; composite: the composite body of m̂_p and r̂_p). Throws InputError
// for bad input.
nlohmann::json check_dataset(const std::string& dataset, const std::string& out_dir, const std::vector<int>& windows,
                             bool gyroscopic, const std::string& robot_mjcf = "",
                             const dynamics::PayloadPhysics& payload = {});

}  // namespace pinnpc::experiments
