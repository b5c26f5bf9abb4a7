// Residuals, termination and infeasibility tests of the ADMM iterates, and the ρ estimate
// (OSQP's auxil.c: update_info, check_termination, is_primal_infeasible, is_dual_infeasible,
// compute_rho_estimate), with OSQP 1.0's rules:
//   prim_res = ‖Ax − z‖∞, dual_res = ‖Px + q + Aᵀy‖∞ (of the unscaled problem unless
//   settings.scaled_termination), each against eps_abs + eps_rel × the norm of its terms;
//   objective ½xᵀPx + qᵀx and duality gap xᵀPx + qᵀx + S_C(y) (checked if check_dualgap);
//   δy certifies primal infeasibility, δx dual infeasibility (the last ADMM step's changes).
// check_termination() sets result_.status and returns true when one of these holds (with 10×
// the tolerances if approximate). Nothing here allocates or throws.
#include <algorithm>
#include <cmath>

#include "qp/solver.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

constexpr double kDivisionTol = 1.0 / kInfinity;

}  // namespace

void Solver::compute_residuals() {
  if (m_ > 0) {
    csc_mul(A_.p, A_.i, A_.x, x_, Ax_);
    tmp_m_ = Ax_ - z_;
    prim_res_scaled_ = norm_inf(tmp_m_);
    prim_res_ = settings_.scaled_termination ? prim_res_scaled_ : scaled_norm_inf(Einv_, tmp_m_);
  } else {
    prim_res_scaled_ = prim_res_ = 0.0;
  }
  sym_mul(P_.p, P_.i, P_.x, x_, Px_);
  csc_tmul(A_.p, A_.i, A_.x, y_, Aty_);
  tmp_n_ = q_ + Px_ + Aty_;
  dual_res_scaled_ = norm_inf(tmp_n_);
  dual_res_ = settings_.scaled_termination ? dual_res_scaled_ : cinv_ * scaled_norm_inf(Dinv_, tmp_n_);

  xPx_ = dot(Px_, x_);
  qx_ = dot(q_, x_);
  double sc = 0.0;
  for (int i = 0; i < m_; ++i) {
    const double yi = y_[i];
    if (yi > 0.0 && u_[i] < kInfThreshold) sc += u_[i] * yi;
    else if (yi < 0.0 && l_[i] > -kInfThreshold) sc += l_[i] * yi;
  }
  sc_ = sc;
  obj_ = cinv_ * (0.5 * xPx_ + qx_);
  gap_ = cinv_ * (xPx_ + qx_ + sc_);
}

bool Solver::is_primal_infeasible(double eps) {
  // δy projected on the polar of the recession cone of [l, u].
  for (int i = 0; i < m_; ++i) {
    const bool u_inf = u_[i] > kInfThreshold, l_inf = l_[i] < -kInfThreshold;
    if (u_inf && l_inf) delta_y_[i] = 0.0;
    else if (u_inf) delta_y_[i] = std::min(delta_y_[i], 0.0);
    else if (l_inf) delta_y_[i] = std::max(delta_y_[i], 0.0);
  }
  const double norm_dy = settings_.scaled_termination ? norm_inf(delta_y_) : scaled_norm_inf(E_, delta_y_);
  if (!(norm_dy > kDivisionTol)) return false;
  double lhs = 0.0;
  for (int i = 0; i < m_; ++i) {
    const double d = delta_y_[i];
    lhs += d > 0.0 ? u_[i] * d : l_[i] * d;
  }
  if (!(lhs < 0.0)) return false;
  csc_tmul(A_.p, A_.i, A_.x, delta_y_, Atdelta_y_);
  const double norm_aty = settings_.scaled_termination ? norm_inf(Atdelta_y_) : scaled_norm_inf(Dinv_, Atdelta_y_);
  return norm_aty < eps * norm_dy;
}

