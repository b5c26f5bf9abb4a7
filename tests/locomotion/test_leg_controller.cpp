#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>

#include "common/error.hpp"
#include "locomotion/leg_controller.hpp"
#include "zero_measurement.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
const Vec12 kBigLimits = Vec12::Constant(1e6);

// A random leg Jacobian with singular values in a leg-like range (≈ 0.1 – 0.5 m).
Mat3 random_jacobian(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> sv(0.1, 0.5);
  Mat3 A, B;
  for (int i = 0; i < 9; ++i) A(i) = n(rng), B(i) = n(rng);
  const Mat3 U = Eigen::HouseholderQR<Mat3>(A).householderQ(), V = Eigen::HouseholderQR<Mat3>(B).householderQ();
  return U * Vec3(sv(rng), sv(rng), sv(rng)).asDiagonal() * V.transpose();
}

LegCommands all_stance() { return LegCommands{}; }
}  // namespace

TEST(LegController, StanceIsMinusJTransposeF) {
  LegController lc({}, kBigLimits);
  RobotMeasurement m = test::zero_measurement();
  // Hand-checked leg 0: J = [[0, 0.3, 0], [−0.3, 0, 0.1], [0, 0, −1]], F = (10, 20, 150).
  m.J_F[0] << 0.0, 0.3, 0.0, -0.3, 0.0, 0.1, 0.0, 0.0, -1.0;
  std::mt19937 rng(1);
  for (int leg = 1; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
  LegCommands cmd = all_stance();
  cmd[0].F = Vec3(10.0, 20.0, 150.0);
  for (int leg = 1; leg < kNumLegs; ++leg) cmd[leg].F = Vec3(5.0 * leg, -3.0, 100.0 + leg);
  // Swing references must not matter in stance.
  for (auto& c : cmd) c.p_des = Vec3(1, 2, 3), c.v_des = Vec3(1, 1, 1);
  Vec12 tau;
  lc.step(m, cmd, tau);
  // −Jᵀ F = −[0·10 − 0.3·20 + 0, 0.3·10 + 0 + 0, 0 + 0.1·20 − 150] = (6, −3, 148).
  EXPECT_LT((tau.head<3>() - Vec3(6.0, -3.0, 148.0)).norm(), 1e-12);
  for (int leg = 1; leg < kNumLegs; ++leg)
    EXPECT_LT((tau.segment<3>(3 * leg) + m.J_F[leg].transpose() * cmd[leg].F).norm(), 1e-12);
  // Virtual work: the joints deliver the power of the foot pushing the ground with −F.
  const Vec3 qd(0.3, -0.2, 0.05);
  EXPECT_NEAR(tau.head<3>().dot(qd), (-cmd[0].F).dot(m.J_F[0] * qd), 1e-12);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(lc.mode(leg), LegMode::stance);
}

TEST(LegController, SwingPdDrivesTheFootToItsTarget) {
  // A leg as a joint-space mass M q̈ = τ with foot p = p0 + J (q − q0) (J constant); the swing
  // law must bring the foot to p_des for random invertible J and SPD M.
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  LegControllerSettings st;
  st.kp_swing = Vec3::Constant(800.0);
  st.kd_swing = Vec3::Constant(40.0);
  for (int trial = 0; trial < 20; ++trial) {
    LegController lc(st, kBigLimits);
    RobotMeasurement m = test::zero_measurement();
    for (int leg = 0; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
    Mat3 A;
    for (int i = 0; i < 9; ++i) A(i) = n(rng);
    const Mat3 M = 0.005 * (A * A.transpose() + Mat3::Identity());  // kg·m²
    const Eigen::LDLT<Mat3> M_ldlt(M);
    LegCommands cmd;
    for (auto& c : cmd) c.stance = false, c.swing_phase = 0.2;
    const Vec3 p0(0.3, 0.1, 0.05);
    const Vec3 target = p0 + Vec3(0.05 * n(rng), 0.05 * n(rng), 0.05 * n(rng));
    cmd[2].p_des = target;
    Vec3 q = Vec3::Zero(), qd = Vec3::Zero();
    const double e0 = (target - p0).norm();
    const double dt = 1e-4;
    Vec12 tau;
    double first_step_progress = 0.0;
    for (int i = 0; i < 50000; ++i) {
      m.t = i * dt;
      m.p_WF[2] = p0 + m.J_F[2] * q;
      m.v_WF[2] = m.J_F[2] * qd;
      m.qd.segment<3>(6) = qd;
      lc.step(m, cmd, tau);
      qd += dt * M_ldlt.solve(Vec3(tau.segment<3>(6)));
      q += dt * qd;
      if (i == 0) first_step_progress = (target - p0).dot(m.J_F[2] * qd);
    }
    EXPECT_GT(first_step_progress, 0.0) << trial;  // the first push points towards the target
    const Vec3 p = p0 + m.J_F[2] * q;
    EXPECT_LT((target - p).norm(), 1e-3 * e0) << trial;
    EXPECT_EQ(lc.mode(2), LegMode::swing);
  }
}

TEST(LegController, SwingFeedforwardDampingAndClamping) {
  LegControllerSettings st;
  st.ff_mass = 1.5;
  st.joint_damping = Vec3(0.5, 0.7, 20.0);
  std::mt19937 rng(3);
  RobotMeasurement m = test::zero_measurement();
  for (int leg = 0; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
  LegCommands cmd;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    cmd[leg].stance = false;
    cmd[leg].p_des = m.p_WF[leg] + Vec3(0.01, -0.02, 0.03);
    cmd[leg].v_des = Vec3(0.1, 0.0, -0.2);
    cmd[leg].a_des = Vec3(1.0, -2.0, 3.0);
  }
  m.qd << 1, 2, 3, -1, -2, -3, 0.5, 0.5, 0.5, 0, 0, 0;
  LegController lc(st, kBigLimits);
  Vec12 tau;
  lc.step(m, cmd, tau);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 F = st.kp_swing.cwiseProduct(Vec3(0.01, -0.02, 0.03)) +
                   st.kd_swing.cwiseProduct(cmd[leg].v_des) + 1.5 * (cmd[leg].a_des + Vec3(0, 0, kGravity));
    const Vec3 expected = m.J_F[leg].transpose() * F - st.joint_damping.cwiseProduct(m.qd.segment<3>(3 * leg));
    EXPECT_LT((tau.segment<3>(3 * leg) - expected).norm(), 1e-11) << leg;
    EXPECT_EQ(lc.foot_target(leg), cmd[leg].p_des);
  }
  // Effort limits clamp each joint, keeping the sign.
  Vec12 lim = Vec12::Constant(0.5);
  LegController clamped(st, lim);
  Vec12 tau_c;
  clamped.step(m, cmd, tau_c);
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_LE(std::abs(tau_c[j]), 0.5);
    EXPECT_DOUBLE_EQ(tau_c[j], std::clamp(tau[j], -0.5, 0.5)) << j;
  }
}

