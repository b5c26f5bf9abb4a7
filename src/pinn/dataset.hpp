#pragma once
// The training dataset (docs/data.md): one HDF5 file of simulated instances (one group per
// instance, 100 Hz records of a trot under a payload), its writer and reader, the extraction
// of the PINN's training pairs ({x₀, u, r_c, T, ω̂}, x(T)) and the split by instance.
//
// Conventions (docs/design.md): x = [p_W (3) m, Θ = roll, pitch, yaw (3) rad, v_W (3) m/s,
// ω_W (3) rad/s] of the torso frame origin; yaw is unwrapped (continuous within an
// instance). u and the measured forces: ground reaction forces on the robot at the feet
// LF, RF, LH, RH, world, N. r_c: foot contact points minus the base origin, world, m.
// ω = [m_p kg, p (3) rad/s²] with p = I_W⁻¹ (r_p × m_p g) at the sample's attitude.
//
// Sample k is taken at the control tick t_k = record_start + k / sample_rate. Per-interval
// quantities (u_cmd, F_meas, tau) are means over the interval [t_k, t_{k+1}) that follows
// the sample; states, feet, joints and flags are those at t_k.
#include <cstdint>
#include <string>
#include <vector>

#include "common/types.hpp"
#include "pinn/h5.hpp"
#include "pinn/training_pairs.hpp"

namespace pinnpc::pinn {

inline constexpr const char* kDatasetFormat = "pinnpc-dataset";  // root attribute `format`
inline constexpr std::int64_t kDatasetFormatVersion = 1;          // root attribute `format_version`

// File-level description (root attributes). Identical in every shard of one dataset
// except shard_index.
struct DatasetHeader {
  std::string generator = "pinnpc datagen";  // the program that wrote the file
  std::string config_yaml;      // the generating configuration, canonical YAML (see datagen)
  std::string config_file;      // the configuration file it was read from, as given
  std::int64_t seed = 1;        // the configuration's seed
  std::int64_t instances_total = 0;  // instances of the complete dataset (all shards), ≥ 0
  std::int64_t shard_index = 0;      // this file's shard i of shard_count (0 of 1: complete)
  std::int64_t shard_count = 1;      // ≥ 1
  double sample_rate_hz = 100.0;     // Hz, > 0
  std::string robot;            // MJCF path as given in the configuration
  std::string controller;       // the trotting controller
  std::string identification;   // how ω̂ was obtained (the identification method)
  // Throws InputError(file, "<field>", "expected …, got …").
  void validate(const std::string& file) const;
};

// A push applied to the torso during the instance (simulator time).
struct PushRecord {
  double time_s = 0.0;          // s, start (simulation time)
  double duration_s = 0.0;      // s
  Vec3 force_W = Vec3::Zero();  // N, world, at the torso origin
};

// Column counts of the per-sample series (row-major, samples() rows each).
inline constexpr int kFlagCols = kNumLegs;  // contact, stance
inline constexpr int kPayloadCols = kPayloadDim;

// One instance: its draw, payload truth and estimate, and its 100 Hz records.
struct InstanceRecord {
  std::int64_t index = 0;        // instance index in the complete dataset, ≥ 0
  std::int64_t seed = 0;         // the seed this attempt was drawn and simulated with, ≥ 0
  std::int64_t attempt = 0;      // 0: first draw; a: a earlier draws of this index fell
  double payload_mass_kg = 0.0;  // kg, truth
  Vec3 payload_com_offset_m = Vec3::Zero();  // m, truth, payload CoM minus torso origin, torso frame
  double mass_est_kg = 0.0;      // kg, identified m̂_p
  Vec3 offset_est_m = Vec3::Zero();  // m, identified CoM offset, torso frame
  double identification_time_s = 0.0;  // s, duration of the identification phase
  double yaw0_rad = 0.0;         // rad, initial heading
  double speed_mps = 0.0;        // m/s, commanded forward speed of the trot
  double height_m = 0.0;         // m, commanded base height
  double pitch_rad = 0.0;        // rad, commanded pitch
  double record_start_s = 0.0;   // s, simulation time of sample 0
  // The instance's gait (stand | trot | pace | bound | walk) when its dataset draws among several
  // (datagen `gaits:`); empty — and no attribute — for a one-gait dataset (its config names it).
  std::string gait;
  std::vector<PushRecord> pushes;

