#pragma once
// One datagen episode (an attempt of an instance, docs/data.md): identification phase, then
// the trot recorded at the sample rate, both on closed_loop::run_loop.
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "experiments/datagen/config.hpp"
#include "experiments/datagen/draw.hpp"
#include "pinn/dataset.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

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

}  // namespace pinnpc::experiments
