// The payload identifier (ident/payload_identifier.hpp): the offset inversion against the
// SRB model's payload parameters, the settling logic, and the acceptance table of docs/ident.md on
// the MuJoCo robot (identification phase of control::OpiStandController), noise off
// and on.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/opi_stand_controller.hpp"
#include "dynamics/srb_model.hpp"
#include "dynamics/srb_params.hpp"
#include "ident/payload_identifier.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/robot_fixture.hpp"

using namespace pinnpc;
using pinnpc::ident::IdentificationSettings;
using pinnpc::ident::PayloadIdentifier;

namespace {

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

struct Outcome {
  double mass_est = 0.0, offset_err = 0.0, settled = -1.0, done = -1.0;
  bool fell = false;
};

// The identification phase with the scenario defaults (max_time 3 s) on the MuJoCo robot.
Outcome identify(double m_p, const Vec3& offset, const sim::SensorNoise& noise) {
  test_support::Robot rig(2.95, m_p, offset);
  rig.sim.set_sensor_noise(noise);
  control::OpiStandController c(rig.sim.description());
  Outcome o;
  // Until the phase is done (its last efforts not applied), at most 3001 ticks; a torso
  // contact is a fall.
  closed_loop::FallCriteria torso = test_support::no_fall_check();
  torso.torso_contact = true;
  o.fell = rig.run(c, 3.001, [&](closed_loop::LoopTick&) {
    return c.done() ? closed_loop::LoopControl::stop : closed_loop::LoopControl::next;
  }, torso).fell || rig.sim.torso_contact();
  o.mass_est = c.identifier().payload_mass();
  o.offset_err = (c.identifier().estimate().p_BP_B - offset).head<2>().norm();
  o.settled = c.identifier().settled_time();
  o.done = c.identifier().done_time();
  return o;
}

sim::SensorNoise mems_noise(unsigned long long seed) {
  sim::SensorNoise n;
  n.seed = seed;
  n.joint_torque = 0.02;
  n.joint_velocity = 0.02;
  n.imu_gyro = 0.0055;
  n.imu_acc = 0.04;
  n.imu_orientation = 0.001;
  return n;
}

const std::array<double, 4> kMasses = {25.0, 50.0, 75.0, 100.0};
const std::array<Vec3, 4> kOffsets = {Vec3(0.0, 0.0, 0.0), Vec3(0.05, 0.0, 0.0), Vec3(0.0, -0.04, 0.0),
                                      Vec3(-0.05, 0.03, 0.0)};

}  // namespace

TEST(PayloadIdentifier, OffsetInversionRecoversTheSrbModelsPayloadOffset) {
  sim::Simulator s(kModel);
  const RobotDescription& d = s.description();
  const dynamics::SrbModel srb(dynamics::srb_params_from_robot(d));
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 rpy(0.2 * U(rng), 0.2 * U(rng), 3.1 * U(rng));
    const double m_p = 50.0 + 40.0 * U(rng);
    const Vec3 offset(0.1 * U(rng), 0.1 * U(rng), 0.1 * U(rng));
    const Vec3 p = srb.payload_params(rpy, m_p, offset - d.com_B).tail<3>();
    const Mat3 R = rotation_from_rpy(rpy);
    const Mat3 I_W = R * d.inertia_B * R.transpose();
    // With the true height the inversion is exact at any attitude ...
    const Vec3 est = ident::offset_from_payload_p(p, m_p, R, I_W, d.com_B, offset.z());
    EXPECT_LT((est - offset).norm(), 1e-9) << trial;
    // ... and at a level attitude the height does not enter at all (not identifiable).
    const Vec3 p_level = srb.payload_params(Vec3(0, 0, rpy.z()), m_p, offset - d.com_B).tail<3>();
    const Mat3 R_level = rotation_from_rpy(Vec3(0, 0, rpy.z()));
    const Vec3 est0 = ident::offset_from_payload_p(p_level, m_p, R_level, R_level * d.inertia_B * R_level.transpose(),
                                                   d.com_B, 0.0);
    EXPECT_LT((est0.head<2>() - offset.head<2>()).norm(), 1e-9) << trial;
    EXPECT_EQ(est0.z(), 0.0);
  }
  // The legs' weight moment vanishes at the posture the nominal CoM is computed at.
  EXPECT_LT(ident::legs_weight_moment(d.mass_total, Mat3::Identity(), d.com_B, d.com_B).norm(), 1e-12);
  EXPECT_NEAR(ident::legs_weight_moment(50.0, Mat3::Identity(), Vec3(0.01, 0, 0), Vec3::Zero()).y(),
              50.0 * kGravity * 0.01, 1e-12);  // a weight ahead of the CoM pitches the nose down (+y)
}

