// The KKT matrix of the ADMM step and its factorization (OSQP's kkt.c, and the ρ vector of
// its auxil.c): the pattern of the upper triangle of [P̂ + σI, Âᵀ; Â, −diag(1/ρ)] (column n + i
// holds row i of Â) with the maps of P̂'s and Â's entries and of the diagonal into it; each
// row's constraint type and ρ; the numeric values; the LDLᵀ factorization and its inertia.
//
// form_kkt() (the pattern, its symbolic analysis, shared with the polishing system) and
// init_rho_and_factor() run in setup and allocate; set_rho_vector(), assemble_kkt_values(),
// refactor() and update_rho() allocate nothing. After refactor(), kkt_ok_ says whether the
// factorization has the inertia of a convex problem (n positive pivots) and P was symmetric.
#include <algorithm>
#include <vector>

#include "qp/solver.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

constexpr double kRhoEqTol = 1e-4;     // a row with û − l̂ below it is an equality

}  // namespace

void Solver::form_kkt() {
  // KKT pattern, upper triangle: [P + σI, Aᵀ; A, −diag(1/ρ)] stored as columns of [P; ·] and
  // [Aᵀ; −1/ρ] (column n+i holds row i of A).
  const int nk = n_ + m_;
  std::vector<int> count(nk, 0);
  for (int j = 0; j < n_; ++j) {
    bool diag = false;
    for (int p = P0_.p[j]; p < P0_.p[j + 1]; ++p) diag |= (P0_.i[p] == j);
    count[j] = P0_.p[j + 1] - P0_.p[j] + (diag ? 0 : 1);
  }
  for (int i = 0; i < m_; ++i) count[n_ + i] = 1;
  for (std::size_t p = 0; p < A0_.i.size(); ++p) ++count[n_ + A0_.i[p]];
  Kp_.assign(nk + 1, 0);
  for (int c = 0; c < nk; ++c) Kp_[c + 1] = Kp_[c] + count[c];
  Ki_.assign(Kp_[nk], 0);
  K_P_entry_.assign(P0_.i.size(), -1);
  K_diag_.assign(nk, -1);
  K_A_entry_.assign(A0_.i.size(), -1);
  std::vector<int> next(Kp_.begin(), Kp_.end() - 1);
  for (int j = 0; j < n_; ++j) {
    for (int p = P0_.p[j]; p < P0_.p[j + 1]; ++p) {
      const int k = next[j]++;
      Ki_[k] = P0_.i[p];
      K_P_entry_[p] = k;
      if (P0_.i[p] == j) K_diag_[j] = k;
    }
    if (K_diag_[j] < 0) {
      const int k = next[j]++;
      Ki_[k] = j;
      K_diag_[j] = k;
    }
  }
  for (int j = 0; j < n_; ++j)
    for (int p = A0_.p[j]; p < A0_.p[j + 1]; ++p) {
      const int c = n_ + A0_.i[p];
      const int k = next[c]++;
      Ki_[k] = j;
      K_A_entry_[p] = k;
    }
  for (int i = 0; i < m_; ++i) {
    const int c = n_ + i;
    const int k = next[c]++;
    Ki_[k] = c;
    K_diag_[c] = k;
  }
  Kx_.assign(Ki_.size(), 0.0);
  Kx_pol_.assign(Ki_.size(), 0.0);
  ldl_.analyze(nk, Kp_, Ki_);
  ldl_pol_ = ldl_;
}

void Solver::init_rho_and_factor() {
  const Eigen::Index m = m_;
  rho_ = std::clamp(settings_.rho, settings_.rho_min, settings_.rho_max);
  constr_type_.assign(m, 2);  // no type yet: set_rho_vector() assigns all
  rho_vec_.resize(m);
  rho_inv_vec_.resize(m);
  set_rho_vector();
  assemble_kkt_values();
  refactor();
}

bool Solver::set_rho_vector() {
  bool changed = false;
  for (int i = 0; i < m_; ++i) {
    signed char t = 0;
    if (l_[i] < -kInfThreshold && u_[i] > kInfThreshold) t = -1;
    else if (u_[i] - l_[i] < kRhoEqTol) t = 1;
    if (t != constr_type_[i]) changed = true;
    constr_type_[i] = t;
    const double r = t < 0 ? settings_.rho_min : (t > 0 ? settings_.rho_eq_over_rho_ineq * rho_ : rho_);
    rho_vec_[i] = r;
    rho_inv_vec_[i] = 1.0 / r;
  }
  return changed;
}

void Solver::assemble_kkt_values() {
  std::fill(Kx_.begin(), Kx_.end(), 0.0);
  for (std::size_t p = 0; p < P_.x.size(); ++p) Kx_[K_P_entry_[p]] += P_.x[p];
  for (int j = 0; j < n_; ++j) Kx_[K_diag_[j]] += settings_.sigma;
  for (std::size_t p = 0; p < A_.x.size(); ++p) Kx_[K_A_entry_[p]] = A_.x[p];
  for (int i = 0; i < m_; ++i) Kx_[K_diag_[n_ + i]] = -rho_inv_vec_[i];
}

void Solver::refactor() {
  const bool ok = ldl_.factor(Kx_.data());
  kkt_ok_ = ok && ldl_.positive_pivots() == n_ && P_symmetric_;
  kkt_dirty_ = false;
  ++factorizations_;
}

void Solver::update_rho(double rho_new) {
  rho_ = std::clamp(rho_new, settings_.rho_min, settings_.rho_max);
  for (int i = 0; i < m_; ++i) {
    const signed char t = constr_type_[i];
    const double r = t < 0 ? settings_.rho_min : (t > 0 ? settings_.rho_eq_over_rho_ineq * rho_ : rho_);
    rho_vec_[i] = r;
    rho_inv_vec_[i] = 1.0 / r;
    Kx_[K_diag_[n_ + i]] = -rho_inv_vec_[i];
  }
  refactor();
}

}  // namespace pinnpc::qp
