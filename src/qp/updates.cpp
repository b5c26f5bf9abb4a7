// Changes of the problem and of the iterates between solves (OSQP's osqp_update_* ,
// osqp_warm_start, osqp_cold_start, osqp_update_settings): new q, bounds, P and A values on
// the patterns given to setup, a given or a zero starting point, the settings that do not
// shape the factorization. load_P_values / load_A_values (also used by setup) check and store
// new unscaled matrix values.
//
// After setup nothing here allocates or throws (update_settings throws InputError for bad
// settings). An update checks its arguments before it changes anything and returns why it
// rejected them. q and bound updates rescale with the factors in force; a matrix update
// re-equilibrates (or scales by the factors in force between settings.equilibrate_interval
// updates) and carries the iterates through the change of scaling. Updates that change KKT
// values only mark them for the next solve(), which factors once for all of them.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "common/error.hpp"
#include "qp/solver.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

bool same_pattern(const SparseMatrix& M, const std::vector<int>& p, const std::vector<int>& i) {
  if (!M.isCompressed() || static_cast<std::size_t>(M.outerSize() + 1) != p.size() ||
      static_cast<std::size_t>(M.nonZeros()) != i.size())
    return false;
  return std::memcmp(M.outerIndexPtr(), p.data(), p.size() * sizeof(int)) == 0 &&
         (i.empty() || std::memcmp(M.innerIndexPtr(), i.data(), i.size() * sizeof(int)) == 0);
}

}  // namespace

UpdateStatus Solver::update_q(const Eigen::VectorXd& q) {
  if (!set_up_) return UpdateStatus::not_set_up;
  if (q.size() != n_) return UpdateStatus::dimension_mismatch;
  if (!all_finite(q.data(), q.size())) return UpdateStatus::non_finite;
  const auto t0 = Clock::now();
  q0_ = q;
  q_ = c_ * D_.cwiseProduct(q0_);
  update_ms_ += ms_since(t0);
  return UpdateStatus::ok;
}

UpdateStatus Solver::update_bounds(const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  if (!set_up_) return UpdateStatus::not_set_up;
  if (l.size() != m_ || u.size() != m_) return UpdateStatus::dimension_mismatch;
  for (int i = 0; i < m_; ++i)
    if (std::isnan(l[i]) || std::isnan(u[i]) || l[i] > u[i]) return UpdateStatus::invalid_bounds;
  const auto t0 = Clock::now();
  clamp_infinity(l, l0_);
  clamp_infinity(u, u0_);
  l_ = E_.cwiseProduct(l0_);
  u_ = E_.cwiseProduct(u0_);
  if (set_rho_vector()) {
    for (int i = 0; i < m_; ++i) Kx_[K_diag_[n_ + i]] = -rho_inv_vec_[i];
    kkt_dirty_ = true;  // factored once at the next solve(), with any other update's values
  }
  update_ms_ += ms_since(t0);
  return UpdateStatus::ok;
}

bool Solver::load_P_values(const SparseMatrix& P, UpdateStatus& st) {
  if (P.rows() != n_ || P.cols() != n_) {
    st = UpdateStatus::dimension_mismatch;
    return false;
  }
  if (!same_pattern(P, P_in_p_, P_in_i_)) {
    st = UpdateStatus::pattern_mismatch;
    return false;
  }
  const double* v = P.valuePtr();
  if (!all_finite(v, P.nonZeros())) {
    st = UpdateStatus::non_finite;
    return false;
  }
  std::fill(P0_.x.begin(), P0_.x.end(), 0.0);
  const int nnz = static_cast<int>(P_in_i_.size());
  for (int p = 0; p < nnz; ++p)
    if (P_in_to_upper_[p] >= 0) P0_.x[P_in_to_upper_[p]] = v[p];
  P_symmetric_ = true;
  for (int p = 0; p < nnz; ++p) {
    if (P_in_mirror_[p] < 0) continue;
    const double a = v[p], b = P0_.x[P_in_mirror_[p]];
    if (std::abs(a - b) > 1e-12 * std::max(std::abs(a), std::abs(b))) P_symmetric_ = false;
  }
  return true;
}