TEST(LegController, EarlyTouchdownSwitchesToStanceAfterHalfSwing) {
  LegController lc({}, kBigLimits);
  RobotMeasurement m = test::zero_measurement();
  std::mt19937 rng(5);
  for (int leg = 0; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
  LegCommands cmd;
  cmd[1].stance = false;
  cmd[1].p_des = Vec3(0.1, 0.2, 0.1);
  cmd[1].F = Vec3(0.0, 0.0, 40.0);
  Vec12 tau;
  // Contact at 30 % of swing: taken as scuffing, the leg keeps swinging.
  cmd[1].swing_phase = 0.3;
  m.contact[1] = true;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(1), LegMode::swing);
  // Contact at 60 %: early touchdown, the stance law with the commanded force.
  cmd[1].swing_phase = 0.6;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(1), LegMode::early_touchdown);
  EXPECT_TRUE(lc.load_bearing()[1]);
  EXPECT_LT((tau.segment<3>(3) + m.J_F[1].transpose() * cmd[1].F).norm(), 1e-12);
  // It stays so even if the flag flickers, until the plan reaches stance.
  m.contact[1] = false;
  cmd[1].swing_phase = 0.8;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(1), LegMode::early_touchdown);
  cmd[1].stance = true;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(1), LegMode::stance);
  // Other legs were never disturbed.
  EXPECT_EQ(lc.mode(0), LegMode::stance);
}

