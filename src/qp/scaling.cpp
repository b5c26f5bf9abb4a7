// Ruiz equilibration of the problem data (OSQP's scale_data and its use in the updates): the
// scaled copies P̂ = c D P D, q̂ = c D q, Â = E A D, l̂ = E l, û = E u of the unscaled data
// (P0_, q0_, A0_, l0_, u0_), the factors D, E, c and their inverses.
//
// scale_data() allocates the scaled copies and the work vectors (setup only), then rescale();
// rescale() and apply_scaling() allocate nothing. rescale() computes new factors
// (settings.scaling passes of modified Ruiz, factors within [1e-4, 1e4]; none if 0 passes);
// apply_scaling() scales the unscaled values by the factors in force. Neither touches the
// iterates or the KKT matrix.
#include <algorithm>
#include <cmath>

#include "qp/solver.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

// A norm as the divisor of a scaling step: 1 below kMinScaling (what it measures is left
// unscaled), at most kMaxScaling.
double limit_scaling(double v) {
  if (v < kMinScaling) return 1.0;
  return v > kMaxScaling ? kMaxScaling : v;
}

}  // namespace

void Solver::scale_data() {
  const Eigen::Index n = n_, m = m_;
  // Scaled copies and scaling work vectors.
  P_ = P0_;
  A_ = A0_;
  q_.resize(n);
  l_.resize(m);
  u_.resize(m);
  D_.resize(n);
  Dinv_.resize(n);
  E_.resize(m);
  Einv_.resize(m);
  D_temp_.resize(n);
  D_temp_A_.resize(n);
  E_temp_.resize(m);
  P_norm_.resize(n);
  E_norm_.resize(m);
  D_old_.resize(n);
  E_old_.resize(m);
  rescale();
  matrix_updates_ = 0;
}

void Solver::rescale() {
  // Modified Ruiz equilibration (OSQP's scale_data). The column norms a pass needs are those of
  // the matrices the previous pass left; they are taken while that pass scales the values
  // (one sweep over P̂ and Â per pass for the scaling, one over P̂ for the cost scaling). Every
  // value is computed with the same operations as by separate sweeps: a maximum of absolute
  // values is exact, and max|c·v| = c·max|v| for c > 0 (rounding is monotonic).
  std::copy(P0_.x.begin(), P0_.x.end(), P_.x.begin());
  std::copy(A0_.x.begin(), A0_.x.end(), A_.x.begin());
  q_ = q0_;
  D_.setOnes();
  E_.setOnes();
  c_ = 1.0;
  if (settings_.scaling > 0) unscaled_column_norms();
  for (int it = 0; it < settings_.scaling; ++it) ruiz_pass();
  cinv_ = 1.0 / c_;
  Dinv_ = D_.cwiseInverse();
  Einv_ = E_.cwiseInverse();
  l_ = E_.cwiseProduct(l0_);
  u_ = E_.cwiseProduct(u0_);
}

// Column ∞-norms of the KKT matrix [P Aᵀ; A 0] of the unscaled data (which P̂ and Â hold when
// rescale() calls it): D_temp_ those of P's columns, D_temp_A_ those of A's columns, E_temp_
// those of A's rows (the constraint columns).
void Solver::unscaled_column_norms() {
  D_temp_.setZero();
  D_temp_A_.setZero();
  E_temp_.setZero();
  for (int j = 0; j < n_; ++j)
    for (int p = P_.p[j]; p < P_.p[j + 1]; ++p) {
      const double a = std::abs(P_.x[p]);
      const int i = P_.i[p];
      D_temp_[j] = std::max(D_temp_[j], a);
      D_temp_[i] = std::max(D_temp_[i], a);
    }
  for (int j = 0; j < n_; ++j)
    for (int p = A_.p[j]; p < A_.p[j + 1]; ++p) {
      const double a = std::abs(A_.x[p]);
      D_temp_A_[j] = std::max(D_temp_A_[j], a);
      E_temp_[A_.i[p]] = std::max(E_temp_[A_.i[p]], a);
    }
}

