#include "locomotion/attitude_filter.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "common/error.hpp"
#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

namespace {

using detail::require_estimator;

// The unit quaternion of the rotation vector φ (rad): Exp(φ).
Quat exp_quat(const Vec3& phi) noexcept {
  const double angle = phi.norm();
  if (angle < 1e-12) return Quat(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z()).normalized();
  return Quat(Eigen::AngleAxisd(angle, phi / angle));
}

// The rotation vector (rad, |φ| ≤ π) of the unit quaternion q: Log(q).
Vec3 log_quat(Quat q) noexcept {
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // the short way round
  const Vec3 v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

}  // namespace

void AttitudeFilterSettings::validate() const {
  require_estimator(std::isfinite(process_attitude) && process_attitude > 0.0, "process_attitude", "a finite value > 0 rad/√s",
          process_attitude);
  require_estimator(std::isfinite(meas_attitude) && meas_attitude >= 0.0, "meas_attitude", "a finite value ≥ 0 rad", meas_attitude);
}

AttitudeFilter::AttitudeFilter(const AttitudeFilterSettings& settings) : settings_(settings) { settings_.validate(); }

void AttitudeFilter::reset(const Quat& q_imu_WB, const Vec3& omega_B) noexcept {
  q_ = q_imu_WB.normalized();
  omega_prev_B_ = omega_B;
  P_ = settings_.meas_attitude * settings_.meas_attitude;
  K_ = 1.0;
}

void AttitudeFilter::update(const Vec3& omega_B, const Quat& q_imu_WB, double dt) noexcept {
  const double r = settings_.meas_attitude * settings_.meas_attitude;
  if (r == 0.0) {  // no filter: the IMU's orientation
    reset(q_imu_WB, omega_B);
    return;
  }
  const Vec3 omega_mean_B = 0.5 * (omega_prev_B_ + omega_B);
  omega_prev_B_ = omega_B;
  if (dt > 0.0) {
    q_ = (q_ * exp_quat(omega_mean_B * dt)).normalized();
    P_ += settings_.process_attitude * settings_.process_attitude * dt;
  }
  K_ = P_ / (P_ + r);
  q_ = (q_ * exp_quat(K_ * log_quat(q_.conjugate() * q_imu_WB.normalized()))).normalized();
  P_ *= 1.0 - K_;
}

}  // namespace pinnpc::locomotion
