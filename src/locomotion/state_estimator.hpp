#pragma once
// Base state estimation: x ∈ R¹² = [p_W (3) m, Θ = (roll, pitch, yaw) ZYX (3) rad, v_W (3) m/s,
// ω_W (3) rad/s] of the torso frame origin (docs/design.md), plus helpers for the foot vectors r_c.
#include <array>

#include "common/robot_measurement.hpp"
#include "common/types.hpp"

namespace pinnpc::locomotion {

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  // Re-initializes from a measurement (outside the real-time loop; may allocate).
  virtual void reset(const RobotMeasurement& m) = 0;
  // Called every control tick. Allocation-free, never throws.
  virtual void update(const RobotMeasurement& m) noexcept = 0;
  // The latest estimate.
  virtual const State& state() const = 0;
  // The measurement m of the latest update() as the controller sees it: an estimator that
  // does not read the base truth returns a view whose base fields (p_WB, quat_WB, v_WB,
  // omega_W, omega_B) and world foot kinematics (p_WF, v_WF, J_F) come from its estimate and
  // the joint encoders; the ground truth returns m itself. Valid until the next update().
  virtual const RobotMeasurement& measurement(const RobotMeasurement& m) const noexcept { return m; }
  // The gait plan's stance flags for the next update() (legs LF, RF, LH, RH): a controller that
  // runs a gait calls it before every update() with the plan at the measurement's time (every
  // leg in stance while it stands). An estimator that does not use the plan ignores it; without
  // a call every leg counts as planned in stance. Allocation-free, never throws.
  virtual void set_planned_stance(const std::array<bool, kNumLegs>& stance) noexcept { (void)stance; }
};

// Reads the simulator's base truth: p_WB, quat_WB (→ Θ by rpy_from_quat), v_WB, omega_W.
class GroundTruthEstimator final : public StateEstimator {
 public:
  // unwrap_yaw: keep yaw continuous across ±π (add the multiple of 2π that brings it closest
  // to the previous estimate), so that a reference yaw near π (the paper's 2.95 rad) gives
  // no 2π jump in x − x_ref; reset() restarts from the wrapped yaw in (−π, π]. With false,
  // yaw is always the wrapped value.
  explicit GroundTruthEstimator(bool unwrap_yaw = true) : unwrap_yaw_(unwrap_yaw) {}
  void reset(const RobotMeasurement& m) override;
  void update(const RobotMeasurement& m) noexcept override;
  const State& state() const override { return x_; }

 private:
  bool unwrap_yaw_ = true;
  State x_ = State::Zero();
  bool initialized_ = false;
};

// r_c: foot positions minus the base origin, world frame (12, m, legs LF, RF, LH, RH), from
// the measured foot positions m.p_WF and a base position p_WB (m, world; e.g. the estimate's
// p, x.segment<3>(sx::p)).
FootVecs foot_vectors(const RobotMeasurement& m, const Vec3& p_WB) noexcept;

}  // namespace pinnpc::locomotion
