#include "experiments/datagen/force_dither.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <complex>

#include "common/random.hpp"

namespace pinnpc::experiments {

namespace {

constexpr int kStates = 2 * ForceDither::kSections;
using MatS = Eigen::Matrix<double, kStates, kStates>;
using VecS = Eigen::Matrix<double, kStates, 1>;

}  // namespace

ForceDither::ForceDither(const ForceDitherConfig& config, double dt) : config_(config), dt_(dt) {
  // Butterworth poles of order 4 in pairs with quality factors Q = 1 / (2 cos θ),
  // θ = π/8, 3π/8; each pair is the biquad Ω² / (s² + (Ω/Q) s + Ω²), mapped with the bilinear
  // transform s = (2/dt)(1 − z⁻¹)/(1 + z⁻¹) and Ω prewarped so the cut-off stays at
  // bandwidth_hz: with K = tan(π f_c dt) the sections are
  //   b = K² (1, 2, 1) / n,  a1 = 2 (K² − 1) / n,  a2 = (1 − K/Q + K²) / n,  n = 1 + K/Q + K².
  const double K = std::tan(M_PI * config_.bandwidth_hz * dt_);
  for (int k = 0; k < kSections; ++k) {
    const double theta = M_PI * (2 * k + 1) / (4.0 * kSections);
    const double Q = 1.0 / (2.0 * std::cos(theta));
    const double n = 1.0 + K / Q + K * K;
    Biquad& s = sections_[k];
    s.b0 = K * K / n;
    s.b1 = 2.0 * s.b0;
    s.b2 = s.b0;
    s.a1 = 2.0 * (K * K - 1.0) / n;
    s.a2 = (1.0 - K / Q + K * K) / n;
  }

  // State space of the cascade (z⁺ = A z + B x, y = C z + D x), the state being each
  // section's [s1, s2] of the transposed direct form: section k has A_k = [−a1 1; −a2 0],
  // B_k = [b1 − a1 b0; b2 − a2 b0], C_k = [1 0], D_k = b0, and feeds the next section.
  MatS A = MatS::Zero();
  VecS B = VecS::Zero();
  Eigen::Matrix<double, 1, kStates> C = Eigen::Matrix<double, 1, kStates>::Zero();
  double D = 1.0;  // of the cascade so far (input → current output)
  for (int k = 0; k < kSections; ++k) {
    const Biquad& s = sections_[k];
    const int i = 2 * k;
    const Eigen::Vector2d Bk(s.b1 - s.a1 * s.b0, s.b2 - s.a2 * s.b0);
    A(i, i) = -s.a1;
    A(i, i + 1) = 1.0;
    A(i + 1, i) = -s.a2;
    // The section's input is the previous output C z + D x.
    A.block(i, 0, 2, kStates) += Bk * C;
    B.segment<2>(i) = Bk * D;
    C *= s.b0;
    C(i) += 1.0;
    D *= s.b0;
  }
  // Stationary covariance for unit white input, Σ = A Σ Aᵀ + B Bᵀ, by doubling:
  // Σ = Σ_j A^j B Bᵀ A^jᵀ summed in blocks of 2^m terms.
  MatS S = B * B.transpose(), Ap = A;
  for (int m = 0; m < 64 && Ap.cwiseAbs().maxCoeff() > 1e-300; ++m) {
    S += Ap * S * Ap.transpose();
    Ap = Ap * Ap;
  }
  unit_sigma_ = std::sqrt((C * S * C.transpose())(0, 0) + D * D);
  // Σ = V Λ Vᵀ → L = V Λ^½ (robust to the round-off of a nearly singular Σ).
  const Eigen::SelfAdjointEigenSolver<MatS> eig(S);
  state_chol_ = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).cwiseSqrt().asDiagonal();
  reset(0);
}

double ForceDither::normal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - uniform01(rng_);  // (0, 1]: log finite
  const double u2 = uniform01(rng_);
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * M_PI * u2);
}

void ForceDither::reset(std::uint64_t seed) noexcept {
  rng_.seed(seed);
  has_spare_ = false;
  for (FilterState& s : state_) {
    VecS w;
    for (int i = 0; i < kStates; ++i) w[i] = normal();
    const VecS z = state_chol_ * w;
    for (int i = 0; i < kStates; ++i) s[i] = z[i];
  }
}

double ForceDither::filter(FilterState& s, double x) const noexcept {
  for (int k = 0; k < kSections; ++k) {
    const Biquad& q = sections_[k];
    double& s1 = s[2 * k];
    double& s2 = s[2 * k + 1];
    const double y = q.b0 * x + s1;
    s1 = q.b1 * x - q.a1 * y + s2;
    s2 = q.b2 * x - q.a2 * y;
    x = y;
  }
  return x;
}

void ForceDither::step(Input& d_W) noexcept {
  for (int c = 0; c < 12; ++c) {
    const double y = filter(state_[c], normal());
    d_W[c] = config_.amplitude_N[c % 3] * y / unit_sigma_;
  }
}

double ForceDither::power_gain(double f_hz) const noexcept {
  const std::complex<double> z1 = std::polar(1.0, -2.0 * M_PI * f_hz * dt_);  // z⁻¹
  std::complex<double> h = 1.0;
  for (const Biquad& q : sections_) h *= (q.b0 + q.b1 * z1 + q.b2 * z1 * z1) / (1.0 + q.a1 * z1 + q.a2 * z1 * z1);
  return std::norm(h);
}

}  // namespace pinnpc::experiments
