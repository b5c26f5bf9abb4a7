// The mass estimator of the vertical dynamics (ident/mass_estimator.hpp) on synthetic data.
#include <gtest/gtest.h>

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