bool Solver::load_A_values(const SparseMatrix& A, UpdateStatus& st) {
  if (A.rows() != m_ || A.cols() != n_) {
    st = UpdateStatus::dimension_mismatch;
    return false;
  }
  if (!same_pattern(A, A_in_p_, A_in_i_)) {
    st = UpdateStatus::pattern_mismatch;
    return false;
  }
  if (!all_finite(A.valuePtr(), A.nonZeros())) {
    st = UpdateStatus::non_finite;
    return false;
  }
  std::copy(A.valuePtr(), A.valuePtr() + A.nonZeros(), A0_.x.begin());
  return true;
}

void Solver::after_matrix_update() {
  // Keep the iterates (for warm starting) through the change of equilibration.
  D_old_ = D_;
  E_old_ = E_;
  const double c_old = c_;
  if (matrix_updates_ % settings_.equilibrate_interval == 0) rescale();
  else apply_scaling();
  ++matrix_updates_;
  for (int j = 0; j < n_; ++j) x_[j] *= D_old_[j] * Dinv_[j];
  for (int i = 0; i < m_; ++i) {
    z_[i] *= E_[i] / E_old_[i];
    y_[i] *= (c_ / c_old) * E_old_[i] * Einv_[i];
  }
  set_rho_vector();
  assemble_kkt_values();
  kkt_dirty_ = true;  // factored once at the next solve(), with any other update's values
}

UpdateStatus Solver::update_P_values(const SparseMatrix& P) {
  if (!set_up_) return UpdateStatus::not_set_up;
  const auto t0 = Clock::now();
  UpdateStatus st = UpdateStatus::ok;
  if (!load_P_values(P, st)) return st;
  after_matrix_update();
  update_ms_ += ms_since(t0);
  return st;
}

UpdateStatus Solver::update_A_values(const SparseMatrix& A) {
  if (!set_up_) return UpdateStatus::not_set_up;
  const auto t0 = Clock::now();
  UpdateStatus st = UpdateStatus::ok;
  if (!load_A_values(A, st)) return st;
  after_matrix_update();
  update_ms_ += ms_since(t0);
  return st;
}

UpdateStatus Solver::update_P_A_values(const SparseMatrix& P, const SparseMatrix& A) {
  if (!set_up_) return UpdateStatus::not_set_up;
  const auto t0 = Clock::now();
  UpdateStatus st = UpdateStatus::ok;
  if (A.rows() != m_ || A.cols() != n_) return UpdateStatus::dimension_mismatch;
  if (!same_pattern(A, A_in_p_, A_in_i_)) return UpdateStatus::pattern_mismatch;
  if (!all_finite(A.valuePtr(), A.nonZeros())) return UpdateStatus::non_finite;
  if (!load_P_values(P, st)) return st;
  load_A_values(A, st);
  after_matrix_update();
  update_ms_ += ms_since(t0);
  return st;
}

UpdateStatus Solver::warm_start(const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  if (!set_up_) return UpdateStatus::not_set_up;
  if (x.size() != n_ || y.size() != m_) return UpdateStatus::dimension_mismatch;
  if (!all_finite(x.data(), n_) || !all_finite(y.data(), m_)) return UpdateStatus::non_finite;
  x_ = Dinv_.cwiseProduct(x);
  y_ = c_ * Einv_.cwiseProduct(y);
  csc_mul(A_.p, A_.i, A_.x, x_, z_);
  return UpdateStatus::ok;
}

void Solver::cold_start() {
  x_.setZero();
  z_.setZero();
  y_.setZero();
}

void Solver::update_settings(const Settings& s) {
  s.validate();
  if (set_up_ && (s.sigma != settings_.sigma || s.scaling != settings_.scaling ||
                  s.rho_min != settings_.rho_min || s.rho_max != settings_.rho_max ||
                  s.rho_eq_over_rho_ineq != settings_.rho_eq_over_rho_ineq))
    throw InputError("qp settings", "sigma/scaling/rho_*",
                     "expected the values given to setup (they shape the factorization), got new ones");
  settings_ = s;
}

}  // namespace pinnpc::qp
