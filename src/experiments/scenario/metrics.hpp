#pragma once
// Metrics of docs/design.md: position RMSE = sqrt(mean_t ‖p − p_ref‖²) over the tracked phase,
// orientation RMSE likewise on wrapped Euler errors, per-axis RMSEs, timing statistics.
#include <nlohmann/json.hpp>
#include <string>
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
// velocity (world, m and m/s) and of its ZYX angles (rad, each difference wrapped to ±π)
// against the simulator's truth.
class EstimatorMetrics {
 public:
  void add(const State& x_est, const State& x_true);
  std::size_t count() const { return n_; }
  double rmse_position() const;  // m, sqrt(mean ‖p̂ − p‖²)
  double rmse_velocity() const;  // m/s, sqrt(mean ‖v̂ − v‖²)
  double rmse_orientation() const;  // rad, sqrt(mean ‖wrap(Θ̂ − Θ)‖²)

 private:
  std::size_t n_ = 0;
  double sum_sq_pos_ = 0.0, sum_sq_vel_ = 0.0, sum_sq_ori_ = 0.0;
};

// The motors at their effort limits over the legs' samples (docs/outputs.md "motor_saturation"):
// a sample is one leg at one tick; a joint is at its limit when the applied |τ_j| ≥ (1 − 1e-9)
// τ_max,j (the command was clipped, or asked exactly the limit). Stance samples are the legs in
// planned stance (telemetry), the others swing samples.
class MotorSaturation {
 public:
  // One tick: tau (12, N·m | N) the efforts applied, limit (12) the motors' limits, stance per
  // leg; effort_ratio (12) |τ| asked before the clip / limit and effort_bound_share the share
  // of the limit the controller's force QP plans to (ControllerTelemetry; 0: not reported).
  void add(const Vec12& tau, const Vec12& limit, const std::array<bool, kNumLegs>& stance, const Vec12& effort_ratio,
           double effort_bound_share);
  std::size_t stance_samples() const { return n_stance_; }
  double share() const;           // stance samples with some joint at its limit / stance samples
  Vec3 share_by_joint() const;    // per joint type (HAA, HFE, KFE), the same share
  double swing_share() const;     // swing samples with some joint at its limit / swing samples
  // {stance_samples, share, share_by_joint {HAA, HFE, KFE}, swing_share, at_effort_bound_share,
  // demand_max}: the last two null without reported samples (docs/outputs.md).
  nlohmann::json to_json() const;

 private:
  std::size_t n_stance_ = 0, n_swing_ = 0, n_reported_ = 0;
  std::size_t at_limit_ = 0, swing_at_limit_ = 0, at_bound_ = 0;
  std::array<std::size_t, kJointsPerLeg> joint_at_limit_{};
  double demand_max_ = 0.0;
};

// The one-line warning of `pinnpc sim` when metrics.json's motor_saturation share exceeds
// `threshold` (docs/outputs.md: 0.05), else "".
std::string motor_saturation_warning(const nlohmann::json& metrics, double threshold = 0.05);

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
