#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "common/rotation.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::dynamics;
using pinnpc::dynamics::test_util::central_difference;
using pinnpc::dynamics::test_util::max_scaled_error;
using pinnpc::dynamics::test_util::kFdStep;
using pinnpc::dynamics::test_util::kFdTol;
using pinnpc::dynamics::test_util::Sampler;

namespace {

// Finite-difference tolerance. The central difference has error
//   e ≈ h²/6 · |f'''| + ε · |f| / h,
// truncation plus rounding (ε = 2.2e-16). Here |f| ≲ 1e3 (accelerations of a 50 kg,
// ~2 kg·m² body under ≲ 1.6 kN of feet forces, payload p ≲ 3 rad/s²) and the third
// derivatives are of the same order, so with h = 1e-6:
//   e ≲ 1e-12/6 · 1e3 + 2.2e-16 · 1e3 / 1e-6 ≈ 2e-10 + 2e-7.
// We accept |J − J_fd| ≤ 1e-6 · (1 + |J|) elementwise: above that bound by ≥ 5×, while a
// wrong or missing term (the smallest, ω × (ω × c_W) with |c_W| ≥ 1e-2 m, is ≥ 1e-3) fails.

struct Case {
  bool gyroscopic;
  bool com_offset;
};

class SrbModelCases : public ::testing::TestWithParam<Case> {};

TEST_P(SrbModelCases, JacobiansMatchCentralDifferences) {
  Sampler s(11 + 2 * GetParam().gyroscopic + GetParam().com_offset);
  const SrbModel model(s.params(GetParam().gyroscopic, GetParam().com_offset));
  for (int trial = 0; trial < 40; ++trial) {
    const State x = s.state();
    const Input u = s.input();
    const FootVecs r = s.feet();
    const Payload w = s.payload();

    SrbJacobians J;
    const State xdot = model.f_jacobians(x, u, r, w, J);
    EXPECT_LT((xdot - model.f(x, u, r, w)).cwiseAbs().maxCoeff(), 1e-12);

    const Mat12 A_fd = central_difference<12>(x, kFdStep, [&](const State& z) { return model.f(z, u, r, w); });
    const Mat12 B_fd = central_difference<12>(u, kFdStep, [&](const Input& z) { return model.f(x, z, r, w); });
    const Mat12x4 G_fd = central_difference<4>(w, kFdStep, [&](const Payload& z) { return model.f(x, u, r, z); });
    EXPECT_LT(max_scaled_error(J.A, A_fd), kFdTol) << "trial " << trial << "\nA\n" << J.A << "\nA_fd\n" << A_fd;
    EXPECT_LT(max_scaled_error(J.B, B_fd), kFdTol) << "trial " << trial;
    EXPECT_LT(max_scaled_error(J.G, G_fd), kFdTol) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(Options, SrbModelCases,
                         ::testing::Values(Case{false, false}, Case{true, false}, Case{false, true},
                                           Case{true, true}),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return std::string(i.param.gyroscopic ? "Gyro" : "NoGyro") +
                                  (i.param.com_offset ? "ComOffset" : "ComAtOrigin");
                         });

TEST(SrbModel, PaperModelInClosedForm) {
  // Without the gyroscopic term and with the CoM at the base origin, f is eq. (1) of the
  // paper with the payload terms: v̇ = ΣF/(m+m_p) − g e_z, ω̇ = I_W⁻¹ Σ r × F + p.
  Sampler s(3);
  const SrbModel model(s.params(false, false));
  const State x = s.state();
  const Input u = s.input();
  const FootVecs r = s.feet();
  const Payload w = s.payload();
  const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
  const Mat3 I_W = R * model.params().inertia_B * R.transpose();
  Vec3 F = Vec3::Zero(), tau = Vec3::Zero();
  for (int i = 0; i < 4; ++i) {
    F += u.segment<3>(3 * i);
    tau += r.segment<3>(3 * i).cross(u.segment<3>(3 * i));
  }
  const State xdot = model.f(x, u, r, w);
  EXPECT_LT((xdot.segment<3>(sx::p) - x.segment<3>(sx::v)).norm(), 1e-15);
  EXPECT_LT((euler_rate_to_omega_world(x.segment<3>(sx::theta)) * xdot.segment<3>(sx::theta) -
             x.segment<3>(sx::w)).norm(), 1e-12);
  EXPECT_LT((xdot.segment<3>(sx::v) - (F / (model.params().mass + w(0)) - 9.81 * Vec3::UnitZ())).norm(), 1e-12);
  EXPECT_LT((I_W * (xdot.segment<3>(sx::w) - w.segment<3>(1)) - tau).norm(), 1e-9);
}

TEST(SrbModel, WithoutGyroscopicTermAccelerationsDoNotDependOnOmega) {
  Sampler s(4);
  const SrbModel model(s.params(false, false));
  const State x = s.state();
  State x2 = x;
  x2.segment<3>(sx::w) = s.vec3(-5.0, 5.0);
  const Input u = s.input();
  const FootVecs r = s.feet();
  const Payload w = s.payload();
  EXPECT_LT((model.f(x, u, r, w).tail<6>() - model.f(x2, u, r, w).tail<6>()).norm(), 1e-12);
}

TEST(SrbModel, FreeFallWithoutForces) {
  Sampler s(5);
  for (bool gyro : {false, true}) {
    const SrbModel model(s.params(gyro, false));
    const State x = s.state();
    const State xdot = model.f(x, Input::Zero(), s.feet(), Payload::Zero());
    EXPECT_LT((xdot.segment<3>(sx::v) - Vec3(0, 0, -9.81)).norm(), 1e-14);
    if (!gyro) {
      EXPECT_LT(xdot.segment<3>(sx::w).norm(), 1e-14);
    }
  }
}

TEST(SrbModel, FreeFallOfTheComWithOffsetWhileSpinning) {
  // With a CoM offset the base origin does not fall at g, the CoM does:
  // p̈_com = v̇ + ω̇ × c_W + ω × (ω × c_W) = −g e_z for any rotation and spin.
  Sampler s(6);
  const SrbModel model(s.params(true, true));
  for (int trial = 0; trial < 10; ++trial) {
    const State x = s.state();
    const State xdot = model.f(x, Input::Zero(), s.feet(), Payload::Zero());
    const Vec3 c = rotation_from_rpy(x.segment<3>(sx::theta)) * model.params().com_B;
    const Vec3 w = x.segment<3>(sx::w);
    const Vec3 a_com = xdot.segment<3>(sx::v) + xdot.segment<3>(sx::w).cross(c) + w.cross(w.cross(c));
    EXPECT_LT((a_com - Vec3(0, 0, -9.81)).norm(), 1e-12);
    EXPECT_GT((xdot.segment<3>(sx::v) - Vec3(0, 0, -9.81)).norm(), 1e-4);
  }
}

TEST(SrbModel, PayloadMassSlowsTheVerticalAcceleration) {
  Sampler s(7);
  const SrbModel model(s.params(false, false));
  const State x = s.state();
  const FootVecs r = s.feet();
  Input u = Input::Zero();
  for (int i = 0; i < 4; ++i) u(3 * i + 2) = 200.0;  // 800 N up
  for (double m_p : {0.0, 25.0, 50.0, 100.0}) {
    const Payload w(m_p, 0.0, 0.0, 0.0);
    const State xdot = model.f(x, u, r, w);
    EXPECT_NEAR(xdot(sx::v + 2), 800.0 / (model.params().mass + m_p) - 9.81, 1e-12);
    EXPECT_NEAR(xdot(sx::v), 0.0, 1e-14);
    EXPECT_NEAR(xdot(sx::v + 1), 0.0, 1e-14);
  }
}

TEST(SrbModel, StaticBalanceOfRobotWithOffsetPayloadIsAnEquilibrium) {
  // Feet forces that carry the robot plus a point-mass payload at r_p (torso frame, from
  // the CoM) with zero net force and moment leave the model at rest: v̇ = 0, ω̇ = 0.
  Sampler s(8);
  for (bool gyro : {false, true}) {
    const SrbModel model(s.params(gyro, false));
    State x = State::Zero();
    x.segment<3>(sx::theta) = Vec3(0.1, -0.05, 2.95);
    const FootVecs r = s.feet();
    const double m_p = 50.0;
    const Vec3 r_p_B(0.1, -0.05, 0.12);
    const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
    const double g = 9.81, M = model.params().mass + m_p;
    // Solve [Σ F = M g e_z; Σ r × F = −(R r_p) × (−m_p g e_z)] for the minimum-norm F.
    Eigen::Matrix<double, 6, 12> K;
    for (int i = 0; i < 4; ++i) {
      K.block<3, 3>(0, 3 * i).setIdentity();
      K.block<3, 3>(3, 3 * i) = skew(r.segment<3>(3 * i));
    }
    Eigen::Matrix<double, 6, 1> rhs;
    rhs << 0, 0, M * g, -(R * r_p_B).cross(Vec3(0, 0, -m_p * g));
    const Input u = K.completeOrthogonalDecomposition().solve(rhs);
    ASSERT_LT((K * u - rhs).norm(), 1e-9);
    const State xdot = model.f(x, u, r, model.payload_params(x.segment<3>(sx::theta), m_p, r_p_B));
    EXPECT_LT(xdot.segment<3>(sx::v).norm(), 1e-12);
    EXPECT_LT(xdot.segment<3>(sx::w).norm(), 1e-12);
  }
}

TEST(SrbModel, PayloadParamsAreTheAngularAccelerationOfThePayloadWeight) {
  Sampler s(9);
  const SrbModel model(s.params(false, false));
  const Vec3 rpy(0.2, -0.1, 1.0);
  const Payload w = model.payload_params(rpy, 40.0, Vec3(0.1, 0.05, 0.2));
  const Mat3 R = rotation_from_rpy(rpy);
  EXPECT_EQ(w(0), 40.0);
  // I_W p = r_p × m_p g with g = −9.81 e_z: a payload ahead of the CoM pitches the nose down.
  const Vec3 torque = R * model.params().inertia_B * R.transpose() * w.segment<3>(1);
  EXPECT_LT((torque - (R * Vec3(0.1, 0.05, 0.2)).cross(Vec3(0, 0, -40.0 * 9.81))).norm(), 1e-10);
  const Payload ahead = model.payload_params(Vec3::Zero(), 40.0, Vec3(0.2, 0.0, 0.0));
  EXPECT_GT((model.params().inertia_B * ahead.segment<3>(1)).y(), 0.0);  // +y moment: nose down
}

TEST(SrbModel, JacobianSparsityLeavesPositionAndVelocityColumnsEmpty) {
  // The RK4 sensitivity products rely on this structure of ∂f/∂x.
  Sampler s(10);
  const SrbModel model(s.params(true, true));
  SrbJacobians J;
  model.f_jacobians(s.state(), s.input(), s.feet(), s.payload(), J);
  EXPECT_EQ(J.A.leftCols<3>().cwiseAbs().maxCoeff(), 0.0);
  Eigen::Matrix<double, 12, 3> dv = Eigen::Matrix<double, 12, 3>::Zero();
  dv.topRows<3>().setIdentity();
  EXPECT_EQ((J.A.middleCols<3>(sx::v) - dv).cwiseAbs().maxCoeff(), 0.0);
  const Eigen::Matrix<double, 9, 3> dth = J.A.block<9, 3>(sx::theta, sx::theta);
  EXPECT_GT(dth.cwiseAbs().maxCoeff(), 0.0);
}

}  // namespace
