// The gap to a real robot in the simulator (docs/robustness.md): model mismatch, the motors and
// the control path's delays, IMU biases, ground friction, moving payloads — each against what
// its definition implies, measured in the simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"
#include "support/models.hpp"

using namespace pinnpc;
using pinnpc::sim::Simulator;
using pinnpc::sim::SimSettings;

namespace {

using pinnpc::test_support::kKirinModel;

// The robot lifted to `z` (feet in the air), legs at the keyframe, at rest.
void lift(Simulator& s, double z) {
  VecX q = s.qpos(), v = VecX::Zero(s.qvel().size());
  q(2) = z;
  s.set_state(q, v);
}

}  // namespace

TEST(ModelMismatch, TheDescriptionStaysNominalAndTheMeasurementKinematicsToo) {
  SimSettings st;
  st.mismatch.torso_mass = 0.2;
  st.mismatch.leg_mass = -0.1;
  st.mismatch.com_shift_B = Vec3(0.02, -0.01, 0.0);
  st.mismatch.leg_length_m = {0.01, 0.01, 0.01, 0.01};
  Simulator nominal(kKirinModel), real(kKirinModel, st);
  const RobotDescription& dn = nominal.description();
  const RobotDescription& dr = real.description();
  EXPECT_EQ(dr.mass_total, dn.mass_total);
  EXPECT_EQ(dr.com_B, dn.com_B);
  EXPECT_EQ(dr.stand_height, dn.stand_height);
  double legs = 0.0;
  for (double m : dn.mass_leg) legs += m;
  // The simulated robot is heavier by 20 % of the torso less 10 % of the legs.
  EXPECT_NEAR(real.total_mass() - nominal.total_mass(), 0.2 * dn.mass_torso - 0.1 * legs, 1e-9);
  // It stands higher on its longer legs, feet on the floor: by 10 mm × the cosine of the
  // shanks' tilt from the vertical at the stand pose (≈ 19° on Kirin).
  const double rise = real.qpos()(2) - nominal.qpos()(2);
  EXPECT_GT(rise, 0.009);
  EXPECT_LE(rise, 0.01);
  EXPECT_LT(real.max_foot_penetration(), 1e-3);
  // At the same state the measurement's kinematics and model terms are the nominal model's.
  const VecX q = real.qpos(), v = VecX::Constant(real.qvel().size(), 0.3);
  nominal.set_state(q, v);
  real.set_state(q, v);
  const RobotMeasurement& mn = nominal.measure();
  const RobotMeasurement& mr = real.measure();
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_LT((mr.p_WF[l] - mn.p_WF[l]).norm(), 1e-12) << l;
    EXPECT_LT((mr.v_WF[l] - mn.v_WF[l]).norm(), 1e-12) << l;
    EXPECT_LT((mr.J_F[l] - mn.J_F[l]).norm(), 1e-12) << l;
    EXPECT_LT((mr.r_BF_B[l] - mn.r_BF_B[l]).norm(), 1e-12) << l;
  }
  EXPECT_LT((mr.tau_gravity - mn.tau_gravity).norm(), 1e-9);
  EXPECT_LT((mr.com_robot_B - mn.com_robot_B).norm(), 1e-12);
  // ... while the physics is the edited robot's: its feet are `rise` lower than the model says.
  real.reset_standing(0.0);
  nominal.reset_standing(0.0);
  for (int l = 0; l < kNumLegs; ++l)
    EXPECT_NEAR(real.measure().p_WF[l].z() - nominal.measure().p_WF[l].z(), rise, 1e-9) << l;
}

TEST(ModelMismatch, MotorStrengthScalesTheDeliveredEffortNotTheMeasuredOne) {
  SimSettings st;
  st.mismatch.motor_strength(2) = 0.2;  // LF knee
  Simulator nominal(kKirinModel), real(kKirinModel, st);
  // Feet in the air: the knee's velocity change over one step is affine in its effort.
  auto dqd = [](Simulator& s, double u) {
    lift(s, 2.0);
    Vec12 tau = Vec12::Zero();
    tau(2) = u;
    s.step(tau);
    const double qd = s.measure().qd(2);
    return std::pair{qd, s.measure().tau(2)};
  };
  const double u = 500.0;
  const auto [n1, tn] = dqd(nominal, u);
  const double n0 = dqd(nominal, 0.0).first;
  const auto [r1, tr] = dqd(real, u);
  const double r0 = dqd(real, 0.0).first;
  EXPECT_NEAR((r1 - r0) / (n1 - n0), 1.2, 1e-6);
  EXPECT_NEAR(tr, u, 1e-9);  // the drive reads the command (nominal torque constant)
  EXPECT_NEAR(tn, u, 1e-9);
}

