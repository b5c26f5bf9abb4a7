#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::sim::PayloadSpec;
using pinnpc::sim::Simulator;

namespace {

using pinnpc::test_support::kKirinModel;

// Whole-robot inertia about `about` (world), from the robot's description at a pose R_WB, p_WB
// (rigid: joints at q_stand) and the payload.
Mat3 parallel_axis(double m, const Vec3& r) { return m * (r.squaredNorm() * Mat3::Identity() - r * r.transpose()); }

// Runs the stand controller for `steps` ticks.
void stand_for(Simulator& s, control::StandController& c, int steps) {
  Vec12 tau;
  for (int k = 0; k < steps; ++k) {
    const RobotMeasurement& m = s.measure();
    c.step(m, tau);
    s.step(tau);
  }
}

}  // namespace

TEST(Simulator, LoadsKirinWithTheRequiredMassesAndPosture) {
  Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  EXPECT_NEAR(d.mass_total, 50.0, 0.5);
  EXPECT_NEAR(s.total_mass(), d.mass_total, 1e-12);  // no payload: represented exactly as 0 kg
  double legs = 0.0;
  for (double ml : d.mass_leg) {
    EXPECT_LE(ml, 3.5);
    EXPECT_GT(ml, 0.0);
    legs += ml;
  }
  EXPECT_NEAR(d.mass_torso + legs, d.mass_total, 1e-12);
  EXPECT_DOUBLE_EQ(d.stand_height, 0.38);
  EXPECT_GT(d.foot_radius, 0.0);
  EXPECT_GE(d.friction, 0.8);
  for (int k = 0; k < kNumJoints; ++k) {
    EXPECT_LT(d.q_min(k), d.q_stand(k));
    EXPECT_GT(d.q_max(k), d.q_stand(k));
    EXPECT_GT(d.effort_limit(k), 0.0);
  }
  for (int l = 0; l < kNumLegs; ++l) {
    const int hfe = 3 * l + 1, kfe = 3 * l + 2;
    EXPECT_GT(std::abs(d.q_stand(hfe)), 0.1) << "hips are bent when standing";
    EXPECT_NEAR(d.q_stand(kfe), 0.5 * (d.q_min(kfe) + d.q_max(kfe)), 1e-12) << "knees at mid-travel";
  }
  // Hips: LF front-left, RF front-right, LH hind-left, RH hind-right, symmetric.
  EXPECT_GT(d.hip_B[0].x(), 0.0);
  EXPECT_GT(d.hip_B[0].y(), 0.0);
  EXPECT_LT((d.hip_B[1] - Vec3(d.hip_B[0].x(), -d.hip_B[0].y(), d.hip_B[0].z())).norm(), 1e-12);
  EXPECT_LT((d.hip_B[2] - Vec3(-d.hip_B[0].x(), d.hip_B[0].y(), d.hip_B[0].z())).norm(), 1e-12);
  EXPECT_LT((d.hip_B[3] + Vec3(d.hip_B[0].x(), d.hip_B[0].y(), -d.hip_B[0].z())).norm(), 1e-12);
  EXPECT_LT((d.inertia_B - d.inertia_B.transpose()).norm(), 1e-12);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat3>(d.inertia_B).eigenvalues().minCoeff(), 0.0);
}

TEST(Simulator, MissingOrBrokenModelIsAnInputErrorNamingTheFile) {
  try {
    Simulator s("no/such/robot.xml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "no/such/robot.xml");
    EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos);
  }
  const auto bad = std::filesystem::temp_directory_path() / "pinnpc_bad_model.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body name='torso'><freejoint/>"
                        "<geom type='sphere' size='0.1'/></body></worldbody></mujoco>";
  try {
    Simulator s(bad.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), bad.string());
    EXPECT_NE(std::string(e.what()).find("payload"), std::string::npos) << e.what();
  }
  std::filesystem::remove(bad);
}

