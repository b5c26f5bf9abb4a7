// The force dither (experiments/datagen/force_dither.hpp): the Butterworth response, the stationary
// σ (from the first tick on), the band limit of the spectrum, determinism. Statistical
// tolerances are derived from the filter's own spectrum (dither_test_util.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dither_test_util.hpp"
#include "experiments/datagen/force_dither.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;
using namespace pinnpc::test;

namespace {

constexpr double kDt = 1e-3;  // s, the control period

ForceDitherConfig config(const Vec3& amplitude, double bandwidth) {
  ForceDitherConfig c;
  c.amplitude_N = amplitude;
  c.bandwidth_hz = bandwidth;
  return c;
}

}  // namespace

TEST(ForceDither, IsAButterworthLowPassOfOrderFour) {
  for (const double fc : {0.5, 5.0, 10.0, 100.0, 400.0}) {
    const ForceDither f(config(Vec3::Ones(), fc), kDt);
    EXPECT_NEAR(f.power_gain(0.0), 1.0, 1e-9) << fc;
    EXPECT_NEAR(f.power_gain(fc), 0.5, 1e-9) << fc;  // −3 dB at the (prewarped) cut-off
    // The bilinear map of |H|² = 1 / (1 + (Ω/Ω_c)⁸): Ω/Ω_c = tan(π f dt) / tan(π f_c dt).
    for (const double r : {0.25, 0.5, 1.5, 2.0, 3.0}) {
      const double f_hz = r * fc;
      if (f_hz >= 0.5 / kDt) continue;
      const double w = std::tan(M_PI * f_hz * kDt) / std::tan(M_PI * fc * kDt);
      EXPECT_NEAR(f.power_gain(f_hz), 1.0 / (1.0 + std::pow(w, 8)), 1e-9) << fc << " Hz at " << f_hz;
    }
  }
}

TEST(ForceDither, StationarySigmaIsTheAmplitudeFromTheFirstTick) {
  const Vec3 amp(3.0, 5.0, 7.0);
  const double fc = 10.0;
  ForceDither f(config(amp, fc), kDt);
  const SpectrumIntegrals s = spectrum_integrals(f, kDt);

  // Long run: per axis 4 channels × N ticks.
  f.reset(42);
  const long N = 400000;
  Vec3 sq = Vec3::Zero(), sum = Vec3::Zero();
  Input d;
  for (long j = 0; j < N; ++j) {
    f.step(d);
    for (int c = 0; c < 12; ++c) {
      sq[c % 3] += d[c] * d[c];
      sum[c % 3] += d[c];
    }
  }
  const double rel = sigma_rel_std(s, static_cast<double>(4 * N));
  for (int a = 0; a < 3; ++a) {
    const double sigma = std::sqrt(sq[a] / (4.0 * N));
    std::printf("axis %d: sigma %.4f N (amplitude %.1f, tolerance %.2f %%)\n", a, sigma, amp[a], 400.0 * rel);
    EXPECT_NEAR(sigma, amp[a], 4.0 * rel * amp[a]);
    // Mean: its standard error is σ sqrt(Σρ / n) with Σρ = S(0) / ∫S = 1 / (2 ∫₀^½ S dν).
    EXPECT_NEAR(sum[a] / (4.0 * N), 0.0, 4.0 * amp[a] * std::sqrt(s.sum_rho / (4.0 * N)));
  }

  // Stationary from the start: over many seeds the first tick (and the 50th) already has
  // variance σ² (a filter started at rest would give b0² σ²/σ_unit² ≈ 1e-6 σ²).
  const int seeds = 3000;
  Vec3 first = Vec3::Zero(), later = Vec3::Zero();
  for (int k = 0; k < seeds; ++k) {
    f.reset(1000 + k);
    for (int j = 0; j < 50; ++j) {
      f.step(d);
      for (int c = 0; c < 12; ++c) {
        if (j == 0) first[c % 3] += d[c] * d[c];
        if (j == 49) later[c % 3] += d[c] * d[c];
      }
    }
  }
  const double rel_var = std::sqrt(2.0 / (4.0 * seeds));  // independent draws
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(first[a] / (4.0 * seeds), amp[a] * amp[a], 4.0 * rel_var * amp[a] * amp[a]) << a;
    EXPECT_NEAR(later[a] / (4.0 * seeds), amp[a] * amp[a], 4.0 * rel_var * amp[a] * amp[a]) << a;
  }
}

TEST(ForceDither, SpectrumIsBandLimited) {
  for (const double fc : {5.0, 10.0, 40.0}) {
    ForceDither f(config(Vec3::Constant(10.0), fc), kDt);
    f.reset(7);
    const int N = 100000;
    std::vector<std::vector<double>> ch(12, std::vector<double>(N));
    Input d;
    for (int j = 0; j < N; ++j) {
      f.step(d);
      for (int c = 0; c < 12; ++c) ch[c][static_cast<std::size_t>(j)] = d[c];
    }
    double above = 0.0, total = 0.0;
    for (const auto& x : ch) {
      // Segments with ≥ 16 bins below 2 f_c (resolution f_c / 8 or finer).
      std::size_t seg = 256;
      while (static_cast<double>(seg) * kDt * 2.0 * fc < 16.0) seg *= 2;
      const WelchPower w = welch_power_above(x, 1.0 / kDt, 2.0 * fc, seg);
      above += w.above;
      total += w.total;
    }
    const double expected = power_fraction_above(f, kDt, 2.0 * fc);
    std::printf("f_c %.0f Hz: power above 2 f_c %.3e of the total (filter: %.3e)\n", fc, above / total, expected);
    EXPECT_LT(above / total, 0.01);                // band-limited
    EXPECT_LT(above / total, 3.0 * expected + 1e-4);  // and as the filter says
  }
}

TEST(ForceDither, SeedGivesTheSequence) {
  ForceDither a(config(Vec3(1.0, 2.0, 3.0), 10.0), kDt), b(config(Vec3(1.0, 2.0, 3.0), 10.0), kDt);
  a.reset(5);
  b.reset(5);
  Input da, db;
  for (int j = 0; j < 1000; ++j) {
    a.step(da);
    b.step(db);
    ASSERT_EQ(da, db);
  }
  b.reset(6);
  a.reset(5);
  a.step(da);
  b.step(db);
  EXPECT_NE(da, db);
  // A zero amplitude axis gets exactly zero.
  ForceDither z(config(Vec3(0.0, 2.0, 0.0), 10.0), kDt);
  z.reset(1);
  z.step(da);
  for (int l = 0; l < 4; ++l) {
    EXPECT_EQ(da[3 * l], 0.0);
    EXPECT_NE(da[3 * l + 1], 0.0);
    EXPECT_EQ(da[3 * l + 2], 0.0);
  }
}
