#pragma once
// Shared fixtures of the MPC tests: Kirin-like SRB parameters and horizon data of a trot
// (diagonal pairs, 0.2 s stance / 0.2 s swing) or of standing.
#include <cmath>

#include "common/rotation.hpp"
#include "mpc/mpc.hpp"

namespace pinnpc::mpc::test_util {

inline constexpr double kYaw = 2.95;     // rad, the paper's heading
inline constexpr double kHeight = 0.38;  // m

// The numbers of the Kirin model's RobotDescription (models/kirin/kirin.xml).
inline dynamics::SrbParams kirin_params() {
  dynamics::SrbParams p;
  p.mass = 50.0;
  p.inertia_B << 1.38578, 0.0, -0.0230542, 0.0, 3.42356, 0.0, -0.0230542, 0.0, 4.19951;
  p.com_B = Vec3(-0.00328, 0.0, -0.02089);
  return p;
}

// Standing state at the reference height and heading.
inline State standing_state() {
  State x = State::Zero();
  x(sx::p + 2) = kHeight;
  x(sx::theta + 2) = kYaw;
  return x;
}

// Feet under the corners of a 0.6 m × 0.46 m stance, on the ground, relative to the base.
inline FootVecs standing_feet(double height = kHeight) {
  FootVecs r;
  const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, kYaw));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 b((leg < 2 ? 0.3 : -0.3), (leg % 2 == 0 ? 0.23 : -0.23), 0.0);
    r.segment<3>(3 * leg) = Rz * b - Vec3(0.0, 0.0, height);
  }
  return r;
}

// Trot stance of leg at time t (s): LF+RH in stance during the first 0.2 s of each 0.4 s.
inline bool trot_stance(int leg, double t) {
  const double c = t / 0.4 - std::floor(t / 0.4);
  const bool first_pair = leg == 0 || leg == 3;
  return first_pair ? c < 0.5 : c >= 0.5;
}

// Reference of a forward trot at `speed` along kYaw from the origin, and the trot contact
// schedule sampled at the steps' midpoints (step 0 at its start), feet as standing_feet().
inline void fill_trot(HorizonData& d, int N, double dt, double t, double speed = 0.2, bool trot = true) {
  const Vec3 heading(std::cos(kYaw), std::sin(kYaw), 0.0);
  for (int k = 0; k <= N; ++k) {
    State& r = d.x_ref[k];
    r = standing_state();
    const double tk = t + k * dt;
    r.segment<3>(sx::p) += speed * tk * heading;
    r(sx::theta + 1) = -0.05;
    r.segment<3>(sx::v) = speed * heading;
  }
  for (int k = 0; k < N; ++k) {
    const double tk = k == 0 ? t : t + (k + 0.5) * dt;
    d.r_c[k] = standing_feet();
    for (int leg = 0; leg < kNumLegs; ++leg) d.stance[k][leg] = trot ? trot_stance(leg, tk) : true;
  }
  d.payload.setZero();
}

// Weight of `mass` shared by the feet in stance at step 0 of `d` (N, world).
inline Input weight_split(const HorizonData& d, double mass) {
  Input u = Input::Zero();
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) n += d.stance[0][leg] ? 1 : 0;
  for (int leg = 0; leg < kNumLegs; ++leg)
    if (d.stance[0][leg]) u(3 * leg + 2) = mass * kGravity / n;
  return u;
}

// QP settings tight enough for certificate-level comparisons.
inline MpcSettings tight(MpcSettings s) {
  s.qp.eps_abs = 1e-9;
  s.qp.eps_rel = 1e-9;
  s.qp.max_iter = 200000;
  s.qp.check_termination = 25;
  s.qp.polish = true;
  return s;
}

}  // namespace pinnpc::mpc::test_util