TEST(Actuators, TheCommandReachesTheMotorKTicksLate) {
  SimSettings st;
  st.actuators.command_delay_ticks = 3;
  Simulator s(kKirinModel, st);
  lift(s, 2.0);
  std::vector<double> applied;
  for (int k = 0; k < 10; ++k) {
    Vec12 tau = Vec12::Zero();
    tau(1) = 10.0 * (k + 1);  // LF hip flexion
    s.step(tau);
    applied.push_back(s.measure().tau(1));
  }
  // Tick k applies the command of tick k − 3; before the first command: that command.
  for (int k = 0; k < 10; ++k) EXPECT_NEAR(applied[k], 10.0 * (std::max(k - 3, 0) + 1), 1e-9) << k;
}

TEST(Actuators, TheLagIsFirstOrderAndTheSpeedLimitLinear) {
  SimSettings st;
  st.actuators.lag_s = 0.01;
  Simulator s(kKirinModel, st);
  lift(s, 2.0);
  Vec12 tau = Vec12::Zero();
  s.step(tau);  // primes the lag at 0
  tau(1) = 100.0;
  for (int k = 1; k <= 20; ++k) {
    s.step(tau);
    EXPECT_NEAR(s.measure().tau(1), 100.0 * (1.0 - std::exp(-0.001 * k / 0.01)), 1e-9) << k;
  }
  SimSettings sp;
  sp.actuators.no_load_speed_hinge = 20.0;
  Simulator v(kKirinModel, sp);
  const double limit = v.description().effort_limit(1);
  for (const double qd : {-5.0, 0.0, 5.0, 15.0, 25.0}) {
    lift(v, 2.0);
    VecX q = v.qpos(), w = VecX::Zero(v.qvel().size());
    w(6 + 1) = qd;  // LF HFE's dof
    v.set_state(q, w);
    Vec12 u = Vec12::Zero();
    u(1) = 2.0 * limit;  // asks for more than the motor has
    v.step(u);
    const double expected = limit * std::clamp(1.0 - qd / 20.0, 0.0, 1.0);
    EXPECT_NEAR(v.measure().tau(1), expected, 1e-9) << qd;
  }
}

TEST(Actuators, ADelayedMeasurementIsTheOneKTicksAgoWithTheTruthCurrent) {
  SimSettings st;
  st.actuators.measurement_delay_ticks = 4;
  Simulator delayed(kKirinModel, st), now(kKirinModel);
  control::StandController c(now.description());
  c.reset(now.measure());
  std::vector<RobotMeasurement> history;
  for (int k = 0; k < 30; ++k) {
    const RobotMeasurement& m = now.measure();
    history.push_back(m);
    const RobotMeasurement& md = delayed.measure();
    const RobotMeasurement& old = history[static_cast<std::size_t>(std::max(k - 4, 0))];
    EXPECT_EQ(md.q, old.q) << k;
    EXPECT_EQ(md.imu_acc, old.imu_acc) << k;
    EXPECT_EQ(md.p_WF[2], old.p_WF[2]) << k;
    EXPECT_EQ(md.t, m.t) << k;
    EXPECT_EQ(md.p_WB, m.p_WB) << k;
    EXPECT_EQ(&delayed.measure(), &md);  // repeated calls: the same
    EXPECT_EQ(delayed.measure().q, old.q);
    Vec12 tau;
    c.step(m, tau);  // both driven by the undelayed loop's efforts
    now.step(tau);
    delayed.step(tau);
  }
  // The control path allocates nothing.
  test_support::AllocationCounter count;
  for (int k = 0; k < 50; ++k) {
    Vec12 tau = Vec12::Zero();
    delayed.measure();
    delayed.step(tau);
  }
  EXPECT_EQ(count.count(), 0);
}

TEST(ImuBias, AConstantBiasPlusTheYawItIntegrates) {
  sim::SensorNoise n;
  n.seed = 7;
  n.imu_gyro_bias = 0.01;
  n.imu_acc_bias = 0.1;
  Simulator s(kKirinModel);
  s.set_sensor_noise(n);
  control::StandController c(s.description());
  c.reset(s.measure());
  Vec3 bias0 = Vec3::Zero();
  for (int k = 0; k < 500; ++k) {
    const RobotMeasurement& m = s.measure();
    const Vec3 bias = m.imu_gyro - m.omega_B;
    if (k == 0) {
      bias0 = bias;
    } else {
      EXPECT_LT((bias - bias0).norm(), 1e-12) << k;
    }
    // The attitude's yaw error is the z bias integrated (roll and pitch exact).
    const Vec3 err = rpy_from_quat(m.imu_quat * m.quat_WB.conjugate());
    EXPECT_NEAR(err.z(), bias0.z() * m.t, 1e-9) << k;
    EXPECT_NEAR(err.x(), 0.0, 1e-9);
    Vec12 tau;
    c.step(m, tau);
    s.step(tau);
  }
  EXPECT_GT(bias0.norm(), 1e-4);  // drawn: N(0, 0.01²) per axis
  EXPECT_LT(bias0.norm(), 0.06);
  // The same seed draws the same bias; no bias: the sequence it always drew.
  Simulator t(kKirinModel);
  t.set_sensor_noise(n);
  EXPECT_EQ(t.measure().imu_gyro - t.measure().omega_B, bias0);
}