// The MJCF's <option timestep> is checked against the simulation step, not overridden.
TEST(Simulator, ModelTimestepOtherThanTheSimulationStepIsAnInputError) {
  std::ifstream in(kKirinModel);
  std::string xml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "timestep=\"0.001\"";
  const auto at = xml.find(from);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, from.size(), "timestep=\"0.0005\"");
  const auto other = std::filesystem::temp_directory_path() / "pinnpc_test_timestep.xml";
  std::ofstream(other) << xml;
  try {
    Simulator s(other.string());
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), other.string());
    EXPECT_EQ(e.field(), "option.timestep");
    EXPECT_NE(std::string(e.what()).find("expected 0.001 s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("got 0.0005"), std::string::npos) << e.what();
  }
  sim::SimSettings st;
  st.timestep = 0.0005;  // the simulation step the model has: accepted
  EXPECT_DOUBLE_EQ(Simulator(other.string(), st).timestep(), 0.0005);
  std::filesystem::remove(other);
}

TEST(Simulator, SettingsAndPayloadAreValidated) {
  sim::SimSettings st;
  st.timestep = 0.01;
  EXPECT_THROW(st.validate(), InputError);
  PayloadSpec p;
  p.mass_kg = -1.0;
  EXPECT_THROW(p.validate(), InputError);
  p.mass_kg = 10.0;
  p.inertia = Mat3::Identity();
  (*p.inertia)(0, 1) = 0.1;  // asymmetric
  EXPECT_THROW(p.validate(), InputError);
  p.inertia = Vec3(1.0, 1.0, 3.0).asDiagonal().toDenseMatrix();  // violates I3 ≤ I1 + I2
  EXPECT_THROW(p.validate(), InputError);
  p.inertia = Vec3(1.0, 1.0, 1.5).asDiagonal().toDenseMatrix();
  EXPECT_NO_THROW(p.validate());
  Simulator s(kKirinModel);
  p.mass_kg = std::nan("");
  try {
    s.set_payload(p);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "payload.mass");
  }
  EXPECT_DOUBLE_EQ(s.payload().mass_kg, 0.0);  // unchanged
  try {
    s.set_events({{1.0, -0.2, Vec3(0, 100, 0)}}, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "pushes[0].duration");
  }
}

TEST(Simulator, ResetStandingPutsFeetOnTheFloorAtTheStandHeight) {
  Simulator s(kKirinModel);
  const double yaw = 2.95;
  s.reset_standing(yaw, Eigen::Vector2d(1.5, -0.5));
  const RobotMeasurement& m = s.measure();
  EXPECT_DOUBLE_EQ(m.t, 0.0);
  EXPECT_LT((m.p_WB - Vec3(1.5, -0.5, 0.38)).norm(), 1e-12);
  EXPECT_LT((rpy_from_quat(m.quat_WB) - Vec3(0, 0, yaw)).norm(), 1e-12);
  EXPECT_LT((m.q - s.description().q_stand).norm(), 1e-12);
  EXPECT_EQ(m.qd.norm(), 0.0);
  EXPECT_EQ(m.v_WB.norm(), 0.0);
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_NEAR(m.p_WF[l].z(), s.description().foot_radius, 1e-6) << kLegNames[l];
    // Each foot lies below its hip's HFE axis line: base frame x of foot ≈ hip x.
    const Vec3 r_B = m.quat_WB.inverse() * (m.p_WF[l] - m.p_WB);
    EXPECT_NEAR(r_B.x(), s.description().hip_B[l].x(), 1e-6) << kLegNames[l];
  }
  EXPECT_LT(s.max_foot_penetration(), 1e-6);
}

TEST(Simulator, WholeRobotInertiaMatchesMuJoCoAngularMomentum) {
  // A rigid rotation of the standing robot (joint velocities zero): L = I_W ω about the CoM and
  // P = M ω × (c − p_WB). MuJoCo computes both from its own body data (mj_subtreeVel).
  Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    s.reset_standing(3.0 * u(rng));
    VecX qpos = s.qpos(), qvel = VecX::Zero(18);
    const Quat q(qpos(3), qpos(4), qpos(5), qpos(6));
    const Vec3 omega_B(u(rng), u(rng), u(rng));
    qvel.segment<3>(3) = omega_B;
    s.set_state(qpos, qvel);
    const Mat3 R = q.toRotationMatrix();
    const sim::Momentum p = s.momentum();
    const Vec3 omega_W = R * omega_B;
    EXPECT_LT((p.angular_W - R * d.inertia_B * R.transpose() * omega_W).norm(), 1e-10);
    const Vec3 c_W = qpos.head<3>() + R * d.com_B;
    EXPECT_LT((s.com_W() - c_W).norm(), 1e-12);
    EXPECT_LT((p.linear_W - d.mass_total * omega_W.cross(c_W - qpos.head<3>())).norm(), 1e-10);
  }
}

