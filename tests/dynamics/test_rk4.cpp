#include <gtest/gtest.h>

#include <cmath>

#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"
#include "dynamics_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::dynamics;
using pinnpc::dynamics::test_util::central_difference;
using pinnpc::dynamics::test_util::max_scaled_error;
using pinnpc::dynamics::test_util::kFdStep;
using pinnpc::dynamics::test_util::kFdTol;
using pinnpc::dynamics::test_util::Sampler;

namespace {

constexpr double kMpcStep = 0.03;  // s, the MPC's prediction step (docs/design.md)

// Same bound as for f (test_srb_model.cpp): central difference error
// h²/6 |g'''| + ε |g| / h with |g| ≲ 1e2 for x⁺ (states and T·accelerations) and
// h = 1e-6 gives ≲ 2e-8, far below the accepted 1e-6 · (1 + |J|).

TEST(Rk4, DiscreteJacobiansMatchCentralDifferences) {
  Sampler s(31);
  for (bool gyro : {false, true}) {
    for (bool com : {false, true}) {
      const SrbModel model(s.params(gyro, com));
      for (int trial = 0; trial < 20; ++trial) {
        const State x = s.state();
        const Input u = s.input();
        const FootVecs r = s.feet();
        const Payload w = s.payload();
        SrbJacobians J;
        const State x_next = rk4_step_jacobians(model, x, u, r, w, kMpcStep, J);
        EXPECT_LT((x_next - rk4_step(model, x, u, r, w, kMpcStep)).cwiseAbs().maxCoeff(), 1e-13);
        const Mat12 A_fd = central_difference<12>(
            x, kFdStep, [&](const State& z) { return rk4_step(model, z, u, r, w, kMpcStep); });
        const Mat12 B_fd = central_difference<12>(
            u, kFdStep, [&](const Input& z) { return rk4_step(model, x, z, r, w, kMpcStep); });
        const Mat12x4 G_fd = central_difference<4>(
            w, kFdStep, [&](const Payload& z) { return rk4_step(model, x, u, r, z, kMpcStep); });
        EXPECT_LT(max_scaled_error(J.A, A_fd), kFdTol) << "gyro " << gyro << " com " << com << " trial " << trial;
        EXPECT_LT(max_scaled_error(J.B, B_fd), kFdTol) << "gyro " << gyro << " com " << com << " trial " << trial;
        EXPECT_LT(max_scaled_error(J.G, G_fd), kFdTol) << "gyro " << gyro << " com " << com << " trial " << trial;
      }
    }
  }
}

TEST(Rk4, DiscreteJacobianIsNotTheEulerLinearization) {
  // The stage chain rule matters at T = 0.03 s: I + T ∂f/∂x differs from ∂x⁺/∂x by O(T²).
  Sampler s(32);
  const SrbModel model(s.params(true, true));
  const State x = s.state();
  const Input u = s.input();
  const FootVecs r = s.feet();
  const Payload w = s.payload();
  SrbJacobians Jc, Jd;
  model.f_jacobians(x, u, r, w, Jc);
  rk4_step_jacobians(model, x, u, r, w, kMpcStep, Jd);
  const Mat12 euler = Mat12::Identity() + kMpcStep * Jc.A;
  EXPECT_GT((Jd.A - euler).cwiseAbs().maxCoeff(), 1e-5);
  // ∂p⁺/∂v has the exact kinematic part T·I plus O(T²) terms only through v̇ (no v dependence).
  EXPECT_LT((Jd.A.block<3, 3>(sx::p, sx::v) - kMpcStep * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
}

State rollout(const SrbModel& model, State x, const Input& u, const FootVecs& r, const Payload& w,
              double T, int steps) {
  for (int k = 0; k < steps; ++k) x = rk4_step(model, x, u, r, w, T);
  return x;
}

TEST(Rk4, FourthOrderConvergence) {
  // Global error over a fixed horizon scales as T⁴ once T resolves the motion: halving T
  // divides it by 2⁴ = 16, i.e. the observed order log2(e(T) / e(T/2)) is 4. The motion:
  // a trot-like stance (feet forces near the weight, ±20 N), a 1.5 rad/s spin off the
  // principal axes, gyroscopic term, CoM offset and payload on. Steps T = 15, 7.5, 3.75 ms
  // over 0.6 s (at T = 30 ms the error is still pre-asymptotic, ratio ≈ 20); the reference
  // uses 30 ms / 256, whose own error is ~1e-8 of the coarsest one.
  Sampler s(33);
  const SrbModel model(s.params(true, true));
  Payload w = s.payload();
  w(0) = 25.0;
  State x0 = s.state();
  x0.segment<3>(sx::w) = 1.5 * Vec3(2.0, -1.5, 3.0).normalized();
  Input u;
  for (int i = 0; i < kNumLegs; ++i)
    u.segment<3>(3 * i) = Vec3(s.uniform(-20.0, 20.0), s.uniform(-20.0, 20.0),
                               (model.params().mass + w(0)) * 9.81 / 4 + s.uniform(-20.0, 20.0));
  const FootVecs r = s.feet();
  const double horizon = 0.6;
  const int n0 = 40;  // T = 15 ms
  const State ref = rollout(model, x0, u, r, w, kMpcStep / 256, 20 * 256);
  double err[3];
  for (int k = 0; k < 3; ++k) {
    const int n = n0 << k;
    err[k] = (rollout(model, x0, u, r, w, horizon / n, n) - ref).norm();
  }
  ASSERT_GT(err[2], 1e-10);  // far above the reference's own error and rounding
  for (int k = 0; k < 2; ++k) {
    const double order = std::log2(err[k] / err[k + 1]);
    EXPECT_NEAR(order, 4.0, 0.25) << "T = " << horizon / (n0 << k) << " err " << err[k] << " → " << err[k + 1];
  }
}

TEST(Rk4, TorqueFreeRotationConservesAngularMomentumAndEnergy) {
  // No forces, gyroscopic term on: L_W = I_W ω and ½ ωᵀ I_W ω are constants of the motion
  // (Euler's equations). RK4 with T = 1 ms over 2 s keeps them to ~1e-10 relative; dropping
  // the gyroscopic term breaks L_W conservation for a spin off the principal axes.
  Sampler s(34);
  SrbParams prm = s.params(true, false);
  State x0 = State::Zero();
  x0.segment<3>(sx::theta) = Vec3(0.1, -0.2, 0.5);
  x0.segment<3>(sx::w) = rotation_from_rpy(x0.segment<3>(sx::theta)) * Vec3(0.2, -0.15, 1.5);
  const FootVecs r = s.feet();
  auto momentum = [&](const State& x) {
    const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
    return Vec3(R * prm.inertia_B * R.transpose() * x.segment<3>(sx::w));
  };
  for (bool gyro : {true, false}) {
    prm.gyroscopic = gyro;
    const SrbModel model(prm);
    const Vec3 L0 = momentum(x0);
    const double E0 = 0.5 * x0.segment<3>(sx::w).dot(L0);
    State x = x0;
    double max_dL = 0.0, max_dE = 0.0, max_pitch = 0.0;
    for (int k = 0; k < 2000; ++k) {
      x = rk4_step(model, x, Input::Zero(), r, Payload::Zero(), 1e-3);
      const Vec3 L = momentum(x);
      max_dL = std::max(max_dL, (L - L0).norm() / L0.norm());
      max_dE = std::max(max_dE, std::abs(0.5 * x.segment<3>(sx::w).dot(L) - E0) / E0);
      max_pitch = std::max(max_pitch, std::abs(x(sx::theta + 1)));
    }
    ASSERT_LT(max_pitch, 1.3);  // away from the Euler singularity: the rollout is valid
    if (gyro) {
      EXPECT_LT(max_dL, 1e-9);
      EXPECT_LT(max_dE, 1e-9);
    } else {
      EXPECT_GT(max_dL, 1e-2);
    }
    // The free body falls at g regardless.
    EXPECT_NEAR(x(sx::v + 2), -9.81 * 2.0, 1e-9);
  }
}

}  // namespace
