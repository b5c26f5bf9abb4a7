#include "locomotion/reference_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <string>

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
  for (std::size_t i = 0; i < speed_changes.size(); ++i) {
    const SpeedChange& c = speed_changes[i];
    const double before = i == 0 ? 0.0 : speed_changes[i - 1].time;  // s, the previous ramp's start
    const std::string field = "speed_changes[" + std::to_string(i) + "]";
    require(finite(c.time) && c.time > before && c.time - before >= ramp_time, "ReferenceSettings",
            field + ".time", "a time after the previous change (or the start) by > 0 s and >= ramp_time", c.time);
    require(finite(c.speed), "ReferenceSettings", field + ".speed", "a finite speed in m/s", c.speed);
  }
}

ReferenceTrajectory::ReferenceTrajectory(const ReferenceSettings& settings) : settings_(settings) {
  settings_.validate();
  // Distance at each change: the segment before it, integrated in closed form.
  const double T = settings_.ramp_time;
  const auto& changes = settings_.speed_changes;
  for (std::size_t i = 0; i < changes.size(); ++i) {
    if (i == 0) {
      s_change_.push_back(settings_.speed * (changes[0].time - 0.5 * T));
    } else {
      // Segment i − 1: a ramp from the speed before change i − 1 to its speed, then that speed.
      const int p = static_cast<int>(i) - 1;
      const double v0 = speed_before(p), v1 = changes[i - 1].speed;
      s_change_.push_back(s_change_.back() + 0.5 * (v0 + v1) * T + v1 * (changes[i].time - changes[i - 1].time - T));
    }
  }
}

int ReferenceTrajectory::change_at(double tau) const noexcept {
  int i = -1;
  for (std::size_t k = 0; k < settings_.speed_changes.size() && settings_.speed_changes[k].time <= tau; ++k)
    i = static_cast<int>(k);
  return i;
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
  const int i = change_at(tau);
  if (i < 0) return tau < T ? settings_.speed * tau / T : settings_.speed;
  const double v0 = speed_before(i), v1 = settings_.speed_changes[i].speed;
  const double dt = tau - settings_.speed_changes[i].time;
  return dt < T ? v0 + (v1 - v0) * dt / T : v1;
}

double ReferenceTrajectory::distance(double t) const noexcept {
  const double tau = t - t_start_;
  if (tau <= 0.0) return 0.0;
  const double T = settings_.ramp_time;
  const int i = change_at(tau);
  if (i < 0) {
    if (tau < T) return settings_.speed * tau * tau / (2.0 * T);
    return settings_.speed * (tau - 0.5 * T);
  }
  const double v0 = speed_before(i), v1 = settings_.speed_changes[i].speed;
  const double dt = tau - settings_.speed_changes[i].time;
  if (dt < T) return s_change_[i] + v0 * dt + (v1 - v0) * dt * dt / (2.0 * T);
  return s_change_[i] + 0.5 * (v0 + v1) * T + v1 * (dt - T);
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