TEST(Simulator, PayloadChangesMassComAndInertiaButKeepsTheState) {
  Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  control::StandController c(d);
  s.reset_standing(0.7, Eigen::Vector2d(0.2, 0.1));
  c.reset(s.measure());
  // Move a little so that the state is not the keyframe's.
  stand_for(s, c, 300);
  s.set_payload(PayloadSpec{30.0, Vec3(0.05, 0.0, 0.1), {}});
  stand_for(s, c, 200);
  const RobotMeasurement m0 = s.measure();
  const VecX qpos = s.qpos(), qvel = s.qvel();
  const double t = s.time();
  ASSERT_GT(qvel.norm(), 0.0);

  // A full (non-diagonal) inertia exercises the principal-axis decomposition.
  Mat3 I_p;
  I_p << 3.0, 0.4, -0.2, 0.4, 2.5, 0.3, -0.2, 0.3, 4.0;
  const PayloadSpec p{120.0, Vec3(0.08, -0.05, 0.12), I_p};
  s.set_payload(p);
  // Exact but for MuJoCo renormalizing the base quaternion in its kinematics (≤ a few ulp).
  EXPECT_LT((s.qpos() - qpos).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(s.qvel(), qvel);
  EXPECT_EQ(s.time(), t);
  EXPECT_NEAR(s.total_mass(), d.mass_total + 120.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.payload().mass_kg, 120.0);

  // CoM: mass-weighted combination of the robot's CoM (from its links at this posture) and
  // the payload's CoM (torso frame offset).
  const Mat3 R = m0.quat_WB.toRotationMatrix();
  const Vec3 payload_W = m0.p_WB + R * p.com_offset_B;
  s.set_payload(PayloadSpec{});
  const Vec3 robot_com_W = s.com_W();
  s.set_payload(p);
  const Vec3 expect_com = (d.mass_total * robot_com_W + 120.0 * payload_W) / (d.mass_total + 120.0);
  EXPECT_LT((s.com_W() - expect_com).norm(), 1e-12);

  // Inertia: a rigid rotation of the whole robot, compared with robot + payload combined by
  // the parallel-axis theorem about the common CoM.
  VecX qv = VecX::Zero(18);
  const Vec3 omega_B(0.3, -0.7, 0.5);
  qv.segment<3>(3) = omega_B;
  VecX qp = qpos;
  qp.segment(7, 12) = d.q_stand;
  s.set_state(qp, qv);
  const Vec3 robot_c = qp.head<3>() + R * d.com_B, pay_c = qp.head<3>() + R * p.com_offset_B;
  const Vec3 c_tot = (d.mass_total * robot_c + 120.0 * pay_c) / (d.mass_total + 120.0);
  const Mat3 I_tot = R * (d.inertia_B + I_p) * R.transpose() + parallel_axis(d.mass_total, robot_c - c_tot) +
                     parallel_axis(120.0, pay_c - c_tot);
  EXPECT_LT((s.momentum().angular_W - I_tot * (R * omega_B)).norm(), 1e-9);
}

TEST(Simulator, MeasurementIsConsistentWithTheIntegratedState) {
  Simulator s(kKirinModel);
  control::StandController c(s.description());
  s.reset_standing(1.0);
  c.reset(s.measure());
  s.set_events({{0.05, 0.1, Vec3(200.0, -300.0, 0.0)}}, {});
  Vec12 tau;
  for (int k = 0; k < 200; ++k) {
    const RobotMeasurement& m = s.measure();
    const Vec3 p0 = m.p_WB;
    const Quat q0 = m.quat_WB;
    c.step(m, tau);
    s.step(tau);
    const RobotMeasurement& m1 = s.measure();
    const double dt = s.timestep();
    // Semi-implicit Euler: x⁺ = x + dt v⁺ (free-joint linear velocity is world frame).
    EXPECT_LT((m1.p_WB - p0 - dt * m1.v_WB).norm(), 1e-12);
    // Quaternion: q⁺ = q ⊗ exp(ω_B dt / 2) (angular velocity in the body frame).
    const Eigen::AngleAxisd dq(q0.inverse() * m1.quat_WB);
    EXPECT_LT((dq.angle() * dq.axis() - dt * m1.omega_B).norm(), 1e-12);
    EXPECT_LT((m1.omega_W - m1.quat_WB * m1.omega_B).norm(), 1e-12);
    // IMU site = torso frame.
    EXPECT_LT(m1.imu_quat.angularDistance(m1.quat_WB), 1e-9);
    EXPECT_LT((m1.imu_gyro - m1.omega_B).norm(), 1e-12);
    // Measured effort = the (unclamped, within limits) command that acted.
    EXPECT_LT((m1.tau - tau).norm(), 1e-9);
    const VecX qpos = s.qpos(), qvel = s.qvel();
    EXPECT_LT((m1.q - qpos.tail<12>()).norm(), 1e-15);
    EXPECT_LT((m1.qd - qvel.tail<12>()).norm(), 1e-15);
  }
  // Standing still again: the accelerometer reads the specific force −g in the body frame.
  stand_for(s, c, 2000);
  const RobotMeasurement& m = s.measure();
  EXPECT_LT((m.imu_acc - (m.quat_WB.inverse() * Vec3(0, 0, kGravity))).norm(), 1e-3);
}

TEST(Simulator, FootJacobianMatchesFiniteDifferences) {
  Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0), w(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    VecX qpos = VecX::Zero(19), qvel = VecX::Zero(18);
    qpos.head<3>() = Vec3(w(rng), w(rng), 0.5 + 0.2 * w(rng));
    const Quat q = Quat(Eigen::AngleAxisd(3.0 * w(rng), Vec3::UnitZ()) *
                        Eigen::AngleAxisd(0.3 * w(rng), Vec3::UnitY()) *
                        Eigen::AngleAxisd(0.3 * w(rng), Vec3::UnitX()));
    qpos.segment<4>(3) = Vec4(q.w(), q.x(), q.y(), q.z());
    for (int k = 0; k < kNumJoints; ++k) qpos(7 + k) = d.q_min(k) + (d.q_max(k) - d.q_min(k)) * u(rng);
    for (int k = 0; k < kNumJoints; ++k) qvel(6 + k) = w(rng);
    s.set_state(qpos, qvel);
    const RobotMeasurement m = s.measure();
    const double h = 1e-6;
    for (int l = 0; l < kNumLegs; ++l) {
      Mat3 J_fd;
      for (int j = 0; j < 3; ++j) {
        VecX qp = qpos, qm = qpos;
        qp(7 + 3 * l + j) += h;
        qm(7 + 3 * l + j) -= h;
        s.set_state(qp, qvel);
        const Vec3 pp = s.measure().p_WF[l];
        s.set_state(qm, qvel);
        const Vec3 pm = s.measure().p_WF[l];
        J_fd.col(j) = (pp - pm) / (2 * h);
      }
      // Central differences: truncation O(h²·|p'''|) ≈ 1e-12, rounding ≈ 1e-16/h = 1e-10.
      EXPECT_LT((m.J_F[l] - J_fd).cwiseAbs().maxCoeff(), 1e-8) << kLegNames[l];
      // Base at rest: the foot velocity is the leg Jacobian times the leg's joint rates.
      EXPECT_LT((m.v_WF[l] - m.J_F[l] * m.qd.segment<3>(3 * l)).norm(), 1e-12) << kLegNames[l];
    }
  }
}

