#pragma once
// Metrics of docs/design.md: position RMSE = sqrt(mean_t ‖p − p_ref‖²) over the tracked phase,
// orientation RMSE likewise on wrapped Euler errors, per-axis RMSEs, timing statistics.
#include <nlohmann/json.hpp>
#include <vector>

#include "common/types.hpp"

namespace pinnpc::experiments {

class TrackingMetrics {
 public:
  void add(const State& x, const State& x_ref);
  std::size_t count() const { return n_; }
  double rmse_position() const;       // m
  double rmse_orientation() const;    // rad
  Vec3 rmse_xyz() const;              // m
  Vec3 rmse_rpy() const;              // rad
  double max_position_error() const { return max_pos_; }

 private:
  std::size_t n_ = 0;
  Vec3 sum_sq_pos_ = Vec3::Zero(), sum_sq_rpy_ = Vec3::Zero();
  double max_pos_ = 0.0;
};

// State-estimator error over the tracked phase: RMSE of the estimate's base position and
// velocity (world, m and m/s) against the simulator's truth.
class EstimatorMetrics {
 public:
  void add(const State& x_est, const State& x_true);
  std::size_t count() const { return n_; }
  double rmse_position() const;  // m, sqrt(mean ‖p̂ − p‖²)
  double rmse_velocity() const;  // m/s, sqrt(mean ‖v̂ − v‖²)

 private:
  std::size_t n_ = 0;
  double sum_sq_pos_ = 0.0, sum_sq_vel_ = 0.0;
};

struct TimingStats {
  std::size_t count = 0;
  double median = 0.0, p99 = 0.0, max = 0.0, mean = 0.0;
};
// Statistics of `samples` (sorted internally); count 0 for an empty input.
TimingStats timing_stats(std::vector<double> samples);
// {median, p99, max, mean, count}; null values when there are no samples.
nlohmann::json to_json(const TimingStats& s);
nlohmann::json to_json(const Vec3& v);

}  // namespace pinnpc::experiments
