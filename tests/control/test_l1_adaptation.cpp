// The L1 adaptation (control/l1_adaptation.hpp) on six double integrators with exact
// zero-order-hold sampling, the plant its header describes: the deadbeat property of the
// piecewise-constant law (σ̂_{j+1} = κ σ_j for any σ sequence), a constant disturbance
// estimated within 1 % in the time the law and the filter predict (and not earlier), its
// rejection in a closed loop, the filter's gain on a sinusoid, non-finite samples, settings
// errors, and an allocation-free update/propagate.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "common/error.hpp"
#include "control/l1_adaptation.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using pinnpc::control::L1Adaptation;
using pinnpc::control::L1AdaptationSettings;

namespace {

constexpr double kT = 1e-3;  // s, the sample time of the default settings

// Six double integrators, ẍ = u + σ, sampled with the input and σ held over each sample.
struct Plant {
  Vec6 x = Vec6::Zero(), v = Vec6::Zero();
  void step(const Vec6& u, const Vec6& sigma) {
    const Vec6 a = u + sigma;
    x += kT * v + 0.5 * kT * kT * a;
    v += kT * a;
  }
};

// A constant disturbance: m/s² on the linear axes (a payload's weight on z), rad/s² on the angular.
const Vec6 kSigma = (Vec6() << -1.5, 2.0, -9.81, 0.8, -3.0, 0.4).finished();

}  // namespace

// For any σ sequence: after the first sample the prediction error is −T σ_{j−1} and the estimate
// κ σ_{j−1}, κ = a T / (e^{aT} − 1) per axis (the derivation of the header and docs/l1-mpc.md).
TEST(L1Adaptation, EstimateIsTheScaledDisturbanceOfThePreviousSample) {
  L1AdaptationSettings s;
  s.predictor_poles << 5.0, 10.0, 20.0, 40.0, 80.0, 160.0;
  L1Adaptation l1(s);
  for (int i = 0; i < 6; ++i) {
    const double a = s.predictor_poles[i];
    EXPECT_NEAR(l1.estimate_scale()[i], a * kT / (std::exp(a * kT) - 1.0), 1e-12);
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 5.0);
  Plant p;
  l1.reset(p.v);
  Vec6 sigma_prev = Vec6::Zero();
  for (int j = 0; j < 500; ++j) {
    l1.update(p.v);
    if (j == 0) {
      EXPECT_EQ(l1.sigma_hat(), Vec6::Zero());
    } else {
      const Vec6 want = l1.estimate_scale().cwiseProduct(sigma_prev);
      EXPECT_LT((l1.sigma_hat() - want).cwiseAbs().maxCoeff(), 1e-9) << j;
      EXPECT_LT((l1.prediction_error() + kT * sigma_prev).cwiseAbs().maxCoeff(), 1e-12) << j;
    }
    Vec6 u, sigma;
    for (int i = 0; i < 6; ++i) {
      u[i] = n(rng);
      sigma[i] = n(rng);
    }
    l1.propagate(u);  // the nominal model's acceleration is the input itself
    p.step(u, sigma);
    sigma_prev = sigma;
  }
}

// A constant σ from t = 0: σ̂ = κ σ from the second sample on, so the filtered estimate is
// σ_f(jT) = κ σ (1 − e^{−ω_c jT}) exactly, and its relative error 1 − κ (1 − e^{−ω_c t}) falls below
// 1 % once e^{−ω_c t} ≤ (0.01 − (1 − κ)) / κ: with a = 10 /s, T = 1 ms (1 − κ = 0.50 %) and
// ω_c = 20 rad/s at t ≥ 0.2646 s — within 1 % at 0.265 s, above 1 % at 0.26 s.
TEST(L1Adaptation, ConstantDisturbanceIsEstimatedWithinOnePercentInTheDerivedTime) {
  L1AdaptationSettings s;  // a = 10 /s, T = 1 ms
  s.cutoff.setConstant(20.0);
  ASSERT_DOUBLE_EQ(s.predictor_poles[0], 10.0);
  L1Adaptation l1(s);
  const double kappa = l1.estimate_scale()[0];
  const double t_1pct = -std::log((0.01 - (1.0 - kappa)) / kappa) / 20.0;
  EXPECT_NEAR(t_1pct, 0.2646, 1e-4);
  Plant p;
  l1.reset(p.v);
  const Vec6 u = Vec6::Constant(0.3);
  double err_at_260 = 0.0, err_at_265 = 0.0;
  for (int j = 0; j <= 265; ++j) {
    l1.update(p.v);
    const Vec6 want = kappa * (1.0 - std::exp(-20.0 * j * kT)) * kSigma;
    EXPECT_LT((l1.sigma_filtered() - want).cwiseAbs().maxCoeff(), 1e-9) << j;
    const double rel = ((l1.sigma_filtered() - kSigma).cwiseQuotient(kSigma)).cwiseAbs().maxCoeff();
    if (j == 260) err_at_260 = rel;
    if (j == 265) err_at_265 = rel;
    l1.propagate(u);
    p.step(u, kSigma);
  }
  EXPECT_LT(err_at_265, 0.01);
  EXPECT_GT(err_at_260, 0.01);
}