TEST(LegController, LateTouchdownExtendsTheFootWithZeroForce) {
  LegControllerSettings st;
  st.late_descent_speed = 0.2;
  st.late_max_depth = 0.05;
  LegController lc(st, kBigLimits);
  RobotMeasurement m = test::zero_measurement();
  std::mt19937 rng(9);
  for (int leg = 0; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
  LegCommands cmd;
  Vec12 tau;
  // Swing of leg 3 ending at the target (0.2, −0.15, 0.02) without contact.
  const Vec3 target(0.2, -0.15, 0.02);
  cmd[3].stance = false;
  cmd[3].swing_phase = 0.99;
  cmd[3].p_des = target;
  m.t = 1.0;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(3), LegMode::swing);
  // The plan says stance, no contact: late touchdown. The commanded force is withheld.
  cmd[3] = LegCommand{};
  cmd[3].F = Vec3(0.0, 0.0, 200.0);
  m.t = 1.001;
  m.p_WF[3] = target;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(3), LegMode::late_touchdown);
  EXPECT_FALSE(lc.load_bearing()[3]);
  EXPECT_LT((lc.foot_target(3) - target).norm(), 1e-15);
  // 0.1 s later the target is 0.02 m lower and moves down at 0.2 m/s: foot at the old target
  // at rest gets the PD force (0, 0, −Kp·0.02 − Kd·0.2), not −Jᵀ F.
  m.t = 1.101;
  lc.step(m, cmd, tau);
  EXPECT_LT((lc.foot_target(3) - (target - Vec3(0, 0, 0.02))).norm(), 1e-12);
  const Vec3 F_pd(0.0, 0.0, -st.kp_swing.z() * 0.02 - st.kd_swing.z() * 0.2);
  EXPECT_LT((tau.segment<3>(9) - m.J_F[3].transpose() * F_pd).norm(), 1e-9);
  // The descent stops at late_max_depth.
  m.t = 2.0;
  lc.step(m, cmd, tau);
  EXPECT_LT((lc.foot_target(3) - (target - Vec3(0, 0, 0.05))).norm(), 1e-15);
  EXPECT_LT((tau.segment<3>(9) - m.J_F[3].transpose() * Vec3(0, 0, -st.kp_swing.z() * 0.05)).norm(), 1e-9);
  // Contact: stance with the commanded force.
  m.contact[3] = true;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(3), LegMode::stance);
  EXPECT_LT((tau.segment<3>(9) + m.J_F[3].transpose() * cmd[3].F).norm(), 1e-12);
}

TEST(LegController, LateTouchdownGivesUpWhenTheNextSwingStarts) {
  LegController lc({}, kBigLimits);
  RobotMeasurement m = test::zero_measurement();
  LegCommands cmd;
  Vec12 tau;
  cmd[0].stance = false;
  lc.step(m, cmd, tau);
  cmd[0].stance = true;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(0), LegMode::late_touchdown);
  cmd[0].stance = false;
  cmd[0].swing_phase = 0.0;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(0), LegMode::swing);
}