  std::vector<double> t;         // (n) s, simulation time of each sample
  std::vector<double> x;         // (n × 12) truth state at t_k
  std::vector<double> x_ref;     // (n × 12) the controller's reference at t_k
  std::vector<double> u_cmd;     // (n × 12) N, world: commanded foot forces, mean over [t_k, t_{k+1})
  std::vector<double> F_meas;    // (n × 12) N, world: simulator contact forces, mean over [t_k, t_{k+1})
  std::vector<double> r_c;       // (n × 12) m, world: foot contact point minus base origin at t_k
  std::vector<double> q;         // (n × 12) rad | m, joint positions at t_k
  std::vector<double> qd;        // (n × 12) rad/s | m/s, joint velocities at t_k
  std::vector<double> tau;       // (n × 12) N·m | N, applied joint efforts, mean over [t_k, t_{k+1})
  std::vector<double> w_est;     // (n × 4) ω̂ = [m̂_p, p̂] at the attitude of t_k
  std::vector<double> w_true;    // (n × 4) truth ω at the attitude of t_k
  std::vector<std::int64_t> contact;  // (n × 4) measured foot contact (0/1) at t_k
  std::vector<std::int64_t> stance;   // (n × 4) planned stance (0/1) at t_k

  std::size_t samples() const { return t.size(); }
  // Sizes every series for n samples (values zero).
  void resize(std::size_t n);
  // Throws InputError(file, group, "expected …, got …") if a series' size disagrees with t or
  // a value is not finite.
  void check(const std::string& file, const std::string& group) const;
};

// Attributes of an instance (what the split and summaries need, without the series).
struct InstanceSummary {
  std::int64_t index = 0;
  std::int64_t attempt = 0;
  std::int64_t samples = 0;
  double payload_mass_kg = 0.0;
  Vec3 payload_com_offset_m = Vec3::Zero();
  double mass_est_kg = 0.0;
  Vec3 offset_est_m = Vec3::Zero();
};

// Name of an instance's group: "instance_00042" (index zero-padded to 5 digits).
std::string instance_group_name(std::int64_t index);

// Streams instances into a new file (not atomic by itself: write to a temporary path inside
// common/file_util.hpp write_atomic_with). Instances must be appended in increasing index
// order; close() writes the root attributes (header, instance count, replaced count).
class DatasetWriter {
 public:
  // Creates `path` (truncating it). Validates the header (throws InputError).
  DatasetWriter(const std::string& path, const DatasetHeader& header);
  // Writes one instance group (checks the record; throws InputError).
  void append(const InstanceRecord& record);
  // Root attributes, flush and close (throws InputError).
  void close();
  std::int64_t instances() const { return count_; }

 private:
  h5::File file_;
  DatasetHeader header_;
  std::int64_t count_ = 0, replaced_ = 0, last_index_ = -1;
};

// Reads a dataset file. Opening validates the format, the version and every instance's
// attributes (throws InputError naming the file and the object: "file not found",
// "expected format 'pinnpc-dataset'", "expected format_version 1, got 2 (written by an
// incompatible version)", ...). Series are read on demand.
class DatasetReader {
 public:
  explicit DatasetReader(const std::string& path);

  const std::string& path() const { return path_; }
  const DatasetHeader& header() const { return header_; }
  std::size_t size() const { return summaries_.size(); }  // instances in this file
  // Per instance, in increasing index order.
  const std::vector<InstanceSummary>& summaries() const { return summaries_; }
  // Reads instance `i` (position in summaries(), not its index); checks its layout.
  InstanceRecord read(std::size_t i) const;
  // Reads the instance with dataset index `index` (throws InputError if absent).
  InstanceRecord read_index(std::int64_t index) const;

