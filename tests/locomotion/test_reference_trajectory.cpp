#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.hpp"
#include "locomotion/reference_trajectory.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

TEST(ReferenceTrajectory, PaperTrotAlongInitialHeading) {
  ReferenceTrajectory ref;  // 0.2 m/s, 0.38 m, pitch −0.05, step profile
  ref.start(1.0, 2.0, -1.0, 2.95);
  // Before the start: the start pose, at rest.
  const State x0 = ref.at(0.5);
  EXPECT_LT((x0.segment<3>(sx::p) - Vec3(2.0, -1.0, 0.38)).norm(), 1e-15);
  EXPECT_LT((x0.segment<3>(sx::theta) - Vec3(0.0, -0.05, 2.95)).norm(), 1e-15);
  EXPECT_EQ(x0.segment<6>(sx::v).norm(), 0.0);
  // 5 s after the start: 1 m along the heading (cos 2.95, sin 2.95).
  const State x = ref.at(6.0);
  const Vec3 h(std::cos(2.95), std::sin(2.95), 0.0);
  EXPECT_LT((x.segment<3>(sx::p) - (Vec3(2.0, -1.0, 0.38) + 1.0 * h)).norm(), 1e-12);
  EXPECT_LT((x.segment<3>(sx::theta) - Vec3(0.0, -0.05, 2.95)).norm(), 1e-15);
  EXPECT_LT((x.segment<3>(sx::v) - 0.2 * h).norm(), 1e-15);
  EXPECT_EQ(x.segment<3>(sx::w).norm(), 0.0);
  EXPECT_LT((ref.heading() - h).norm(), 1e-15);
}

