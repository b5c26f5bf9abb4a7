#include "locomotion/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

void ReferenceSettings::validate() const {
  require(finite(speed), "ReferenceSettings", "speed", "a finite speed in m/s", speed);
  require(finite(height) && height > 0.0, "ReferenceSettings", "height", "a height > 0 m", height);
  require(finite(roll) && std::abs(roll) < 1.0, "ReferenceSettings", "roll", "|roll| < 1 rad", roll);
  require(finite(pitch) && std::abs(pitch) < 1.0, "ReferenceSettings", "pitch", "|pitch| < 1 rad", pitch);
  require(finite(ramp_time) && ramp_time >= 0.0, "ReferenceSettings", "ramp_time", "a time >= 0 s",
          ramp_time);
}

ReferenceTrajectory::ReferenceTrajectory(const ReferenceSettings& settings) : settings_(settings) {
  settings_.validate();
}

void ReferenceTrajectory::start(double t_start, double x0, double y0, double yaw0) noexcept {
  t_start_ = t_start;
  x0_ = x0;
  y0_ = y0;
  yaw0_ = yaw0;
  heading_ = Vec3(std::cos(yaw0), std::sin(yaw0), 0.0);
}

double ReferenceTrajectory::speed(double t) const noexcept {
  const double tau = t - t_start_;
  if (tau <= 0.0) return 0.0;
  const double T = settings_.ramp_time;
  return tau < T ? settings_.speed * tau / T : settings_.speed;
}

double ReferenceTrajectory::distance(double t) const noexcept {
  const double tau = t - t_start_;
  if (tau <= 0.0) return 0.0;
  const double T = settings_.ramp_time;
  if (tau < T) return settings_.speed * tau * tau / (2.0 * T);
  return settings_.speed * (tau - 0.5 * T);
}

State ReferenceTrajectory::at(double t) const noexcept {
  State x = State::Zero();
  const double s = distance(t), sd = speed(t);
  x.segment<3>(sx::p) = Vec3(x0_, y0_, settings_.height) + s * heading_;
  x.segment<3>(sx::theta) = Vec3(settings_.roll, settings_.pitch, yaw0_);
  x.segment<3>(sx::v) = sd * heading_;
  return x;
}

void ReferenceTrajectory::horizon(double t0, double dt, int N, ReferenceHorizon& out) const noexcept {
  out.N = std::clamp(N, 0, kMaxHorizon);
  out.t0 = t0;
  out.dt = dt;
  for (int k = 0; k <= out.N; ++k) out.x[k] = at(t0 + k * dt);
}

}  // namespace pinnpc::locomotion