// One pass of modified Ruiz equilibration, given the column ∞-norms of [P̂ Âᵀ; Â 0] in D_temp_,
// D_temp_A_, E_temp_: P̂ ← D_t P̂ D_t, q̂ ← D_t q̂, Â ← E_t Â D_t with D_t, E_t the inverse square
// roots of those norms (D_, E_ accumulate them), then the cost scaling P̂, q̂ ← c_t P̂, c_t q̂ with
// c_t = 1 / max(mean column norm of P̂, ‖q̂‖∞), norms limited by limit_scaling (c_ accumulates
// it). Leaves the column norms of the result in D_temp_, D_temp_A_, E_temp_ for the next pass.
void Solver::ruiz_pass() {
  const int nnzP = static_cast<int>(P_.i.size());
  // D_temp_ / D_temp_A_ / E_temp_ hold the column ∞-norms of [P̂ Âᵀ; Â 0].
  for (int j = 0; j < n_; ++j) D_temp_[j] = 1.0 / std::sqrt(limit_scaling(std::max(D_temp_[j], D_temp_A_[j])));
  for (int i = 0; i < m_; ++i) E_temp_[i] = 1.0 / std::sqrt(limit_scaling(E_temp_[i]));
  // Scale; on the way the column norms of the new P̂ (for the cost scaling) and of the new
  // Â (for the next pass).
  P_norm_.setZero();
  D_temp_A_.setZero();
  E_norm_.setZero();
  for (int j = 0; j < n_; ++j) {
    const double dj = D_temp_[j];
    for (int p = P_.p[j]; p < P_.p[j + 1]; ++p) {
      const int i = P_.i[p];
      P_.x[p] *= D_temp_[i] * dj;
      const double a = std::abs(P_.x[p]);
      P_norm_[j] = std::max(P_norm_[j], a);
      P_norm_[i] = std::max(P_norm_[i], a);
    }
    double col = 0.0;
    for (int p = A_.p[j]; p < A_.p[j + 1]; ++p) {
      const int i = A_.i[p];
      A_.x[p] *= E_temp_[i] * dj;
      const double a = std::abs(A_.x[p]);
      col = std::max(col, a);
      E_norm_[i] = std::max(E_norm_[i], a);
    }
    D_temp_A_[j] = col;
  }
  q_.array() *= D_temp_.array();
  D_.array() *= D_temp_.array();
  E_.array() *= E_temp_.array();

  // Cost scaling: mean column norm of P̂ against ‖q̂‖∞.
  double mean_col = 0.0;
  for (int j = 0; j < n_; ++j) mean_col += P_norm_[j];
  mean_col /= n_;
  const double q_norm = limit_scaling(norm_inf(q_));
  const double c_temp = 1.0 / limit_scaling(std::max(mean_col, q_norm));
  for (int p = 0; p < nnzP; ++p) P_.x[p] *= c_temp;
  q_ *= c_temp;
  c_ *= c_temp;
  // Norms of the next pass: P̂'s scaled by c_temp, Â's as taken above.
  for (int j = 0; j < n_; ++j) D_temp_[j] = c_temp * P_norm_[j];
  E_temp_.swap(E_norm_);
}

void Solver::apply_scaling() {
  // The unscaled values with the equilibration D, E, c in force (the new P̂ = c D P D, Â = E A D).
  for (int j = 0; j < n_; ++j) {
    const double dj = D_[j];
    for (int p = P_.p[j]; p < P_.p[j + 1]; ++p) P_.x[p] = c_ * D_[P_.i[p]] * dj * P0_.x[p];
    for (int p = A_.p[j]; p < A_.p[j + 1]; ++p) A_.x[p] = E_[A_.i[p]] * dj * A0_.x[p];
  }
  q_ = c_ * D_.cwiseProduct(q0_);
}

}  // namespace pinnpc::qp