// The correction u_ad = −σ_f in a PD loop (kp 100 /s², kd 20 /s): the position settles at
// (1 − κ) σ / kp, 0.5 % of the offset σ / kp the PD alone leaves.
TEST(L1Adaptation, CorrectionRejectsAConstantDisturbanceInClosedLoop) {
  const double kp = 100.0, kd = 20.0;
  for (bool adapt : {false, true}) {
    L1AdaptationSettings s;
    s.cutoff.setConstant(20.0);
    L1Adaptation l1(s);
    Plant p;
    l1.reset(p.v);
    for (int j = 0; j < 5000; ++j) {
      l1.update(p.v);
      Vec6 u = -kp * p.x - kd * p.v;
      if (adapt) u -= l1.sigma_filtered();
      l1.propagate(u);
      p.step(u, kSigma);
    }
    const double kappa = l1.estimate_scale()[0];
    const Vec6 want = (adapt ? 1.0 - kappa : 1.0) * kSigma / kp;
    EXPECT_LT((p.x - want).cwiseAbs().maxCoeff(), 1e-9) << adapt;
    if (adapt) {
      EXPECT_LT(p.x.cwiseAbs().maxCoeff(), 0.006 * kSigma.cwiseAbs().maxCoeff() / kp);
    }
  }
}

// A sinusoidal σ (2 Hz): the filtered estimate's amplitude is κ |H(e^{jωT})| of it, H(z) =
// β / (z − (1 − β)), β = 1 − e^{−ω_c T} (the filter after the law's one-sample delay; ≈ the
// continuous ω_c / √(ω_c² + ω²) = 0.847 at ω_c = 20 rad/s).
TEST(L1Adaptation, FilterPassesASinusoidWithItsGain) {
  L1AdaptationSettings s;
  s.cutoff[2] = 20.0;  // the vertical axis is checked
  L1Adaptation l1(s);
  const double w = 2.0 * M_PI * 2.0;
  const double beta = 1.0 - std::exp(-20.0 * kT);
  const double re = std::cos(w * kT) - (1.0 - beta), im = std::sin(w * kT);
  const double gain = l1.estimate_scale()[0] * beta / std::hypot(re, im);
  EXPECT_NEAR(gain, 0.843, 0.002);
  Plant p;
  l1.reset(p.v);
  double peak = 0.0;
  for (int j = 0; j < 4000; ++j) {
    l1.update(p.v);
    if (j >= 3000) peak = std::max(peak, std::abs(l1.sigma_filtered()[2]));
    l1.propagate(Vec6::Zero());
    p.step(Vec6::Zero(), kSigma * std::sin(w * j * kT));
  }
  EXPECT_NEAR(peak / std::abs(kSigma[2]), gain, 1e-3);
}

// A non-finite sample holds the estimates; the predictor restarts at the next finite one
// (σ̂ = 0 there, the filter kept) and the estimate is back one sample later.
TEST(L1Adaptation, NonFiniteSampleHoldsTheEstimateAndRestarts) {
  L1Adaptation l1;
  Plant p;
  l1.reset(p.v);
  for (int j = 0; j < 300; ++j) {
    l1.update(p.v);
    l1.propagate(Vec6::Zero());
    p.step(Vec6::Zero(), kSigma);
  }
  const Vec6 held = l1.sigma_filtered();
  l1.update(Vec6::Constant(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(l1.sigma_filtered(), held);
  l1.propagate(Vec6::Zero());
  p.step(Vec6::Zero(), kSigma);
  l1.update(p.v);  // restart
  EXPECT_EQ(l1.sigma_hat(), Vec6::Zero());
  EXPECT_EQ(l1.sigma_filtered(), held);
  l1.propagate(Vec6::Constant(std::numeric_limits<double>::infinity()));  // restarts again
  p.step(Vec6::Zero(), kSigma);
  l1.update(p.v);
  EXPECT_EQ(l1.sigma_hat(), Vec6::Zero());
  l1.propagate(Vec6::Zero());
  p.step(Vec6::Zero(), kSigma);
  l1.update(p.v);
  EXPECT_LT((l1.sigma_hat() - l1.estimate_scale().cwiseProduct(kSigma)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_TRUE(l1.sigma_filtered().allFinite());
}

TEST(L1Adaptation, SettingsErrorsNameTheField) {
  auto field_of = [](const L1AdaptationSettings& s) {
    try {
      L1Adaptation l1(s);
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
      return e.field();
    }
    return std::string("none");
  };
  L1AdaptationSettings s;
  EXPECT_EQ(field_of(s), "none");
  s.sample_time = 0.0;
  EXPECT_EQ(field_of(s), "sample_time");
  s = L1AdaptationSettings{};
  s.predictor_poles[4] = -1.0;
  EXPECT_EQ(field_of(s), "predictor_poles[4]");
  s = L1AdaptationSettings{};
  s.cutoff[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(field_of(s), "cutoff[1]");
}

TEST(L1Adaptation, UpdateAndPropagateAllocateNothing) {
  L1Adaptation l1;
  Plant p;
  l1.reset(p.v);
  long allocations = 0;
  for (int j = 0; j < 1000; ++j) {
    {
      test_support::AllocationCounter counter;
      l1.update(p.v);
      l1.propagate(Vec6::Constant(0.1));
      allocations += counter.count();
    }
    p.step(Vec6::Constant(0.1), kSigma);
  }
  EXPECT_EQ(allocations, 0);
}