bool Solver::is_dual_infeasible(double eps) {
  const double norm_dx = settings_.scaled_termination ? norm_inf(delta_x_) : scaled_norm_inf(D_, delta_x_);
  const double cost_scale = settings_.scaled_termination ? 1.0 : c_;
  if (!(norm_dx > kDivisionTol)) return false;
  if (!(dot(q_, delta_x_) < 0.0)) return false;
  sym_mul(P_.p, P_.i, P_.x, delta_x_, Pdelta_x_);
  const double norm_pdx = settings_.scaled_termination ? norm_inf(Pdelta_x_) : scaled_norm_inf(Dinv_, Pdelta_x_);
  if (!(norm_pdx < cost_scale * eps * norm_dx)) return false;
  if (m_ == 0) return true;
  csc_mul(A_.p, A_.i, A_.x, delta_x_, Adelta_x_);
  const double tol = eps * norm_dx;
  for (int i = 0; i < m_; ++i) {
    const double a = settings_.scaled_termination ? Adelta_x_[i] : Einv_[i] * Adelta_x_[i];
    if ((u_[i] < kInfThreshold && a > tol) || (l_[i] > -kInfThreshold && a < -tol)) return false;
  }
  return true;
}

bool Solver::check_termination(bool approximate) {
  Status& status = result_.status;
  if (!(prim_res_ <= kInfinity) || !(dual_res_ <= kInfinity)) {  // diverged (or NaN)
    status = Status::non_convex;
    return true;
  }
  const double f = approximate ? 10.0 : 1.0;
  const double eps_abs = f * settings_.eps_abs, eps_rel = f * settings_.eps_rel;
  const bool unscaled = !settings_.scaled_termination;
  bool prim_ok = false, dual_ok = false, prim_inf = false, dual_inf = false;
  if (m_ == 0) {
    prim_ok = true;
  } else {
    const double rel = unscaled ? std::max(scaled_norm_inf(Einv_, z_), scaled_norm_inf(Einv_, Ax_))
                                : std::max(norm_inf(z_), norm_inf(Ax_));
    prim_ok = prim_res_ < eps_abs + eps_rel * rel;
    if (!prim_ok) prim_inf = is_primal_infeasible(f * settings_.eps_prim_inf);
  }
  {
    double rel = unscaled ? std::max({scaled_norm_inf(Dinv_, q_), scaled_norm_inf(Dinv_, Aty_),
                                      scaled_norm_inf(Dinv_, Px_)})
                          : std::max({norm_inf(q_), norm_inf(Aty_), norm_inf(Px_)});
    if (unscaled) rel *= cinv_;
    dual_ok = dual_res_ < eps_abs + eps_rel * rel;
    if (!dual_ok) dual_inf = is_dual_infeasible(f * settings_.eps_dual_inf);
  }
  bool gap_ok = true;
  if (settings_.check_dualgap) {
    const double k = unscaled ? cinv_ : 1.0;
    const double rel = k * std::max({std::abs(xPx_), std::abs(qx_), std::abs(sc_)});
    const double gap = unscaled ? gap_ : gap_ * c_;
    gap_ok = std::abs(gap) < eps_abs + eps_rel * rel;
  }
  if (prim_ok && dual_ok && gap_ok) {
    status = approximate ? Status::solved_inaccurate : Status::solved;
    return true;
  }
  if (prim_inf) {
    status = approximate ? Status::primal_infeasible_inaccurate : Status::primal_infeasible;
    return true;
  }
  if (dual_inf) {
    status = approximate ? Status::dual_infeasible_inaccurate : Status::dual_infeasible;
    return true;
  }
  return false;
}

double Solver::rho_estimate() const {
  const double prim_norm = std::max(norm_inf(z_), norm_inf(Ax_));
  const double dual_norm = std::max({norm_inf(q_), norm_inf(Aty_), norm_inf(Px_)});
  const double prim = prim_res_scaled_ / (prim_norm + kDivisionTol);
  const double dual = dual_res_scaled_ / (dual_norm + kDivisionTol);
  if (!(dual > 0.0)) return prim > 0.0 ? settings_.rho_max : rho_;
  const double est = rho_ * std::sqrt(prim / dual);
  return std::clamp(est, settings_.rho_min, settings_.rho_max);
}

}  // namespace pinnpc::qp
