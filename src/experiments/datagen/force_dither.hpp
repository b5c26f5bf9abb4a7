#pragma once
// Band-limited random foot forces for persistent excitation of the training data
// (docs/data.md, "Force dither"). The closed-loop controller picks its forces from the state;
// a dither d added to them varies the input independently of the state, so a model of the
// dynamics sees the response to the forces themselves (∂x/∂u).
//
// Each of the 12 channels (legs LF, RF, LH, RH × world x, y, z) is Gaussian white noise at the
// control rate through a 4th-order Butterworth low-pass (two biquad sections, bilinear
// transform with the cut-off prewarped), scaled so that the stationary standard deviation of
// axis a is amplitude_N[a] exactly. The filter state starts in a draw from its stationary
// distribution, so the dither is stationary from the first tick (no warm-up transient).
// Normal variates come from Box–Muller on 53-bit uniforms of std::mt19937_64, both fixed by
// the standard, so a seed gives the same sequence on every platform.
#include <array>
#include <cstdint>
#include <random>

#include "common/types.hpp"

namespace pinnpc::experiments {

struct ForceDitherConfig {
  Vec3 amplitude_N = Vec3::Zero();  // N, σ of each stance foot's added force per world axis x, y, z; 0: off
  double bandwidth_hz = 10.0;       // Hz, −3 dB cut-off of the low-pass, in (0, control rate / 2)
  bool enabled() const { return (amplitude_N.array() > 0.0).any(); }
};

class ForceDither {
 public:
  static constexpr int kSections = 2;  // biquads: a 4th-order Butterworth

  // dt: s, control period (> 0, bandwidth_hz < 1 / (2 dt)). The config is assumed valid
  // (DatagenConfig::validate checks it). Allocation-free after construction.
  ForceDither(const ForceDitherConfig& config, double dt);

  // Restarts the sequence of `seed`: every channel's filter state drawn from its stationary
  // distribution. Allocation-free.
  void reset(std::uint64_t seed) noexcept;
  // Advances one control tick and writes the dither of this tick, N, world, per foot
  // (order of Input: LF xyz, RF xyz, LH xyz, RH xyz). Allocation-free, never throws.
  void step(Input& d_W) noexcept;

  // Stationary σ of the unit-variance-input filter (before the amplitude scaling): the
  // normalization, exposed for tests.
  double unit_sigma() const noexcept { return unit_sigma_; }
  // The filter's power gain |H(e^{iωdt})|² at frequency f (Hz), normalized to 1 at f = 0.
  double power_gain(double f_hz) const noexcept;

 private:
  struct Biquad {
    double b0 = 0.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;  // y = (b0 + b1 z⁻¹ + b2 z⁻²) / (1 + a1 z⁻¹ + a2 z⁻²) x
  };
  using FilterState = std::array<double, 2 * kSections>;  // per channel: [s1, s2] of each section (DF-II transposed)

  double normal() noexcept;  // N(0, 1)
  double filter(FilterState& s, double x) const noexcept;

  ForceDitherConfig config_;
  double dt_ = 0.0;
  std::array<Biquad, kSections> sections_{};
  double unit_sigma_ = 1.0;
  // Cholesky factor L of the stationary state covariance for unit input (Σ = L Lᵀ).
  Eigen::Matrix<double, 2 * kSections, 2 * kSections> state_chol_ =
      Eigen::Matrix<double, 2 * kSections, 2 * kSections>::Zero();
  std::array<FilterState, 12> state_{};
  std::mt19937_64 rng_;
  double spare_ = 0.0;  // second Box–Muller variate
  bool has_spare_ = false;
};

}  // namespace pinnpc::experiments