TEST(PayloadIdentifier, SettingsAreValidated) {
  sim::Simulator s(kModel);
  IdentificationSettings st;
  st.e_threshold = 0.0;
  try {
    PayloadIdentifier id(s.description(), st);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "identification.e_threshold");
  }
  st = IdentificationSettings{};
  st.max_time = -1.0;
  EXPECT_THROW(st.validate(), InputError);
  st = IdentificationSettings{};
  st.law.K.x() = -1.0;
  EXPECT_THROW(st.validate(), InputError);
}

TEST(PayloadIdentifier, AcceptanceTableNoiseOff) {
  // Issue 5: |m̂_p − m_p| ≤ 2 % m_p and offset (x, y) error ≤ 1 cm within max_time 3 s.
  for (double m_p : kMasses)
    for (const Vec3& off : kOffsets) {
      const Outcome o = identify(m_p, off, sim::SensorNoise{});
      EXPECT_FALSE(o.fell);
      EXPECT_LE(std::abs(o.mass_est - m_p), 0.02 * m_p) << m_p << " kg at " << off.transpose();
      EXPECT_LE(o.offset_err, 0.01) << m_p << " kg at " << off.transpose();
      EXPECT_GT(o.done, 0.0);
      EXPECT_LE(o.done, 3.0 + 1e-6);
      // Noise-free, the laws settle (e ≤ e_threshold) before max_time in every case.
      EXPECT_GT(o.settled, 0.0) << m_p << " kg at " << off.transpose();
    }
}

TEST(PayloadIdentifier, AcceptanceTableNoiseOn) {
  // Issue 5 with noise (torque 2 %, MEMS IMU): ≤ 4 % and ≤ 2 cm.
  unsigned long long seed = 11;
  for (double m_p : kMasses)
    for (const Vec3& off : kOffsets) {
      const Outcome o = identify(m_p, off, mems_noise(seed++));
      EXPECT_FALSE(o.fell);
      EXPECT_LE(std::abs(o.mass_est - m_p), 0.04 * m_p) << m_p << " kg at " << off.transpose();
      EXPECT_LE(o.offset_err, 0.02) << m_p << " kg at " << off.transpose();
      EXPECT_LE(o.done, 3.0 + 1e-6);
    }
}

TEST(PayloadIdentifier, ResidualEstimateTracksTheTrueError) {
  // While the laws converge, ẑ (from the estimate's rate) predicts the true error of p̂ + Ψ.
  const Vec3 offset(0.05, 0.0, 0.0);
  test_support::Robot rig(0.0, 100.0, offset);
  const RobotDescription& d = rig.sim.description();
  const dynamics::SrbModel srb(dynamics::srb_params_from_robot(d));
  control::OpiStandSettings st;
  st.ident.max_time = 10.0;
  st.ident.e_threshold = 1e-3;  // keep running
  control::OpiStandController c(d, st);
  rig.run(c, 1.5);
  Vec12 tau;
  const RobotMeasurement& m = rig.sim.measure();
  c.step(m, tau);
  const Vec3 p_true = srb.payload_params(rpy_from_quat(m.quat_WB), 100.0, offset - d.com_B).tail<3>();
  const Vec3 z_true = c.identifier().payload_p() - p_true;
  EXPECT_GT(z_true.norm(), 0.3);  // still converging at t = 1.5 s
  EXPECT_LT((c.identifier().residual() - z_true).norm(), 0.15 * z_true.norm());
}

TEST(PayloadIdentifier, UpdateDoesNotAllocate) {
  sim::Simulator s(kModel);
  s.set_sensor_noise(mems_noise(3));
  control::OpiStandSettings st;
  st.ident.continuous = true;
  control::OpiStandController c(s.description(), st);
  c.reset(s.measure());
  Vec12 tau;
  for (int k = 0; k < 10; ++k) {
    c.step(s.measure(), tau);
    s.step(tau);
  }
  test_support::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) {
    const RobotMeasurement& m = s.measure();
    c.step(m, tau);
    c.observe(m);
    s.step(tau);
  }
  EXPECT_EQ(counter.count(), 0);
}