TEST(GroundFriction, ARobotStandingOnIceSlidesUnderAPushItHoldsOnRubber) {
  auto slide = [](double mu) {
    SimSettings st;
    st.ground_friction = mu;
    Simulator s(kKirinModel, st);
    control::StandController c(s.description());
    c.reset(s.measure());
    const double weight = s.total_mass() * 9.81;
    s.set_events({{0.5, 1.0, Vec3(0.3 * weight, 0.0, 0.0)}}, {});
    Vec12 tau;
    for (int k = 0; k < 1500; ++k) {
      const RobotMeasurement& m = s.measure();
      c.step(m, tau);
      s.step(tau);
    }
    // The feet's travel along the push.
    return s.measure().p_WF[0].x();
  };
  const double start = Simulator(kKirinModel).measure().p_WF[0].x();
  EXPECT_GT(slide(0.1) - start, 0.2);            // μ = 0.1 < 0.3: the feet slide
  EXPECT_LT(std::abs(slide(1.0) - start), 0.02);  // μ = 1: they hold
}

TEST(PayloadMotion, ASloshingMassOscillatesAtItsSpringsFrequency) {
  SimSettings st;
  st.payload_motion.type = sim::PayloadMotion::Type::slosh;
  st.payload_motion.fraction = 0.5;
  st.payload_motion.frequency_hz = 2.0;
  st.payload_motion.damping_ratio = 0.0;
  st.payload_motion.range_m = 0.2;
  Simulator s(kKirinModel, st);
  sim::PayloadSpec p;
  p.mass_kg = 40.0;
  s.set_payload(p);
  const double total = s.total_mass();
  EXPECT_NEAR(total, s.description().mass_total + 40.0, 1e-9);
  ASSERT_EQ(s.qpos().size(), 7 + kNumJoints + 2);
  // In free fall (high above the floor) the mass, 2 cm off its rest, swings at
  // f √(1 + m_s / (M − m_s)) relative to the rest of the robot.
  VecX q = s.qpos(), v = VecX::Zero(s.qvel().size());
  q(2) = 20.0;
  q(7 + kNumJoints) = 0.02;
  s.set_state(q, v);
  std::vector<double> x, t;
  for (int k = 0; k < 1500; ++k) {
    s.step(Vec12::Zero());
    x.push_back(s.qpos()(7 + kNumJoints));
    t.push_back(s.time());
  }
  std::vector<double> crossings;  // downward zero crossings, interpolated
  for (std::size_t i = 1; i < x.size(); ++i)
    if (x[i - 1] > 0.0 && x[i] <= 0.0) crossings.push_back(t[i - 1] + (t[i] - t[i - 1]) * x[i - 1] / (x[i - 1] - x[i]));
  ASSERT_GE(crossings.size(), 2u);
  const double period = (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1);
  const double expected = 2.0 * std::sqrt(1.0 + 20.0 / (total - 20.0));
  EXPECT_NEAR(1.0 / period, expected, 0.02 * expected);
  // The payload truth is the static one.
  EXPECT_EQ(s.payload().mass_kg, 40.0);
}

TEST(Realism, BadValuesNameTheirField) {
  auto refused = [](const SimSettings& st, const std::string& field) {
    try {
      Simulator s(kKirinModel, st);
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      return;
    }
    ADD_FAILURE() << field << " accepted";
  };
  SimSettings a;
  a.mismatch.torso_mass = -0.9;
  refused(a, "mismatch.torso_mass");
  SimSettings b;
  b.actuators.command_delay_ticks = 51;
  refused(b, "actuators.command_delay");
  SimSettings c;
  c.ground_friction = 0.01;
  refused(c, "terrain.friction");
  SimSettings d;
  d.payload_motion.type = sim::PayloadMotion::Type::slosh;
  d.payload_motion.fraction = 0.0;
  refused(d, "payload.motion.fraction");
}