 private:
  std::string path_;
  h5::File file_;
  DatasetHeader header_;
  std::vector<InstanceSummary> summaries_;
};

// Which recorded forces a pair's u is built from.
enum class PairInput {
  commanded,  // u_cmd: what the controller asked for (what the NMPC outputs)
  measured,   // F_meas: the simulator's contact forces (what acted on the robot)
};

// How the forces of the window's intervals are reduced to the one u held over T.
enum class PairHold {
  mean,   // mean over the window's intervals: the constant force with the same impulse
  start,  // the first interval's force (the command at the window start)
};

struct PairSettings {
  // Window lengths in samples: T = k / sample_rate for each k (≥ 1). With 100 Hz records
  // {1, 2, 3} gives T = 0.01, 0.02, 0.03 s: the PINN's time input up to the NMPC's step.
  std::vector<int> window_samples = {1, 2, 3};
  int stride = 1;                        // samples between successive window starts, ≥ 1
  PairInput input = PairInput::commanded;  // source of u
  PairHold hold = PairHold::mean;          // reduction of u over the window
  // Skip windows that overlap a push: its force is not among the inputs, so such a pair's
  // label is not a function of them (docs/data.md).
  bool exclude_pushes = true;
  // Throws InputError("", "pairs.<field>", "expected …, got …").
  void validate() const;
};

const char* to_string(PairInput v);
const char* to_string(PairHold v);

// Appends the pairs of one instance to `out`: for each window length k and each start
// s = 0, stride, … with s + k < n (and [t_s, t_{s+k}) clear of pushes if exclude_pushes):
// x₀ = x[s], u = the held force (PairSettings), r_c = r_c[s], T = k / sample_rate,
// w = w_est[s], w_true = w_true[s], r_p = offset_est, r_p_true = payload_com_offset,
// stance = stance[s] (the planned stance at the window start), xT = x[s + k].
void append_pairs(const InstanceRecord& record, double sample_rate_hz, const PairSettings& settings,
                  TrainingPairs& out);
// The pairs of the listed instances (dataset indices, any order; the pairs follow it).
TrainingPairs read_pairs(const DatasetReader& reader, const std::vector<std::int64_t>& indices,
                         const PairSettings& settings);

// Split by instance: instances with the same payload (mass and CoM offset) always fall in the
// same part, so the payloads of the test (and validation) instances never appear in training.
struct SplitSettings {
  double validation = 0.1;  // fraction of payload groups for validation, in [0, 1)
  double test = 0.1;        // fraction of payload groups for test, in [0, 1), validation + test < 1
  std::int64_t seed = 1;    // seed of the split's random phase
  // ≥ 0: keep only this many training payload groups, evenly spaced in mass (learning
  // curves: less data, the same validation and test parts); 0: all.
  std::int64_t train_payloads = 0;
  // kg, > 0: payload groups heavier than this are neither trained nor validated on; they all
  // join the test part (out-of-range evaluation: train to 75 kg, test 100-150 kg). The test
  // and validation fractions then apply to the groups in range. 0: no limit.
  double train_mass_max = 0.0;
  // Throws InputError("", "split.<field>", "expected …, got …").
  void validate() const;
};

struct DatasetSplit {
  std::vector<std::int64_t> train, validation, test;  // dataset indices, increasing
};

// Payload groups are sorted by mass and the test and validation groups are taken at evenly
// spaced positions of that order (a seeded phase), so every part spans the payload range.
// round(test · G) test groups and round(validation · G) validation groups of G groups; then,
// if train_payloads > 0, that many of the remaining groups, picked the same way, train.
// With train_mass_max > 0 the groups above it are set aside first and added to the test part.
DatasetSplit split_instances(const std::vector<InstanceSummary>& instances, const SplitSettings& settings);

}  // namespace pinnpc::pinn