TEST(ReferenceTrajectory, RampedSpeedProfile) {
  ReferenceSettings s;
  s.speed = 0.3;
  s.ramp_time = 1.0;
  ReferenceTrajectory ref(s);
  ref.start(2.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(ref.speed(1.5), 0.0);
  EXPECT_NEAR(ref.speed(2.5), 0.15, 1e-15);
  EXPECT_NEAR(ref.distance(2.5), 0.3 * 0.25 / 2.0, 1e-15);
  EXPECT_NEAR(ref.speed(4.0), 0.3, 1e-15);
  EXPECT_NEAR(ref.distance(5.0), 0.3 * (3.0 - 0.5), 1e-14);
  // Distance is continuous at the end of the ramp and its derivative is the speed.
  EXPECT_NEAR(ref.distance(3.0 - 1e-9), ref.distance(3.0 + 1e-9), 1e-9);
  const double h = 1e-6;
  for (double t = 1.7; t < 4.5; t += 0.0313) {
    const double fd = (ref.distance(t + h) - ref.distance(t - h)) / (2 * h);
    EXPECT_NEAR(fd, ref.speed(t), 1e-6) << t;
  }
}

TEST(ReferenceTrajectory, PositionIsTheIntegralOfVelocity) {
  ReferenceSettings s;
  s.ramp_time = 0.5;
  ReferenceTrajectory ref(s);
  ref.start(0.5, 0.3, 0.1, -1.2);
  const double h = 1e-6;
  for (double t = 0.6; t < 3.0; t += 0.0571) {
    const Vec3 fd = (ref.at(t + h).segment<3>(sx::p) - ref.at(t - h).segment<3>(sx::p)) / (2 * h);
    EXPECT_LT((fd - ref.at(t).segment<3>(sx::v)).norm(), 1e-7) << t;
  }
}

TEST(ReferenceTrajectory, HorizonHoldsTheKnots) {
  ReferenceTrajectory ref;
  ref.start(0.0, 0.0, 0.0, 0.4);
  ReferenceHorizon hz;
  ref.horizon(1.0, 0.03, 10, hz);
  ASSERT_EQ(hz.N, 10);
  EXPECT_DOUBLE_EQ(hz.t0, 1.0);
  EXPECT_DOUBLE_EQ(hz.dt, 0.03);
  for (int k = 0; k <= 10; ++k) EXPECT_LT((hz.x[k] - ref.at(1.0 + 0.03 * k)).norm(), 1e-15);
  // Constant speed: consecutive knots 0.2 · 0.03 m apart along the heading.
  for (int k = 0; k < 10; ++k) {
    const Vec3 d = hz.x[k + 1].segment<3>(sx::p) - hz.x[k].segment<3>(sx::p);
    EXPECT_LT((d - 0.006 * Vec3(std::cos(0.4), std::sin(0.4), 0.0)).norm(), 1e-14);
  }
  ref.horizon(1.0, 0.03, kMaxHorizon + 5, hz);
  EXPECT_EQ(hz.N, kMaxHorizon);
}

TEST(ReferenceTrajectory, ValidateNamesTheField) {
  ReferenceSettings s;
  s.height = 0.0;
  try {
    ReferenceTrajectory ref(s);
    FAIL() << "height 0 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "ReferenceSettings: height: expected a height > 0 m, got 0");
  }
  s = ReferenceSettings{};
  s.ramp_time = -1.0;
  EXPECT_THROW(s.validate(), InputError);
}

TEST(ReferenceTrajectory, SpeedChangesRampFromTheSpeedBeforeAndIntegrate) {
  ReferenceSettings s;
  s.speed = 0.2;
  s.ramp_time = 0.5;
  s.speed_changes = {{2.0, 0.0}, {3.0, -0.1}, {5.0, 0.3}};
  ReferenceTrajectory ref(s);
  ref.start(1.0, 0.0, 0.0, 0.7);
  // Commanded speed: the ramps start at each change (τ = t − 1 s) and last ramp_time.
  EXPECT_NEAR(ref.speed(2.9), 0.2, 1e-15);
  EXPECT_NEAR(ref.speed(3.25), 0.1, 1e-15);  // halfway from 0.2 to 0
  EXPECT_NEAR(ref.speed(3.9), 0.0, 1e-15);
  EXPECT_NEAR(ref.speed(4.25), -0.05, 1e-15);
  EXPECT_NEAR(ref.speed(5.9), -0.1, 1e-15);
  EXPECT_NEAR(ref.speed(6.1), -0.1 + 0.4 * 0.1 / 0.5, 1e-15);
  EXPECT_NEAR(ref.speed(9.0), 0.3, 1e-15);
  // Distance: 0.2 (2 − 0.25) by the first change, then the ramps' means.
  EXPECT_NEAR(ref.distance(3.0), 0.35, 1e-14);
  EXPECT_NEAR(ref.distance(4.0), 0.35 + 0.5 * 0.2 * 0.5, 1e-14);
  EXPECT_NEAR(ref.distance(9.0), 0.35 + 0.05 + (-0.05 * 0.5 - 0.1 * 1.5) + (0.1 * 0.5 + 0.3 * 2.5), 1e-14);
  // Continuous, with the speed as its derivative.
  const double h = 1e-6;
  for (double t = 1.1; t < 9.0; t += 0.0173) {
    EXPECT_NEAR((ref.distance(t + h) - ref.distance(t - h)) / (2 * h), ref.speed(t), 1e-6) << t;
    const Vec3 fd = (ref.at(t + h).segment<3>(sx::p) - ref.at(t - h).segment<3>(sx::p)) / (2 * h);
    EXPECT_LT((fd - ref.at(t).segment<3>(sx::v)).norm(), 1e-7) << t;
  }
  // Steps (ramp_time 0): the new speed from the change on.
  s.ramp_time = 0.0;
  ReferenceTrajectory step(s);
  step.start(0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(step.speed(1.999), 0.2);
  EXPECT_EQ(step.speed(2.0), 0.0);
  EXPECT_NEAR(step.distance(4.0), 0.4 + 0.0 - 0.1, 1e-14);
  // No changes: the values of the paper profile, bit for bit.
  ReferenceSettings plain;
  plain.ramp_time = 0.3;
  ReferenceTrajectory a(plain);
  a.start(0.5, 1.0, 2.0, 0.1);
  for (double t = 0.0; t < 4.0; t += 0.0371) {
    const double tau = t - 0.5;
    const double v = tau <= 0.0 ? 0.0 : tau < 0.3 ? 0.2 * tau / 0.3 : 0.2;
    const double d = tau <= 0.0 ? 0.0 : tau < 0.3 ? 0.2 * tau * tau / (2.0 * 0.3) : 0.2 * (tau - 0.5 * 0.3);
    EXPECT_EQ(a.speed(t), v);
    EXPECT_EQ(a.distance(t), d);
  }
}

TEST(ReferenceTrajectory, SpeedChangesAreValidated) {
  ReferenceSettings s;
  s.ramp_time = 0.5;
  s.speed_changes = {{1.0, 0.1}, {1.2, 0.0}};
  try {
    s.validate();
    FAIL() << "overlapping ramps accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "ReferenceSettings: speed_changes[1].time: expected a time after the previous change (or the start) by "
              "> 0 s and >= ramp_time, got 1.2");
  }
  s.speed_changes = {{0.2, 0.1}};
  EXPECT_THROW(s.validate(), InputError);  // inside the start ramp
  s.ramp_time = 0.0;
  s.speed_changes = {{1.0, 0.1}, {1.0, 0.2}};
  EXPECT_THROW(s.validate(), InputError);  // not increasing
  s.speed_changes = {{1.0, std::nan("")}};
  EXPECT_THROW(s.validate(), InputError);
  s.speed_changes = {{1.0, 0.1}, {1.5, -0.2}};
  EXPECT_NO_THROW(s.validate());
}
