// Foot forces from joint efforts (ident/foot_forces.hpp): exact on synthetic statics, and
// against the simulator's contact forces (evaluation truth) for a standing robot.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "control/stand_controller.hpp"
#include "ident/foot_forces.hpp"
#include "sim/simulator.hpp"
#include "support/robot_fixture.hpp"

using namespace pinnpc;
using pinnpc::ident::estimate_foot_forces;
using pinnpc::ident::FootForces;
using pinnpc::ident::FootForceSettings;

TEST(FootForces, InvertTheStaticLegBalance) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  RobotMeasurement m;
  std::array<Vec3, kNumLegs> F_true;
  for (int l = 0; l < kNumLegs; ++l) {
    m.J_F[l] = Mat3::NullaryExpr([&] { return U(rng); }) + Mat3::Identity();
    F_true[l] = Vec3(100 * U(rng), 100 * U(rng), 500 + 100 * U(rng));
    const Vec3 g = 10.0 * Vec3(U(rng), U(rng), U(rng));
    m.tau_gravity.segment<3>(3 * l) = g;
    // τ + Jᵀ F − g = 0
    m.tau.segment<3>(3 * l) = g - m.J_F[l].transpose() * F_true[l];
    m.contact[l] = true;
  }
  m.contact[2] = false;
  m.J_F[3].col(2) = m.J_F[3].col(0);  // singular
  FootForces out;
  estimate_foot_forces(m, FootForceSettings{}, out);
  for (int l = 0; l < 2; ++l) {
    EXPECT_TRUE(out.counted[l]);
    EXPECT_LT((out.F_W[l] - F_true[l]).norm(), 1e-9 * F_true[l].norm());
  }
  EXPECT_FALSE(out.counted[2]);
  EXPECT_EQ(out.F_W[2], Vec3::Zero());
  EXPECT_FALSE(out.counted[3]);
  EXPECT_LT((out.sum() - F_true[0] - F_true[1]).norm(), 1e-9 * 1e3);

  FootForceSettings all;
  all.use_contact = false;
  estimate_foot_forces(m, all, out);
  EXPECT_TRUE(out.counted[2]);
  EXPECT_LT((out.F_W[2] - F_true[2]).norm(), 1e-9 * F_true[2].norm());

  FootForceSettings bad;
  bad.min_abs_det = -1.0;
  EXPECT_THROW(bad.validate(), InputError);
}

TEST(FootForces, MatchTheSimulatorsContactForcesWhenStandingAndNeedTheLegsWeight) {
  // Standing still with 25 kg off-centre: torque-derived forces vs MuJoCo's contact forces.
  test_support::Robot rig(1.0, 25.0, Vec3(-0.05, 0.03, 0.0));
  sim::Simulator& s = rig.sim;
  control::StandController c(s.description());
  rig.run(c, 2.0);
  const RobotMeasurement& m = s.measure();
  FootForces with, without;
  estimate_foot_forces(m, FootForceSettings{}, with);
  FootForceSettings raw;
  raw.gravity_compensation = false;
  estimate_foot_forces(m, raw, without);
  Vec3 sum_true = Vec3::Zero();
  for (int l = 0; l < kNumLegs; ++l) {
    sum_true += m.F_contact_W[l];
    // Per leg within 1 % of its load (armature, damping and the foot's contact point are neglected).
    EXPECT_LT((with.F_W[l] - m.F_contact_W[l]).norm(), 0.01 * m.F_contact_W[l].norm()) << l;
  }
  const double weight = s.total_mass() * kGravity;
  EXPECT_NEAR(sum_true.z(), weight, 0.002 * weight);
  EXPECT_NEAR(with.sum().z(), sum_true.z(), 0.001 * weight);
  // Without the legs' gravity efforts the vertical sum misses the part of the legs' weight
  // (4 × 3 kg) that loads the joints: more than twice the 2 % mass budget of a 25 kg payload.
  const double missing = sum_true.z() - without.sum().z();
  EXPECT_GT(missing, 2.0 * 0.02 * 25.0 * kGravity);
  EXPECT_LT(missing, 12.0 * kGravity);
}
