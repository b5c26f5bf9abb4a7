#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "locomotion/foothold_planner.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
const std::array<Vec3, kNumLegs> kHips = {Vec3(0.3, 0.15, 0.0), Vec3(0.3, -0.15, 0.0), Vec3(-0.3, 0.15, 0.0),
                                         Vec3(-0.3, -0.15, 0.0)};
constexpr double kRadius = 0.02;

State make_state(const Vec3& p, const Vec3& rpy, const Vec3& v, const Vec3& w) {
  State x;
  x << p, rpy, v, w;
  return x;
}

Vec3 rz(double yaw, const Vec3& a) { return Eigen::AngleAxisd(yaw, Vec3::UnitZ()) * a; }
}  // namespace

TEST(FootholdPlanner, ZeroVelocityErrorPutsTheFootUnderTheHipPlusHalfStanceTravel) {
  FootholdSettings s;
  s.centrifugal = false;
  const FootholdPlanner fp(s, kHips, kRadius);
  const double yaw = 0.7, T_st = 0.2;
  const Vec3 v = 0.2 * Vec3(std::cos(yaw), std::sin(yaw), 0.0);
  const State x = make_state(Vec3(1.0, 2.0, 0.38), Vec3(0, 0, yaw), v, Vec3::Zero());
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 f = fp.plan(leg, x, x, 0.0, T_st);
    Vec3 expected = Vec3(1.0, 2.0, 0.0) + rz(yaw, kHips[leg]) + 0.5 * T_st * v;
    expected.z() = kRadius;
    EXPECT_LT((f - expected).norm(), 1e-14) << leg;
  }
  // Touchdown 0.1 s ahead: the hip has moved by v · 0.1.
  const Vec3 f = fp.plan(0, x, x, 0.1, T_st);
  Vec3 expected = Vec3(1.0, 2.0, 0.0) + 0.1 * v + rz(yaw, kHips[0]) + 0.5 * T_st * v;
  expected.z() = kRadius;
  EXPECT_LT((f - expected).norm(), 1e-14);
}

TEST(FootholdPlanner, VelocityErrorFeedback) {
  FootholdSettings s;
  s.centrifugal = false;
  s.k_velocity = 0.05;
  const FootholdPlanner fp(s, kHips, kRadius);
  const State x_ref = make_state(Vec3(0, 0, 0.38), Vec3::Zero(), Vec3(0.2, 0, 0), Vec3::Zero());
  State x = x_ref;
  x.segment<3>(sx::v) = Vec3(0.25, -0.04, 0.0);
  const Vec3 d = fp.plan(2, x, x_ref, 0.0, 0.2) - fp.plan(2, x_ref, x_ref, 0.0, 0.2);
  // Δ = (v − v_ref) (T_st/2 + k)
  EXPECT_LT((d - Vec3(0.05, -0.04, 0.0) * (0.1 + 0.05)).norm(), 1e-14);
}

TEST(FootholdPlanner, CentrifugalTerm) {
  FootholdSettings on, off;
  off.centrifugal = false;
  const FootholdPlanner a(on, kHips, kRadius), b(off, kHips, kRadius);
  State x = make_state(Vec3(0, 0, 0.38), Vec3::Zero(), Vec3(0.5, 0, 0), Vec3::Zero());
  State x_ref = x;
  x_ref(sx::w + 2) = 1.0;  // turning left at 1 rad/s
  const Vec3 d = a.plan(0, x, x_ref, 0.0, 0.2) - b.plan(0, x, x_ref, 0.0, 0.2);
  // ½ (h/g) (v × ω): outward of the turn, to the right.
  EXPECT_LT((d - Vec3(0.0, -0.5 * (0.38 / kGravity) * 0.5, 0.0)).norm(), 1e-14);
}

TEST(FootholdPlanner, StepIsClampedKeepingItsDirection) {
  FootholdSettings s;
  s.max_step = 0.12;
  const FootholdPlanner fp(s, kHips, kRadius);
  const State x_ref = make_state(Vec3(0, 0, 0.38), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  State x = x_ref;
  x.segment<3>(sx::v) = Vec3(3.0, 4.0, 0.0);
  const Vec3 d = fp.plan(1, x, x_ref, 0.0, 0.2) - fp.hip_at_touchdown(1, x, 0.0);
  EXPECT_NEAR(d.norm(), 0.12, 1e-14);
  EXPECT_LT((d.normalized() - Vec3(0.6, 0.8, 0.0)).norm(), 1e-14);
  // A short step is not clamped.
  x.segment<3>(sx::v) = Vec3(0.3, 0.0, 0.0);
  const Vec3 d2 = fp.plan(1, x, x_ref, 0.0, 0.2) - fp.hip_at_touchdown(1, x, 0.0);
  EXPECT_NEAR(d2.x(), 0.3 * (0.1 + s.k_velocity), 1e-14);
}

TEST(FootholdPlanner, HipPredictionWithRotationAndYawRate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const FootholdPlanner fp({}, kHips, kRadius);
  for (int i = 0; i < 50; ++i) {
    const Vec3 rpy(0.2 * u(rng), 0.2 * u(rng), 3.0 * u(rng));
    const State x = make_state(Vec3(u(rng), u(rng), 0.4), rpy, Vec3(u(rng), u(rng), u(rng)),
                               Vec3(u(rng), u(rng), 2.0 * u(rng)));
    const double t_td = 0.15 * (1.0 + u(rng));
    const int leg = i % kNumLegs;
    // Predicted torso pose: translated by the horizontal velocity, turned by the yaw rate.
    Vec3 expected = x.segment<3>(sx::p) + t_td * Vec3(x(sx::v), x(sx::v + 1), 0.0) +
                    rz(x(sx::w + 2) * t_td, rotation_from_rpy(rpy) * kHips[leg]);
    expected.z() = kRadius;
    EXPECT_LT((fp.hip_at_touchdown(leg, x, t_td) - expected).norm(), 1e-13);
  }
}

TEST(FootholdPlanner, GroundHeightAndLateralOffset) {
  FootholdSettings s;
  s.lateral_offset = 0.04;
  FootholdPlanner fp(s, kHips, kRadius);
  const State x = make_state(Vec3(0, 0, 0.48), Vec3::Zero(), Vec3::Zero(), Vec3::Zero());
  fp.set_ground_height(0.1);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Vec3 f = fp.plan(leg, x, x, 0.0, 0.2);
    EXPECT_DOUBLE_EQ(f.z(), 0.1 + kRadius);
    const double outward = (leg == 0 || leg == 2) ? 1.0 : -1.0;
    EXPECT_NEAR(f.y(), kHips[leg].y() + 0.04 * outward, 1e-15);
    EXPECT_NEAR(f.x(), kHips[leg].x(), 1e-15);
  }
}

TEST(FootholdPlanner, ValidateNamesTheField) {
  FootholdSettings s;
  s.max_step = 0.0;
  EXPECT_THROW(s.validate(), InputError);
  EXPECT_THROW(FootholdPlanner(FootholdSettings{}, kHips, -0.01), InputError);
}
