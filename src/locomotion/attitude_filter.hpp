#pragma once
// AttitudeFilter: the torso's orientation R_WB fused from the gyro and the IMU's orientation
// output (docs/estimator.md "Attitude"): an error-state Kalman filter on SO(3) with one isotropic
// variance (every axis the same noise, so the covariance is σ² I₃ and one scalar carries it).
//
//   predict   R̂ ← R̂ Exp(ω̄_B dt),         P ← P + σ_p² dt        (ω̄_B: the mean of this and the last
//             tick's gyro, torso frame: the trapezoid over the tick)
//   correct   e = Log(R̂ᵀ R_imu) (torso),  K = P / (P + σ_m²),  R̂ ← R̂ Exp(K e),  P ← (1 − K) P
//
// σ_p = process_attitude (rad/√s: the gyro's angle random walk plus its unmodelled bias and the
// discretization), σ_m = meas_attitude (rad per sample: the IMU orientation's white noise). At a
// fixed tick dt the gain settles at K ≈ σ_p √dt / σ_m (for K ≪ 1): a first-order filter of time
// constant dt / K whose white-noise error is σ_m √(K / 2), and whose error under a constant gyro
// bias b is b dt / K. meas_attitude = 0 turns the filter off: R̂ is the IMU's orientation.
// Allocation-free after construction; not thread-safe (one filter per estimator).
#include "common/types.hpp"

namespace pinnpc::locomotion {

struct AttitudeFilterSettings {
  // rad/√s, > 0: σ_p, the attitude's random walk between IMU samples (the simulated gyro's 0.0055
  // rad/s per 1 kHz sample is 1.7e-4 rad/√s; the margin is for a bias the filter does not estimate)
  double process_attitude = 1e-3;
  // rad, ≥ 0: σ_m, the IMU orientation's noise per sample per axis (the campaigns' imu_orientation);
  // 0: no filter
  double meas_attitude = 1e-3;
  // Throws InputError("estimator settings", "<field>", "expected …, got …").
  void validate() const;
};

class AttitudeFilter {
 public:
  explicit AttitudeFilter(const AttitudeFilterSettings& settings = {});  // validates (throws InputError)
  // Starts at the IMU's orientation with the measurement's variance; ω_B (rad/s, torso frame) is
  // the gyro at the start.
  void reset(const Quat& q_imu_WB, const Vec3& omega_B = Vec3::Zero()) noexcept;
  // One tick: dt s ≥ 0 of gyro propagation (ω_B rad/s, torso frame, this tick's), then the IMU's
  // orientation.
  void update(const Vec3& omega_B, const Quat& q_imu_WB, double dt) noexcept;
  const Quat& quat_WB() const noexcept { return q_; }  // the fused orientation, unit norm
  double variance() const noexcept { return P_; }      // rad², per axis, after the last correction
  double gain() const noexcept { return K_; }          // the last correction's K ∈ [0, 1]
  const AttitudeFilterSettings& settings() const noexcept { return settings_; }

 private:
  AttitudeFilterSettings settings_;
  Quat q_ = Quat::Identity();
  Vec3 omega_prev_B_ = Vec3::Zero();  // rad/s, the last tick's gyro
  double P_ = 0.0;
  double K_ = 1.0;
};

}  // namespace pinnpc::locomotion
