// Polishing (OSQP's polish.c): from an ADMM solution, guess the active constraints, solve
// the reduced KKT system [P̂ + δI, Âₐᵀ; Âₐ, −δI] (on the full KKT pattern of form_kkt(),
// inactive rows decoupled) with settings.polish_refine_iter steps of iterative refinement
// against the unregularized system, make (z, y) consistent, and keep the polished point only
// if its residuals improve on ADMM's (then result_.polished and its residuals and objective).
// It allocates nothing. No active row, or a polishing factorization that fails or has the
// wrong inertia, leaves the ADMM solution.
#include <algorithm>

#include "qp/solver.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

void Solver::polish() {
  Result& r = result_;
  const int n = n_, m = m_;
  int n_active = 0;
  for (int i = 0; i < m; ++i) {
    signed char a = 0;
    if (z_[i] - l_[i] < -y_[i] || l_[i] == u_[i]) a = -1;
    else if (u_[i] - z_[i] < y_[i]) a = 1;
    active_[i] = a;
    n_active += (a != 0);
  }
  if (n_active == 0) return;

  // Reduced KKT on the full pattern: inactive rows decoupled (zero row, unit diagonal).
  std::fill(Kx_pol_.begin(), Kx_pol_.end(), 0.0);
  for (std::size_t p = 0; p < P_.x.size(); ++p) Kx_pol_[K_P_entry_[p]] += P_.x[p];
  for (int j = 0; j < n; ++j) Kx_pol_[K_diag_[j]] += settings_.delta;
  for (int j = 0; j < n; ++j)
    for (int p = A_.p[j]; p < A_.p[j + 1]; ++p)
      Kx_pol_[K_A_entry_[p]] = active_[A_.i[p]] != 0 ? A_.x[p] : 0.0;
  for (int i = 0; i < m; ++i) Kx_pol_[K_diag_[n + i]] = active_[i] != 0 ? -settings_.delta : -1.0;
  if (!ldl_pol_.factor(Kx_pol_.data()) || ldl_pol_.positive_pivots() != n) return;

  for (int j = 0; j < n; ++j) pol_rhs_[j] = -q_[j];
  for (int i = 0; i < m; ++i) pol_rhs_[n + i] = active_[i] < 0 ? l_[i] : (active_[i] > 0 ? u_[i] : 0.0);
  pol_sol_ = pol_rhs_;
  ldl_pol_.solve(pol_sol_.data());
  // Iterative refinement against the unregularized system [P Aₐᵀ; Aₐ 0].
  for (int k = 0; k < settings_.polish_refine_iter; ++k) {
    pol_x_ = pol_sol_.head(n);
    pol_y_ = pol_sol_.tail(m);
    sym_mul(P_.p, P_.i, P_.x, pol_x_, Pdelta_x_);
    csc_tmul(A_.p, A_.i, A_.x, pol_y_, Atdelta_y_);
    csc_mul(A_.p, A_.i, A_.x, pol_x_, Adelta_x_);
    for (int j = 0; j < n; ++j) pol_res_[j] = pol_rhs_[j] - Pdelta_x_[j] - Atdelta_y_[j];
    for (int i = 0; i < m; ++i)
      pol_res_[n + i] = pol_rhs_[n + i] - (active_[i] != 0 ? Adelta_x_[i] : -pol_y_[i]);
    ldl_pol_.solve(pol_res_.data());
    pol_sol_ += pol_res_;
  }
  pol_x_ = pol_sol_.head(n);
  for (int i = 0; i < m; ++i) pol_y_[i] = active_[i] != 0 ? pol_sol_[n + i] : 0.0;
  csc_mul(A_.p, A_.i, A_.x, pol_x_, pol_z_);
  // Make (z, y) consistent: z ∈ [l, u], y in the normal cone at z.
  for (int i = 0; i < m; ++i) {
    const double t = pol_y_[i] + pol_z_[i];
    const double zi = std::min(std::max(t, l_[i]), u_[i]);
    pol_z_[i] = zi;
    pol_y_[i] = t - zi;
  }

  // Residuals at the polished point; keep it only if it improves on ADMM's.
  const double prim_admm = prim_res_, dual_admm = dual_res_;
  x_.swap(pol_x_);
  z_.swap(pol_z_);
  y_.swap(pol_y_);
  compute_residuals();
  const bool better = (prim_res_ < prim_admm && dual_res_ < dual_admm) ||
                      (prim_res_ < prim_admm && dual_admm < 1e-10) ||
                      (dual_res_ < dual_admm && prim_admm < 1e-10);
  if (better) {
    r.polished = true;
    r.prim_res = prim_res_;
    r.dual_res = dual_res_;
    r.objective = obj_;
    r.duality_gap = gap_;
  } else {
    x_.swap(pol_x_);
    z_.swap(pol_z_);
    y_.swap(pol_y_);
  }
}

}  // namespace pinnpc::qp
