#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "locomotion/swing_trajectory.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
const Vec3 kLift(0.10, 0.15, 0.02), kTouch(0.25, 0.10, 0.02);
constexpr double kT = 0.2;
}  // namespace

TEST(SwingTrajectory, EndpointsAndRestAtLiftoffAndTouchdown) {
  SwingTrajectory sw;
  sw.start(kLift, kTouch, kT);
  const SwingPoint a = sw.evaluate(0.0), b = sw.evaluate(1.0);
  EXPECT_LT((a.p - kLift).norm(), 1e-15);
  EXPECT_LT((b.p - kTouch).norm(), 1e-15);
  EXPECT_LT(a.v.norm(), 1e-15);
  EXPECT_LT(b.v.norm(), 1e-15);
  EXPECT_LT(a.a.norm(), 1e-15);
  EXPECT_LT(b.a.norm(), 1e-15);
  // Phases outside [0, 1] are clamped.
  EXPECT_LT((sw.evaluate(-0.3).p - kLift).norm(), 1e-15);
  EXPECT_LT((sw.evaluate(1.7).p - kTouch).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(sw.duration(), kT);
}

TEST(SwingTrajectory, ApexReachedAtMidSwing) {
  SwingTrajectory sw;  // apex 0.08 m at s = 0.5
  sw.start(kLift, kTouch, kT);
  const SwingPoint mid = sw.evaluate(0.5);
  EXPECT_NEAR(mid.p.z(), 0.02 + 0.08, 1e-15);
  EXPECT_NEAR(mid.v.z(), 0.0, 1e-15);
  // xy is halfway at mid-swing (the blend is symmetric) and z never exceeds the apex.
  EXPECT_LT((mid.p.head<2>() - 0.5 * (kLift + kTouch).head<2>()).norm(), 1e-15);
  for (double s = 0.0; s <= 1.0; s += 0.001) EXPECT_LE(sw.evaluate(s).p.z(), 0.10 + 1e-15);
}

TEST(SwingTrajectory, UnequalHeightsAndApexPhase) {
  SwingSettings st;
  st.apex_height = 0.05;
  st.apex_phase = 0.3;
  SwingTrajectory sw(st);
  const Vec3 high = kTouch + Vec3(0.0, 0.0, 0.06);
  sw.start(kLift, high, kT);
  EXPECT_NEAR(sw.apex_z(), 0.08 + 0.05, 1e-15);
  double zmax = -1.0, smax = -1.0;
  for (double s = 0.0; s <= 1.0; s += 0.0005) {
    const double z = sw.evaluate(s).p.z();
    if (z > zmax) zmax = z, smax = s;
  }
  EXPECT_NEAR(zmax, 0.13, 1e-12);
  EXPECT_NEAR(smax, 0.3, 1e-3);
  // Monotone up to the apex, then down.
  for (double s = 0.001; s <= 1.0; s += 0.001) {
    const double dz = sw.evaluate(s).p.z() - sw.evaluate(s - 0.001).p.z();
    if (s <= 0.3) {
      EXPECT_GE(dz, -1e-15) << s;
    } else if (s >= 0.301) {
      EXPECT_LE(dz, 1e-15) << s;
    }
  }
}

TEST(SwingTrajectory, VelocityAndAccelerationMatchFiniteDifferences) {
  SwingSettings st;
  st.apex_phase = 0.4;
  SwingTrajectory sw(st);
  sw.start(kLift, kTouch + Vec3(0.0, 0.0, 0.03), kT);
  const double h = 1e-6;
  for (double s = 0.003; s < 1.0; s += 0.0137) {
    // d/dt = (1/T) d/ds.
    const Vec3 v_fd = (sw.evaluate(s + h).p - sw.evaluate(s - h).p) / (2 * h * kT);
    const Vec3 a_fd = (sw.evaluate(s + h).v - sw.evaluate(s - h).v) / (2 * h * kT);
    const SwingPoint pt = sw.evaluate(s);
    EXPECT_LT((v_fd - pt.v).norm(), 1e-7) << s;
    EXPECT_LT((a_fd - pt.a).norm(), 1e-4) << s;
  }
}

TEST(SwingTrajectory, VelocityAndAccelerationContinuousAtTheApex) {
  SwingSettings st;
  st.apex_phase = 0.4;
  SwingTrajectory sw(st);
  sw.start(kLift, kTouch, kT);
  const double e = 1e-9;
  const SwingPoint l = sw.evaluate(0.4 - e), r = sw.evaluate(0.4 + e);
  EXPECT_LT((l.p - r.p).norm(), 1e-9);
  EXPECT_LT((l.v - r.v).norm(), 1e-6);
  EXPECT_LT((l.a - r.a).norm(), 1e-4);
  EXPECT_NEAR(l.v.z(), 0.0, 1e-6);
}

TEST(SwingTrajectory, RetargetingMidSwing) {
  SwingTrajectory sw;
  sw.start(kLift, kTouch, kT);
  const double s = 0.4;
  const SwingPoint before = sw.evaluate(s);
  const Vec3 delta(0.03, -0.02, 0.0);
  sw.set_target(kTouch + delta);
  const SwingPoint after = sw.evaluate(s);
  // The desired point moves by b(s) Δ with b(0.4) = 10·0.064 − 15·0.0256 + 6·0.01024.
  const double b = 10 * 0.064 - 15 * 0.0256 + 6 * 0.01024;
  EXPECT_LT((after.p - before.p - b * delta).norm(), 1e-15);
  EXPECT_LT((sw.evaluate(1.0).p - (kTouch + delta)).norm(), 1e-15);
  EXPECT_EQ(sw.liftoff(), kLift);
  EXPECT_EQ(sw.target(), kTouch + delta);
  // A target that moves continuously gives a continuous desired path in time: track it
  // over a swing with the target drifting at 0.1 m/s and bound the tick-to-tick motion by
  // what the path's velocity and the drift explain.
  sw.start(kLift, kTouch, kT);
  Vec3 prev = sw.evaluate(0.0).p;
  const double dt = 0.001;
  double vmax = 0.0;
  for (double s2 = 0.0; s2 <= 1.0; s2 += 0.001) vmax = std::max(vmax, sw.evaluate(s2).v.norm());
  for (int i = 1; i <= 200; ++i) {
    sw.set_target(kTouch + Vec3(0.1 * i * dt, 0.0, 0.0));
    const Vec3 p = sw.evaluate(i * dt / kT).p;
    EXPECT_LT((p - prev).norm(), (vmax + 0.3) * dt) << i;
    prev = p;
  }
  EXPECT_LT((prev - (kTouch + Vec3(0.02, 0.0, 0.0))).norm(), 1e-12);
}

TEST(SwingTrajectory, ValidateNamesTheField) {
  SwingSettings st;
  st.apex_phase = 1.0;
  EXPECT_THROW(st.validate(), InputError);
  st = SwingSettings{};
  st.apex_height = -0.01;
  EXPECT_THROW(SwingTrajectory{st}, InputError);
}
