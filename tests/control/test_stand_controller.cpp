#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/stand_controller.hpp"
#include "sim/simulator.hpp"
#include "support/robot_fixture.hpp"
#include "support/alloc_counter.hpp"
#include "support/models.hpp"

using pinnpc::closed_loop::FallCriteria;

using namespace pinnpc;
using pinnpc::control::StandController;
using pinnpc::control::StandSettings;

namespace {

using pinnpc::test_support::kKirinModel;

// A measurement at the standing posture with random foot Jacobians (the controller must use
// whatever Jacobian it is given).
RobotMeasurement standing_measurement(const RobotDescription& d, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RobotMeasurement m;
  m.q = d.q_stand;
  for (auto& J : m.J_F) J = Mat3::NullaryExpr([&] { return u(rng); });
  m.p_WB = Vec3(0.3, -0.2, d.stand_height);
  m.quat_WB = Quat(Eigen::AngleAxisd(1.2, Vec3::UnitZ()));
  return m;
}

}  // namespace

TEST(StandController, SettingsAreValidated) {
  sim::Simulator s(kKirinModel);
  StandSettings st;
  st.kp.y() = 0.0;
  try {
    StandController c(s.description(), st);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "controller.kp");
  }
  st = StandSettings{};
  st.ki.z() = -1.0;
  EXPECT_THROW(st.validate(), InputError);
  st = StandSettings{};
  st.kd.x() = std::nan("");
  EXPECT_THROW(st.validate(), InputError);
  StandController c(s.description());
  EXPECT_THROW(c.set_payload_mass(-3.0), InputError);
}

TEST(StandController, GravityFeedForwardIsMinusJacobianTransposeTimesWeightShare) {
  sim::Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  std::mt19937 rng(3);
  const RobotMeasurement m = standing_measurement(d, rng);
  for (bool oracle : {false, true}) {
    StandSettings st;
    st.mass_model = oracle;
    StandController c(d, st);
    c.set_payload_mass(100.0);
    const double mass = d.mass_total + (oracle ? 100.0 : 0.0);
    EXPECT_DOUBLE_EQ(c.model_mass(), mass);
    c.reset(m);
    Vec12 tau;
    c.step(m, tau);  // at the posture, at rest, integral empty: feed-forward only
    for (int l = 0; l < kNumLegs; ++l) {
      const Vec3 F(0.0, 0.0, mass * kGravity / 4.0);
      EXPECT_LT((tau.segment<3>(3 * l) + m.J_F[l].transpose() * F).norm(), 1e-9);
      EXPECT_LT((c.telemetry().u_cmd.segment<3>(3 * l) - F).norm(), 1e-12);
    }
    EXPECT_DOUBLE_EQ(c.telemetry().mass_est_kg, oracle ? 100.0 : 0.0);
  }
}

TEST(StandController, PidTermsHaveTheGainsAndTheIntegralIsClamped) {
  sim::Simulator s(kKirinModel);
  const RobotDescription& d = s.description();
  std::mt19937 rng(4);
  RobotMeasurement m = standing_measurement(d, rng);
  StandSettings st;
  StandController c(d, st);
  c.reset(m);
  Vec12 tau_ff;
  c.step(m, tau_ff);

  // One tick later with a posture error e and rates q̇: τ − τ_ff = Kp e − Kd q̇ + Ki e dt.
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  // |e| ∈ [5, 10] mrad | mm so that every integral saturates well within the run below.
  const Vec12 e = Vec12::NullaryExpr([&] {
    const double r = u(rng);
    return std::copysign(0.005 + 0.005 * std::abs(r), r);
  });
  const Vec12 qd = Vec12::NullaryExpr([&] { return u(rng); });
  m.q = d.q_stand - e;
  m.qd = qd;
  m.t = 0.001;
  Vec12 tau;
  c.step(m, tau);
  for (int k = 0; k < kNumJoints; ++k) {
    const int j = k % 3;
    const double expect = st.kp(j) * e(k) - st.kd(j) * qd(k) + st.ki(j) * e(k) * 0.001;
    EXPECT_NEAR(tau(k) - tau_ff(k), expect, 1e-9) << k;
  }
  // Held for a long time, the integral saturates at its limit.
  m.qd.setZero();
  for (int i = 2; i < 200000; ++i) {
    m.t = 0.001 * i;
    c.step(m, tau);
  }
  for (int k = 0; k < kNumJoints; ++k) {
    const int j = k % 3;
    const double expect = st.kp(j) * e(k) + std::copysign(st.integral_limit(j), e(k));
    EXPECT_NEAR(tau(k) - tau_ff(k), expect, 1e-6) << k;
  }
}

TEST(StandController, StepDoesNotAllocate) {
  sim::Simulator s(kKirinModel);
  StandController c(s.description());
  s.reset_standing(0.0);
  c.reset(s.measure());
  Vec12 tau;
  const RobotMeasurement& m = s.measure();
  test_support::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) c.step(m, tau);
  EXPECT_EQ(counter.count(), 0);
}

// Acceptance: 10 s standing with an unknown payload (nominal mass model). After the
// integral has removed the sag (window t ≥ 2 s: the slowest loop, the KFE integral, has
// time constant Kp/Ki = 0.5 s, so 2 s is four of them), the base height is within 1 cm of
// 0.38 m and roll/pitch within 0.02 rad. Throughout: foot penetration < 5 mm, measured
// efforts within the limits, torso never touches the floor. Standing still (last second),
// the ground forces carry the total weight (within 2 %).
struct StandCase {
  double mass;
  Vec3 offset;
};

