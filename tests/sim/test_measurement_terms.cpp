// The robot-model terms of the measurement (legs' gravity efforts, robot CoM) and the
// seeded sensor noise of Simulator::measure().
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "sim/simulator.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::sim::SensorNoise;
using pinnpc::sim::Simulator;

namespace {

using pinnpc::test_support::kKirinModel;

// Potential energy of the robot without payload, J: m g z_com with z_com from the base pose
// and com_robot_B.
double potential(Simulator& s) {
  const RobotMeasurement& m = s.measure();
  return s.description().mass_total * kGravity * (m.p_WB + m.quat_WB * m.com_robot_B).z();
}

}  // namespace

TEST(MeasurementTerms, LegGravityEffortsAreTheGradientOfThePotentialEnergy) {
  // τ_g = ∂V/∂q at fixed base: central differences of V(q) through set_state.
  Simulator s(kKirinModel);
  s.reset_standing(0.7);
  VecX qpos = s.qpos(), qvel = VecX::Zero(s.qvel().size());
  // A tilted base and a non-standing posture, so that every joint carries some weight.
  const Quat q_base = Quat(Eigen::AngleAxisd(0.7, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.2, Vec3(1, 1, 0).normalized()));
  qpos.segment<4>(3) << q_base.w(), q_base.x(), q_base.y(), q_base.z();
  for (int k = 0; k < kNumJoints; ++k) qpos(7 + k) += (k % 3 == 2 ? 0.03 : 0.15) * std::sin(1.0 + k);
  s.set_state(qpos, qvel);
  const Vec12 tau_g = s.measure().tau_gravity;
  const double h = 1e-6;
  for (int k = 0; k < kNumJoints; ++k) {
    VecX qp = qpos, qm = qpos;
    qp(7 + k) += h;
    qm(7 + k) -= h;
    s.set_state(qp, qvel);
    const double Vp = potential(s);
    s.set_state(qm, qvel);
    const double Vm = potential(s);
    const double fd = (Vp - Vm) / (2 * h);
    EXPECT_NEAR(tau_g(k), fd, 1e-6 * (1.0 + std::abs(fd))) << kLegNames[k / 3] << " joint " << k % 3;
  }
  EXPECT_GT(tau_g.cwiseAbs().maxCoeff(), 1.0);
}

TEST(MeasurementTerms, RobotComIsTheDescriptionsAtTheStandingPoseAndExcludesThePayload) {
  Simulator s(kKirinModel);
  s.reset_standing(-1.2);
  EXPECT_LT((s.measure().com_robot_B - s.description().com_B).norm(), 1e-9);
  sim::PayloadSpec p;
  p.mass_kg = 80.0;
  p.com_offset_B = Vec3(0.1, -0.05, 0.05);
  s.set_payload(p);
  const RobotMeasurement& m = s.measure();
  EXPECT_LT((m.com_robot_B - s.description().com_B).norm(), 1e-9);
  // The simulator's whole CoM includes the payload.
  const Vec3 com_all_B = m.quat_WB.inverse() * (s.com_W() - m.p_WB);
  const double M = s.description().mass_total;
  EXPECT_LT((com_all_B - (M * m.com_robot_B + 80.0 * p.com_offset_B) / (M + 80.0)).norm(), 1e-9);
}

TEST(SensorNoise, IsSeededWhiteGaussianWithTheGivenSigmas) {
  Simulator clean(kKirinModel), noisy(kKirinModel), again(kKirinModel), other(kKirinModel);
  SensorNoise n;
  n.joint_torque = 0.02;
  n.joint_velocity = 0.05;
  n.imu_gyro = 0.0055;
  n.imu_acc = 0.04;
  n.imu_orientation = 0.002;
  n.seed = 42;
  noisy.set_sensor_noise(n);
  again.set_sensor_noise(n);
  n.seed = 43;
  other.set_sensor_noise(n);

  // Identical efforts on all four: the noise is the only difference.
  Vec12 tau;
  tau.setConstant(5.0);
  for (int l = 0; l < kNumLegs; ++l) tau(3 * l + 2) = 400.0;
  const int N = 4000;
  double s_gyro = 0, s_acc = 0, s_qd = 0, s_tau = 0, s_ori = 0;
  bool differs = false;
  for (Simulator* s : {&clean, &noisy, &again, &other}) s->step(tau);
  for (int k = 0; k < N; ++k) {
    const RobotMeasurement& c = clean.measure();
    const RobotMeasurement& a = noisy.measure();
    const RobotMeasurement& b = again.measure();
    const RobotMeasurement& o = other.measure();
    // Same seed, same sequence; a repeated measure() returns the same draw.
    ASSERT_EQ(a.imu_gyro, b.imu_gyro);
    ASSERT_EQ(a.tau, b.tau);
    ASSERT_EQ(noisy.measure().imu_acc, a.imu_acc);
    differs |= o.imu_gyro != a.imu_gyro;
    // Noise-free channels are the truth.
    ASSERT_LT((c.imu_gyro - c.omega_B).norm(), 1e-12);
    ASSERT_EQ(a.q, c.q);
    ASSERT_EQ(a.p_WB, c.p_WB);
    ASSERT_EQ(a.F_contact_W[0], c.F_contact_W[0]);
    s_gyro += (a.imu_gyro - c.imu_gyro).squaredNorm() / 3;
    s_acc += (a.imu_acc - c.imu_acc).squaredNorm() / 3;
    s_qd += (a.qd - c.qd).squaredNorm() / 12;
    for (int l = 0; l < kNumLegs; ++l) {
      const double rel = a.tau(3 * l + 2) / c.tau(3 * l + 2) - 1.0;
      s_tau += rel * rel / 4;
    }
    const Eigen::AngleAxisd d(c.imu_quat.inverse() * a.imu_quat);
    s_ori += d.angle() * d.angle() / 3;
    for (Simulator* s : {&clean, &noisy, &again, &other}) s->step(tau);
  }
  EXPECT_TRUE(differs);
  // Sample standard deviations within 5 % (N = 4000 draws per channel: σ̂/σ − 1 ≈ ±1.1 %).
  EXPECT_NEAR(std::sqrt(s_gyro / N), 0.0055, 0.05 * 0.0055);
  EXPECT_NEAR(std::sqrt(s_acc / N), 0.04, 0.05 * 0.04);
  EXPECT_NEAR(std::sqrt(s_qd / N), 0.05, 0.05 * 0.05);
  EXPECT_NEAR(std::sqrt(s_tau / N), 0.02, 0.05 * 0.02);
  EXPECT_NEAR(std::sqrt(s_ori / N), 0.002, 0.05 * 0.002);
}

TEST(SensorNoise, ResetReseedsAndBadSigmasAreRejected) {
  Simulator s(kKirinModel);
  SensorNoise n;
  n.imu_gyro = 0.01;
  n.seed = 5;
  s.set_sensor_noise(n);
  EXPECT_EQ(s.sensor_noise().imu_gyro, 0.01);
  const Vec3 first = s.measure().imu_gyro;
  Vec12 tau = Vec12::Zero();
  for (int k = 0; k < 10; ++k) {
    s.step(tau);
    s.measure();
  }
  s.reset_standing(0.0);
  EXPECT_EQ(s.measure().imu_gyro, first);
  n.imu_acc = -1.0;
  try {
    s.set_sensor_noise(n);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "noise.imu_acc");
  }
  n.imu_acc = 0.0;
  n.joint_torque = std::nan("");
  EXPECT_THROW(n.validate(), InputError);
}
