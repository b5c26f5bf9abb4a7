#pragma once
// Expected statistics of the force dither, from the filter's own spectrum S(ν) = |H(ν)|²
// (ν = f dt, cycles per tick, S(0) = 1), for the tolerances of the dither tests; and a Welch
// periodogram to measure the spectrum of a recorded series.
//
// For a zero-mean Gaussian stationary sequence with autocorrelation ρ, the mean square of n
// samples has Var(ŝ²)/σ⁴ = (2/n) Σ_τ ρ(τ)² (large n), and by Parseval
//   Σ_τ ρ(τ)² = ∫_{−½}^{½} S² dν / (∫_{−½}^{½} S dν)²,   Σ_τ ρ(τ) = S(0) / ∫_{−½}^{½} S dν.
// σ̂ = sqrt(ŝ²) then has the relative standard deviation ½ sqrt(Var(ŝ²)) / σ².
#include <cmath>
#include <utility>
#include <vector>

#include "experiments/datagen/force_dither.hpp"

namespace pinnpc::test {

struct SpectrumIntegrals {
  double sum_rho2 = 0.0;  // Σ_τ ρ(τ)²
  double sum_rho = 0.0;   // Σ_τ ρ(τ)
};

// |A(ν)|² of the mean over `average` ticks (a boxcar); 1 for average ≤ 1.
inline double boxcar_gain(double nu, int average) {
  if (average <= 1 || nu == 0.0) return 1.0;
  const double a = std::sin(M_PI * nu * average) / (average * std::sin(M_PI * nu));
  return a * a;
}

// ∫₀^½ g(ν) dν by the midpoint rule on a fine grid (S varies on the scale of f_c dt).
template <class G>
double integrate_half(G g, int points = 400000) {
  double s = 0.0;
  const double h = 0.5 / points;
  for (int i = 0; i < points; ++i) s += g((i + 0.5) * h);
  return s * h;
}

inline SpectrumIntegrals spectrum_integrals(const experiments::ForceDither& f, double dt) {
  const auto S = [&](double nu) { return f.power_gain(nu / dt); };
  const double I1 = integrate_half(S);
  const double I2 = integrate_half([&](double nu) { return S(nu) * S(nu); });
  SpectrumIntegrals r;
  r.sum_rho2 = 2.0 * I2 / (4.0 * I1 * I1);
  r.sum_rho = 1.0 / (2.0 * I1);
  return r;
}

// Relative standard deviation of σ̂ from n samples (pooled independent channels add up n).
inline double sigma_rel_std(const SpectrumIntegrals& s, double n) { return 0.5 * std::sqrt(2.0 * s.sum_rho2 / n); }

// Variance of the `average`-tick means relative to σ²: ∫ S |A|² / ∫ S.
inline double boxcar_variance_ratio(const experiments::ForceDither& f, double dt, int average) {
  const auto S = [&](double nu) { return f.power_gain(nu / dt); };
  return integrate_half([&](double nu) { return S(nu) * boxcar_gain(nu, average); }) / integrate_half(S);
}

// Fraction of the power at frequencies ≥ f0 (Hz), of the ticks (average = 1) or of the
// `average`-tick means.
inline double power_fraction_above(const experiments::ForceDither& f, double dt, double f0, int average = 1) {
  const auto P = [&](double nu) { return f.power_gain(nu / dt) * boxcar_gain(nu, average); };
  return integrate_half([&](double nu) { return nu >= f0 * dt ? P(nu) : 0.0; }) / integrate_half(P);
}

struct WelchPower {
  double above = 0.0, total = 0.0;  // summed periodogram power at bins ≥ f0, and at all bins
};

// In-place radix-2 FFT of (re, im), size a power of 2.
inline void fft(std::vector<double>& re, std::vector<double>& im) {
  const std::size_t n = re.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) {
      std::swap(re[i], re[j]);
      std::swap(im[i], im[j]);
    }
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double a = -2.0 * M_PI / static_cast<double>(len);
    for (std::size_t i = 0; i < n; i += len)
      for (std::size_t k = 0; k < len / 2; ++k) {
        const double wr = std::cos(a * k), wi = std::sin(a * k);
        const std::size_t p = i + k, q = i + k + len / 2;
        const double tr = re[q] * wr - im[q] * wi, ti = re[q] * wi + im[q] * wr;
        re[q] = re[p] - tr;
        im[q] = im[p] - ti;
        re[p] += tr;
        im[p] += ti;
      }
  }
}

// Welch: Hann-windowed segments of `seg` samples (a power of 2), 50 % overlap, bins
// 0 … seg/2 each counted once. The Hann window's leakage falls as 1/Δbin³, so with 2 f0
// spanning many bins the bins above f0 see the signal's own power there.
inline WelchPower welch_power_above(const std::vector<double>& x, double fs, double f0, std::size_t seg = 256) {
  WelchPower w;
  const auto first = static_cast<std::size_t>(std::ceil(f0 * static_cast<double>(seg) / fs));
  std::vector<double> re(seg), im(seg);
  for (std::size_t s0 = 0; s0 + seg <= x.size(); s0 += seg / 2) {
    for (std::size_t i = 0; i < seg; ++i) {
      re[i] = (0.5 - 0.5 * std::cos(2.0 * M_PI * static_cast<double>(i) / static_cast<double>(seg))) * x[s0 + i];
      im[i] = 0.0;
    }
    fft(re, im);
    for (std::size_t k = 0; k <= seg / 2; ++k) {
      const double p = re[k] * re[k] + im[k] * im[k];
      w.total += p;
      if (k >= first) w.above += p;
    }
  }
  return w;
}

}  // namespace pinnpc::test
