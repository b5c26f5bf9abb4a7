// The mass estimator of the vertical dynamics (ident/mass_estimator.hpp) on synthetic data.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "common/types.hpp"
#include "ident/mass_estimator.hpp"

using namespace pinnpc;
using pinnpc::ident::MassEstimator;
using pinnpc::ident::MassEstimatorSettings;

TEST(MassEstimator, ExactOnDataThatObeysTheVerticalDynamics) {
  // Σ F_z = (m + m_p) f_z sample by sample, with f_z varying (bouncing, noise): the ratio of
  // the two low-passed signals is m + m_p at every sample, from the first one on.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.5);
  for (double m_p : {0.0, 25.0, 100.0, 225.0}) {
    MassEstimator est(50.0);
    EXPECT_FALSE(est.initialized());
    for (int k = 0; k < 3000; ++k) {
      const double t = 1e-3 * k;
      const double f_z = kGravity + 2.0 * std::sin(2.0 * M_PI * 2.5 * t) + n(rng);
      est.update((50.0 + m_p) * f_z, f_z, 1e-3);
      ASSERT_NEAR(est.payload_mass(), m_p, 1e-9 * (50.0 + m_p)) << k;
    }
    EXPECT_NEAR(est.total_mass(), 50.0 + m_p, 1e-9 * (50.0 + m_p));
  }
}

TEST(MassEstimator, FollowsAMassStepWithTheFilterTimeConstant) {
  MassEstimatorSettings s;
  s.time_constant = 0.2;
  MassEstimator est(50.0, s);
  const double dt = 1e-3;
  for (int k = 0; k < 1000; ++k) est.update(150.0 * kGravity, kGravity, dt);
  EXPECT_NEAR(est.payload_mass(), 100.0, 1e-9);
  // At constant f_z the estimate is the low-passed force: error e^{−t/T} of the step.
  for (int k = 1; k <= 600; ++k) {
    est.update(100.0 * kGravity, kGravity, dt);
    ASSERT_NEAR(est.payload_mass(), 50.0 + 50.0 * std::exp(-k * dt / 0.2), 1e-9) << k;
  }
}

TEST(MassEstimator, SkipsFlightAndNonFiniteSamples) {
  MassEstimator est(50.0);
  est.update(0.0, 0.1, 1e-3);  // free fall: f_z below min_specific_force
  EXPECT_FALSE(est.initialized());
  EXPECT_DOUBLE_EQ(est.payload_mass(), 0.0);
  est.update(75.0 * kGravity, kGravity, 1e-3);
  est.update(std::nan(""), kGravity, 1e-3);
  est.update(10.0, 0.5, 1e-3);
  EXPECT_NEAR(est.payload_mass(), 25.0, 1e-12);
  est.reset();
  EXPECT_FALSE(est.initialized());
}

TEST(MassEstimator, SettingsAreValidated) {
  MassEstimatorSettings s;
  s.time_constant = 0.0;
  try {
    MassEstimator e(50.0, s);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "identification.mass_time_constant");
  }
  EXPECT_THROW(MassEstimator(-1.0), InputError);
  s = MassEstimatorSettings{};
  s.min_specific_force = -1.0;
  EXPECT_THROW(s.validate(), InputError);
}

// The gait-period window (continuous identification during the trot): a force and an
// acceleration that carry a periodic part of the window's period — here the legs' reaction
// m_leg a_rel(t) with zero mean, which the ratio of low-passed signals leaves as a ripple — give
// the payload exactly once a full window has been summed; a step of the payload is fully in the
// estimate one window after it.
TEST(WindowMassEstimator, OnePeriodWindowRemovesTheGaitsRippleAndFollowsAStepInOneWindow) {
  using pinnpc::ident::WindowMassEstimator;
  using pinnpc::ident::WindowMassSettings;
  WindowMassSettings s;
  s.window = 0.4;
  WindowMassEstimator est(50.0, s);
  MassEstimator lp(50.0);
  const double dt = 1e-3, kTwoPi = 2.0 * 3.14159265358979323846;
  const auto f_z = [&](int k) { return kGravity + 2.0 * std::sin(kTwoPi * k * dt / 0.2); };  // 5 Hz, m/s²
  const auto a_rel = [&](int k) { return 30.0 * std::cos(kTwoPi * k * dt / 0.2 + 0.3); };   // N: zero mean
  double lp_ripple = 0.0;
  for (int k = 0; k < 1200; ++k) {
    est.update(150.0 * f_z(k) + a_rel(k), f_z(k), dt, 2.0);
    lp.update(150.0 * f_z(k) + a_rel(k), f_z(k), dt);
    if (k >= 800) lp_ripple = std::max(lp_ripple, std::abs(lp.payload_mass() - 100.0));
    if (k >= 399) {
      ASSERT_TRUE(est.full()) << k;
      ASSERT_NEAR(est.payload_mass(), 100.0, 1e-9) << k;
    }
  }
  EXPECT_GT(lp_ripple, 0.1);  // what the window removes: the 0.2 s low-pass's ripple (kg)
  // Step 100 → 25 kg at k = 1200: the window's estimate reaches 25 kg one window (400 ticks) later.
  for (int k = 1200; k < 1700; ++k) {
    est.update(75.0 * f_z(k) + a_rel(k), f_z(k), dt, 2.0);
    if (k >= 1599) ASSERT_NEAR(est.payload_mass(), 25.0, 1e-9) << k;
    if (k >= 1200 && k < 1590) ASSERT_GT(est.payload_mass(), 25.5) << k;
  }
  est.reset();
  EXPECT_FALSE(est.full());
  EXPECT_DOUBLE_EQ(est.payload_mass(), 0.0);
}

TEST(WindowMassEstimator, SettingsAreValidated) {
  using pinnpc::ident::WindowMassSettings;
  WindowMassSettings s;
  s.window = 0.001;  // shorter than a block
  try {
    s.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "identification.trot_window");
  }
  s = WindowMassSettings{};
  s.block_time = 0.0;
  EXPECT_THROW(s.validate(), InputError);
  s = WindowMassSettings{};
  s.window = 4.01;  // beyond the ring of 400 blocks of 10 ms
  EXPECT_THROW(s.validate(), InputError);
}