TEST(Simulator, EffortsAreClampedToTheLimitsUnlessDisabled) {
  Simulator s(kKirinModel);
  const Vec12 lim = s.description().effort_limit;
  Vec12 tau;
  for (int k = 0; k < kNumJoints; ++k) tau(k) = (k % 2 ? 3.0 : -3.0) * lim(k);
  s.step(tau);
  EXPECT_LT((s.measure().tau - lim.cwiseProduct(tau.cwiseSign())).norm(), 1e-9);

  sim::SimSettings raw;
  raw.clamp_torques = false;
  Simulator u(kKirinModel, raw);
  u.step(tau);
  EXPECT_LT((u.measure().tau - tau).norm(), 1e-6);
}

TEST(Simulator, PayloadEventChangesTheMassAtItsTime) {
  Simulator s(kKirinModel);
  control::StandController c(s.description());
  s.reset_standing(0.0);
  c.reset(s.measure());
  s.set_events({}, {{0.25, PayloadSpec{40.0, Vec3(0.1, 0.0, 0.0), {}}}, {0.5, PayloadSpec{80.0, Vec3::Zero(), {}}}});
  Vec12 tau;
  const double m0 = s.description().mass_total;
  for (int k = 0; k < 700; ++k) {
    const RobotMeasurement& m = s.measure();
    const double expect = m.t < 0.25 - 1e-9 ? m0 : (m.t < 0.5 - 1e-9 ? m0 + 40.0 : m0 + 80.0);
    ASSERT_NEAR(s.total_mass(), expect, 1e-9) << "t = " << m.t;
    c.step(m, tau);
    s.step(tau);
  }
  EXPECT_DOUBLE_EQ(s.payload().mass_kg, 80.0);
  // Re-armed by reset: the first event applies again at its time.
  s.set_payload(PayloadSpec{});
  s.reset_standing(0.0);
  for (int k = 0; k < 250; ++k) s.step(Vec12::Zero());
  EXPECT_NEAR(s.total_mass(), m0, 1e-9);
  s.measure();
  EXPECT_NEAR(s.total_mass(), m0 + 40.0, 1e-9);
}

