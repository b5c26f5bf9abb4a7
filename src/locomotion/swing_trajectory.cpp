#include "locomotion/swing_trajectory.hpp"

#include <algorithm>
#include <cmath>

#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

namespace {
// Quintic blend b(σ) and its first two derivatives on [0, 1].
struct Blend {
  double b, db, ddb;
};
Blend blend(double x) {
  const double x2 = x * x, x3 = x2 * x;
  return {x3 * (10.0 - 15.0 * x + 6.0 * x2), 30.0 * x2 * (1.0 - 2.0 * x + x2), 60.0 * x * (1.0 - 3.0 * x + 2.0 * x2)};
}
}  // namespace

void SwingSettings::validate() const {
  require(finite(apex_height) && apex_height >= 0.0, "SwingSettings", "apex_height", "a height >= 0 m",
          apex_height);
  require(finite(apex_phase) && apex_phase > 0.0 && apex_phase < 1.0, "SwingSettings", "apex_phase",
          "a phase in (0, 1)", apex_phase);
}

SwingTrajectory::SwingTrajectory(const SwingSettings& settings) : settings_(settings) {
  settings_.validate();
}

void SwingTrajectory::start(const Vec3& p_liftoff, const Vec3& p_touchdown, double duration) noexcept {
  p0_ = p_liftoff;
  T_ = std::max(duration, 1e-6);
  set_target(p_touchdown);
}

void SwingTrajectory::set_target(const Vec3& p_touchdown) noexcept {
  p1_ = p_touchdown;
  z_apex_ = std::max(p0_.z(), p1_.z()) + settings_.apex_height;
}

SwingPoint SwingTrajectory::evaluate(double s) const noexcept {
  s = std::clamp(s, 0.0, 1.0);
  SwingPoint out;
  const Blend bx = blend(s);
  const Vec3 d = p1_ - p0_;
  // d/ds terms, converted to time derivatives at the end.
  Vec3 dp, ddp;
  out.p.head<2>() = p0_.head<2>() + bx.b * d.head<2>();
  dp.head<2>() = bx.db * d.head<2>();
  ddp.head<2>() = bx.ddb * d.head<2>();

  const double sa = settings_.apex_phase;
  double z0, dz, len, sigma;
  if (s <= sa) {
    z0 = p0_.z();
    dz = z_apex_ - p0_.z();
    len = sa;
    sigma = s / sa;
  } else {
    z0 = z_apex_;
    dz = p1_.z() - z_apex_;
    len = 1.0 - sa;
    sigma = (s - sa) / len;
  }
  const Blend bz = blend(sigma);
  out.p.z() = z0 + bz.b * dz;
  dp.z() = bz.db * dz / len;
  ddp.z() = bz.ddb * dz / (len * len);

  out.v = dp / T_;
  out.a = ddp / (T_ * T_);
  return out;
}

}  // namespace pinnpc::locomotion