class StandWithPayload : public ::testing::TestWithParam<StandCase> {};

TEST_P(StandWithPayload, HoldsHeightAndAttitude) {
  const StandCase pc = GetParam();
  test_support::Robot rig;
  sim::Simulator& s = rig.sim;
  const RobotDescription& d = s.description();
  s.set_payload(sim::PayloadSpec{pc.mass, pc.offset, {}});
  const double yaw = 2.95;
  s.reset_standing(yaw, Eigen::Vector2d(0.5, -1.0));
  StandController c(d);
  const std::array<Vec3, kNumLegs> feet0 = s.measure().p_WF;
  double max_dz = 0.0, max_tilt = 0.0, max_pen = 0.0, max_effort_excess = -1e9, max_weight_err = 0.0;
  const double weight = s.total_mass() * kGravity;
  // The checks of every state of the 10 s, t = 0 … 10 s (the last one after the loop).
  const auto check = [&](const RobotMeasurement& m) {
    max_pen = std::max(max_pen, s.max_foot_penetration());
    max_effort_excess = std::max(max_effort_excess, (m.tau.cwiseAbs() - d.effort_limit).maxCoeff());
    if (m.t >= 2.0 - 1e-9) {
      const Vec3 rpy = rpy_from_quat(m.quat_WB);
      max_dz = std::max(max_dz, std::abs(m.p_WB.z() - 0.38));
      max_tilt = std::max({max_tilt, std::abs(rpy.x()), std::abs(rpy.y())});
    }
    if (m.t >= 9.0 - 1e-9) {
      Vec3 F = Vec3::Zero();
      for (const Vec3& f : m.F_contact_W) F += f;
      max_weight_err = std::max(max_weight_err, (F - Vec3(0, 0, weight)).norm() / weight);
      for (int l = 0; l < kNumLegs; ++l) EXPECT_TRUE(m.contact[l]);
    }
  };
  closed_loop::FallCriteria torso = test_support::no_fall_check();
  torso.torso_contact = true;
  const closed_loop::LoopResult r = rig.run(c, 10.0, [&](closed_loop::LoopTick& t) {
    check(t.m);
    return closed_loop::LoopControl::next;
  }, torso);
  ASSERT_FALSE(r.fell) << "t = " << r.fell_time_s;
  ASSERT_FALSE(s.torso_contact()) << "t = " << s.time();
  check(s.measure());
  EXPECT_LT(max_dz, 0.01);
  EXPECT_LT(max_tilt, 0.02);
  EXPECT_LT(max_pen, 0.005);
  EXPECT_LE(max_effort_excess, 1e-9);
  EXPECT_LT(max_weight_err, 0.02);
  EXPECT_FALSE(s.diverged());
  // Feet do not creep on the floor (elliptic cones, impratio 100): < 5 mm in 10 s.
  for (int l = 0; l < kNumLegs; ++l)
    EXPECT_LT((s.measure().p_WF[l] - feet0[l]).head<2>().norm(), 0.005) << kLegNames[l];
  // Telemetry: the state is the measurement truth, the reference the standing pose.
  const RobotMeasurement& m = s.measure();
  const auto& tel = c.telemetry();
  EXPECT_LT((tel.x.segment<3>(sx::p) - m.p_WB).norm(), 1e-6);
  EXPECT_LT((tel.x_ref.segment<3>(sx::p) - Vec3(0.5, -1.0, 0.38)).norm(), 1e-12);
  EXPECT_NEAR(tel.x_ref(sx::theta + 2), yaw, 1e-12);
  EXPECT_NEAR(tel.x(sx::theta + 2), yaw, 0.02);
  RecordProperty("max_height_error_mm", std::to_string(1e3 * max_dz));
  RecordProperty("max_tilt_mrad", std::to_string(1e3 * max_tilt));
  RecordProperty("max_penetration_mm", std::to_string(1e3 * max_pen));
}

INSTANTIATE_TEST_SUITE_P(Payloads, StandWithPayload,
                         ::testing::Values(StandCase{0.0, Vec3::Zero()}, StandCase{50.0, Vec3::Zero()},
                                           StandCase{100.0, Vec3::Zero()}, StandCase{225.0, Vec3::Zero()},
                                           StandCase{0.0, Vec3(0.08, -0.05, 0.10)},
                                           StandCase{50.0, Vec3(0.08, -0.05, 0.10)},
                                           StandCase{100.0, Vec3(0.08, -0.05, 0.10)},
                                           StandCase{225.0, Vec3(0.08, -0.05, 0.10)}));

TEST(StandController, KnownPayloadRemovesTheInitialSag) {
  // With the oracle mass model the feed-forward carries the payload from the first tick, so
  // the transient height error is far smaller than with the nominal model.
  auto max_sag = [](bool oracle) {
    test_support::Robot rig;
    rig.sim.set_payload(sim::PayloadSpec{225.0, Vec3::Zero(), {}});
    rig.sim.reset_standing(0.0);
    StandSettings st;
    st.mass_model = oracle;
    StandController c(rig.sim.description(), st);
    c.set_payload_mass(225.0);
    double sag = 0.0;
    rig.run(c, 2.0, [&](closed_loop::LoopTick& t) {
      sag = std::max(sag, 0.38 - t.m.p_WB.z());
      return closed_loop::LoopControl::next;
    });
    return sag;
  };
  const double nominal = max_sag(false), oracle = max_sag(true);
  EXPECT_GT(nominal, 0.01);
  EXPECT_LT(oracle, 0.005);
}
