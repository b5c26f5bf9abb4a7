// dynamics::PayloadEstimate: the CoM from the robot's CoM and the weight's moment against hand
// computations, and the SRB model's ω from an estimate.
#include <gtest/gtest.h>

#include <cmath>

#include "common/rotation.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_model.hpp"

using namespace pinnpc;
using pinnpc::dynamics::PayloadEstimate;

TEST(PayloadEstimate, ComFromTheRobotCom) {
  const PayloadEstimate e{20.0, Vec3(0.10, -0.04, 0.12)};
  const Vec3 p_BC_B(0.01, 0.002, -0.03);
  const Vec3 p_CP_B = e.p_CP_B(p_BC_B);
  EXPECT_DOUBLE_EQ(p_CP_B.x(), 0.09);
  EXPECT_DOUBLE_EQ(p_CP_B.y(), -0.042);
  EXPECT_DOUBLE_EQ(p_CP_B.z(), 0.15);
}

TEST(PayloadEstimate, GravityMomentLevelIsTheWeightTimesTheLeverArm) {
  // Level torso: 20 kg at 0.09 m ahead of and 0.042 m right of the robot's CoM. Weight
  // W = 20 · 9.81 = 196.2 N down; τ = r × (0, 0, −W) = (−r_y W, r_x W, 0).
  const PayloadEstimate e{20.0, Vec3(0.10, -0.04, 0.12)};
  const Vec3 tau = e.gravity_moment_W(Mat3::Identity(), Vec3(0.01, 0.002, -0.03));
  EXPECT_NEAR(tau.x(), -(-0.042) * 196.2, 1e-12);  // 8.2404 N·m
  EXPECT_NEAR(tau.y(), 0.09 * 196.2, 1e-12);       // 17.658 N·m
  EXPECT_NEAR(tau.z(), 0.0, 1e-15);
  EXPECT_NEAR(tau.x(), 8.2404, 1e-12);
  EXPECT_NEAR(tau.y(), 17.658, 1e-12);
}

TEST(PayloadEstimate, GravityMomentTurnsWithTheTorso) {
  // Yaw 90°: the lever arm 0.1 m along the torso's x is along the world's y; τ = (−0.1 W, 0, 0).
  // Pitch 90° nose down (θ = +π/2 about y): torso x points along world −z, no lever arm across
  // gravity, τ = 0 up to rounding.
  const PayloadEstimate e{10.0, Vec3(0.1, 0.0, 0.0)};
  const Vec3 yawed = e.gravity_moment_W(rotation_from_rpy(Vec3(0.0, 0.0, M_PI / 2)), Vec3::Zero(), 10.0);
  EXPECT_NEAR(yawed.x(), -0.1 * 100.0, 1e-12);
  EXPECT_NEAR(yawed.y(), 0.0, 1e-12);
  EXPECT_NEAR(yawed.z(), 0.0, 1e-12);
  const Vec3 pitched = e.gravity_moment_W(rotation_from_rpy(Vec3(0.0, M_PI / 2, 0.0)), Vec3::Zero(), 10.0);
  EXPECT_LT(pitched.norm(), 1e-12);
}

TEST(PayloadEstimate, SrbPayloadParamsTakeTheModelsComAsTheReferencePoint) {
  dynamics::SrbParams prm;
  prm.mass = 50.0;
  prm.inertia_B = Vec3(2.0, 4.0, 5.0).asDiagonal();
  prm.com_B = Vec3(0.02, 0.0, -0.01);
  const dynamics::SrbModel model(prm);
  const PayloadEstimate e{30.0, Vec3(0.07, 0.03, 0.05)};
  // Level: p = I⁻¹ τ with τ = (−r_y, r_x, 0) m g, r = p_BP − com = (0.05, 0.03, 0.06).
  const dynamics::Payload w = model.payload_params(Vec3::Zero(), e);
  EXPECT_DOUBLE_EQ(w(0), 30.0);
  EXPECT_NEAR(w(1), -0.03 * 30.0 * 9.81 / 2.0, 1e-12);
  EXPECT_NEAR(w(2), 0.05 * 30.0 * 9.81 / 4.0, 1e-12);
  EXPECT_NEAR(w(3), 0.0, 1e-12);
  // The same as the CoM-relative form at any attitude, bit for bit.
  const Vec3 rpy(0.1, -0.2, 2.9);
  const dynamics::Payload a = model.payload_params(rpy, e);
  const dynamics::Payload b = model.payload_params(rpy, e.mass_kg, e.p_BP_B - prm.com_B);
  EXPECT_EQ(a, b);
}