TEST(LegController, ContactLossDuringStanceKeepsStanceAndResetRestores) {
  LegController lc({}, kBigLimits);
  RobotMeasurement m = test::zero_measurement();
  LegCommands cmd;
  Vec12 tau;
  m.contact.fill(false);
  lc.step(m, cmd, tau);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_EQ(lc.mode(leg), LegMode::stance);
  cmd[2].stance = false;
  lc.step(m, cmd, tau);
  EXPECT_EQ(lc.mode(2), LegMode::swing);
  lc.reset();
  EXPECT_EQ(lc.mode(2), LegMode::stance);
}

TEST(LegController, ValidateNamesTheField) {
  LegControllerSettings st;
  st.kp_swing.y() = 0.0;
  try {
    st.validate();
    FAIL() << "kp 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "LegControllerSettings: kp_swing[1]: expected a stiffness > 0 N/m, got 0");
  }
  Vec12 lim = Vec12::Constant(10.0);
  lim[4] = 0.0;
  EXPECT_THROW(LegController({}, lim), InputError);
}

// The stance law as the force QPs see it (stance_effort_map): τ = M F + τ0 with M = −Jᵀ and
// τ0 = −D q̇, exactly what step() applies; a force whose effort row sits at a motor's limit gives
// that joint exactly the limit (unclipped, effort_ratio 1), and 10 % more is clipped (ratio 1.1).
TEST(LegController, StanceEffortMapIsTheStanceLawAndMeetsTheLimit) {
  LegControllerSettings st;
  st.joint_damping = Vec3(0.5, 0.8, 2.0);
  const Vec12 limits = (Vec12() << 30, 40, 50, 31, 41, 51, 32, 42, 52, 33, 43, 53).finished();
  LegController lc(st, limits);
  RobotMeasurement m = test::zero_measurement();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int leg = 0; leg < kNumLegs; ++leg) m.J_F[leg] = random_jacobian(rng);
  for (int j = 0; j < kNumJoints; ++j) m.qd[j] = u(rng);
  LegCommands cmd = all_stance();
  for (int leg = 0; leg < kNumLegs; ++leg) cmd[leg].F = Vec3(10.0 * u(rng), 10.0 * u(rng), 60.0 + leg);
  Vec12 tau;
  lc.step(m, cmd, tau);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Mat3 M;
    Vec3 tau_0;
    lc.stance_effort_map(m, leg, M, tau_0);
    EXPECT_EQ((M + m.J_F[leg].transpose()).cwiseAbs().maxCoeff(), 0.0) << "M = −Jᵀ exactly, leg " << leg;
    EXPECT_LT((tau_0 + st.joint_damping.cwiseProduct(m.qd.segment<3>(3 * leg))).norm(), 1e-15);
    const Vec3 want = M * cmd[leg].F + tau_0;
    ASSERT_LT(want.cwiseAbs().cwiseQuotient(limits.segment<3>(3 * leg)).maxCoeff(), 1.0) << "inside the limits";
    EXPECT_LT((tau.segment<3>(3 * leg) - want).norm(), 1e-12) << leg;
    EXPECT_LT((lc.effort_ratio().segment<3>(3 * leg) - want.cwiseAbs().cwiseQuotient(limits.segment<3>(3 * leg))).norm(),
              1e-12);
  }
  // Leg 2, joint HFE: scale F so that M F + τ0 reaches +limit on that joint (the effort row's bound).
  for (const double over : {1.0, 1.1}) {
    Mat3 M;
    Vec3 tau_0;
    lc.stance_effort_map(m, 2, M, tau_0);
    const Vec3 F0 = cmd[2].F;
    const double s = (over * limits[7] - tau_0[1]) / M.row(1).dot(F0);
    LegCommands c = cmd;
    c[2].F = s * F0;
    lc.step(m, c, tau);
    EXPECT_NEAR(lc.effort_ratio()[7], over, 1e-12);
    EXPECT_NEAR(std::abs(tau[7]), limits[7], 1e-12) << "at the bound: the limit; beyond: clipped to it";
  }
}