TEST(Simulator, PushIsAnImpulseOnTheRobot) {
  // Impulse–momentum: over [0, T], ΔP = Σ dt (F_push + Σ F_contact) − M g T e_z, with the
  // contact forces as measured. Then the push must have moved the robot compared to none.
  auto run = [](bool push, Vec3& dP, Vec3& impulse, Vec3& y_end) {
    Simulator s(kKirinModel);
    control::StandController c(s.description());
    s.reset_standing(0.0);
    c.reset(s.measure());
    const Vec3 F_push(0.0, 400.0, 0.0);
    if (push) s.set_events({{0.2, 0.2, F_push}}, {});
    const double dt = s.timestep(), M = s.total_mass();
    const Vec3 P0 = s.momentum().linear_W;
    impulse.setZero();
    Vec12 tau;
    for (int k = 0; k < 600; ++k) {
      const RobotMeasurement& m = s.measure();
      const bool pushing = push && m.t >= 0.2 - 0.5 * dt && m.t < 0.4 - 0.5 * dt;
      c.step(m, tau);
      s.step(tau);
      // Contact forces reported at the next tick are those of this step.
      Vec3 F = pushing ? F_push : Vec3::Zero();
      for (const Vec3& f : s.measure().F_contact_W) F += f;
      impulse += dt * (F - M * kGravity * Vec3::UnitZ());
    }
    dP = s.momentum().linear_W - P0;
    y_end = s.com_W();
  };
  Vec3 dP, J, com_push, dP0, J0, com_still;
  run(true, dP, J, com_push);
  run(false, dP0, J0, com_still);
  const double push_impulse = 400.0 * 0.2;
  EXPECT_LT((dP - J).norm(), 1e-3 * push_impulse);
  EXPECT_LT((dP0 - J0).norm(), 1e-3 * push_impulse);
  EXPECT_GT(com_push.y() - com_still.y(), 0.03);
}

TEST(Simulator, MeasureAndStepDoNotAllocate) {
  Simulator s(kKirinModel);
  control::StandController c(s.description());
  s.reset_standing(0.3);
  c.reset(s.measure());
  s.set_events({{0.01, 0.02, Vec3(50, 0, 0)}}, {});
  Vec12 tau = Vec12::Zero();
  test_support::AllocationCounter counter;
  for (int k = 0; k < 100; ++k) {
    const RobotMeasurement& m = s.measure();
    c.step(m, tau);
    s.step(tau);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_FALSE(s.diverged());
}
