#include "qp/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "common/error.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDivisionTol = 1.0 / kInfinity;

[[noreturn]] void bad_data(const std::string& field, const std::string& expected, const std::string& got) {
  throw InputError("qp setup", field, "expected " + expected + ", got " + got);
}

std::string dims(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "×" + std::to_string(c); }

bool same_pattern(const SparseMatrix& M, const std::vector<int>& p, const std::vector<int>& i) {
  if (!M.isCompressed() || static_cast<std::size_t>(M.outerSize() + 1) != p.size() ||
      static_cast<std::size_t>(M.nonZeros()) != i.size())
    return false;
  return std::memcmp(M.outerIndexPtr(), p.data(), p.size() * sizeof(int)) == 0 &&
         (i.empty() || std::memcmp(M.innerIndexPtr(), i.data(), i.size() * sizeof(int)) == 0);
}

bool has_solution(Status s) {
  return s != Status::primal_infeasible && s != Status::primal_infeasible_inaccurate &&
         s != Status::dual_infeasible && s != Status::dual_infeasible_inaccurate &&
         s != Status::non_convex;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// setup

void Solver::setup(const SparseMatrix& P_in, const Eigen::VectorXd& q, const SparseMatrix& A_in,
                   const Eigen::VectorXd& l, const Eigen::VectorXd& u, const Settings& settings) {
  const auto t0 = Clock::now();
  // As OSQP's osqp_setup: validate the data and settings, store the data, scale it, form and
  // factor the KKT matrix, allocate the iterates.
  settings.validate();
  set_up_ = false;
  validate_data(P_in, q, A_in, l, u);
  SparseMatrix P = P_in, A = A_in;
  P.makeCompressed();
  A.makeCompressed();
  if (!all_finite(P.valuePtr(), P.nonZeros())) bad_data("P", "finite values", "NaN or inf");
  if (!all_finite(A.valuePtr(), A.nonZeros())) bad_data("A", "finite values", "NaN or inf");

  settings_ = settings;
  n_ = static_cast<int>(P.rows());
  m_ = static_cast<int>(A.rows());
  store_data(P, q, A, l, u);
  scale_data();
  form_kkt();
  init_rho_and_factor();
  allocate_iterates();
  result_.setup_ms = ms_since(t0);
}

void Solver::validate_data(const SparseMatrix& P_in, const Eigen::VectorXd& q, const SparseMatrix& A_in,
                           const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  const Eigen::Index n = P_in.rows();
  if (n < 1 || P_in.cols() != n) bad_data("P", "a square matrix with n ≥ 1", dims(P_in.rows(), P_in.cols()));
  if (q.size() != n) bad_data("q", "size " + std::to_string(n), std::to_string(q.size()));
  if (A_in.cols() != n) bad_data("A", std::to_string(n) + " columns", dims(A_in.rows(), A_in.cols()));
  const Eigen::Index m = A_in.rows();
  if (l.size() != m) bad_data("l", "size " + std::to_string(m), std::to_string(l.size()));
  if (u.size() != m) bad_data("u", "size " + std::to_string(m), std::to_string(u.size()));
  if (!all_finite(q.data(), n)) bad_data("q", "finite values", "NaN or inf");
  for (Eigen::Index i = 0; i < m; ++i)
    if (std::isnan(l[i]) || std::isnan(u[i]) || l[i] > u[i])
      bad_data("l, u", "l[i] ≤ u[i]", "l[" + std::to_string(i) + "] = " + std::to_string(l[i]) +
                                          ", u[" + std::to_string(i) + "] = " + std::to_string(u[i]));
}

// The unscaled data: P's upper triangle (and the maps from the given entries to it), A, q, l, u.
void Solver::store_data(const SparseMatrix& P, const Eigen::VectorXd& q, const SparseMatrix& A,
                        const Eigen::VectorXd& l, const Eigen::VectorXd& u) {
  const Eigen::Index n = n_, m = m_;
  // Upper-triangle pattern of P: the given upper entries and the mirrors of given lower ones.
  P_in_p_.assign(P.outerIndexPtr(), P.outerIndexPtr() + n + 1);
  P_in_i_.assign(P.innerIndexPtr(), P.innerIndexPtr() + P.nonZeros());
  std::vector<std::vector<int>> cols(n);
  for (int j = 0; j < n_; ++j)
    for (int p = P_in_p_[j]; p < P_in_p_[j + 1]; ++p) {
      const int i = P_in_i_[p];
      if (i <= j) cols[j].push_back(i);
      else cols[i].push_back(j);
    }
  P0_.p.assign(n + 1, 0);
  P0_.i.clear();
  for (int j = 0; j < n_; ++j) {
    auto& c = cols[j];
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
    P0_.i.insert(P0_.i.end(), c.begin(), c.end());
    P0_.p[j + 1] = static_cast<int>(P0_.i.size());
  }
  P0_.x.assign(P0_.i.size(), 0.0);
  auto find_upper = [&](int i, int j) {
    const auto b = P0_.i.begin() + P0_.p[j], e = P0_.i.begin() + P0_.p[j + 1];
    return static_cast<int>(std::lower_bound(b, e, i) - P0_.i.begin());
  };
  P_in_to_upper_.assign(P_in_i_.size(), -1);
  P_in_mirror_.assign(P_in_i_.size(), -1);
  for (int j = 0; j < n_; ++j)
    for (int p = P_in_p_[j]; p < P_in_p_[j + 1]; ++p) {
      const int i = P_in_i_[p];
      if (i <= j) P_in_to_upper_[p] = find_upper(i, j);
      else P_in_mirror_[p] = find_upper(j, i);
    }
  UpdateStatus st = UpdateStatus::ok;
  load_P_values(P, st);

  A_in_p_.assign(A.outerIndexPtr(), A.outerIndexPtr() + n + 1);
  A_in_i_.assign(A.innerIndexPtr(), A.innerIndexPtr() + A.nonZeros());
  A0_.p = A_in_p_;
  A0_.i = A_in_i_;
  A0_.x.assign(A.valuePtr(), A.valuePtr() + A.nonZeros());

  q0_ = q;
  l0_.resize(m);
  u0_.resize(m);
  clamp_infinity(l, l0_);
  clamp_infinity(u, u0_);
}

void Solver::allocate_iterates() {
  const Eigen::Index n = n_, m = m_;
  const int nk = n_ + m_;
  x_.setZero(n);
  x_prev_.setZero(n);
  z_.setZero(m);
  z_prev_.setZero(m);
  y_.setZero(m);
  xz_tilde_.setZero(nk);
  delta_x_.setZero(n);
  delta_y_.setZero(m);
  Ax_.setZero(m);
  Px_.setZero(n);
  Aty_.setZero(n);
  tmp_n_.setZero(n);
  tmp_m_.setZero(m);
  Adelta_x_.setZero(m);
  Pdelta_x_.setZero(n);
  Atdelta_y_.setZero(n);
  active_.assign(m, 0);
  pol_rhs_.setZero(nk);
  pol_sol_.setZero(nk);
  pol_res_.setZero(nk);
  pol_x_.setZero(n);
  pol_y_.setZero(m);
  pol_z_.setZero(m);

  result_ = Result{};
  result_.x.setZero(n);
  result_.y.setZero(m);
  result_.z.setZero(m);
  result_.prim_inf_cert.setConstant(m, kNaN);
  result_.dual_inf_cert.setConstant(n, kNaN);
  result_.rho = rho_;
  update_ms_ = 0.0;
  factorizations_ = 0;  // setup's own factorization is not counted
  set_up_ = true;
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

// ---------------------------------------------------------------------------------------------
// updates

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

// ---------------------------------------------------------------------------------------------
// residuals and termination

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

// ---------------------------------------------------------------------------------------------
// solve

const Result& Solver::solve() {
  Result& r = result_;
  if (set_up_ && kkt_dirty_) {
    // The factorization the data updates since the last solve() need (one for all of them).
    const auto tf = Clock::now();
    refactor();
    update_ms_ += ms_since(tf);
  }
  const auto t0 = Clock::now();
  r.update_ms = update_ms_;
  update_ms_ = 0.0;
  r.rho_updates = 0;
  r.polished = false;
  r.polish_ms = 0.0;
  r.iterations = 0;
  r.status = Status::unsolved;
  if (!set_up_) return r;
  if (!kkt_ok_) {
    r.status = Status::non_convex;
    store_result();
    r.solve_ms = ms_since(t0);
    return r;
  }
  if (!settings_.warm_start) cold_start();

  const int n = n_, m = m_;
  const double alpha = settings_.alpha, sigma = settings_.sigma;
  const int check_every = settings_.check_termination;
  const int check_from = settings_.check_termination_from;
  const int adapt_every = settings_.adaptive_rho_interval;
  const double time_limit_ms = settings_.time_limit * 1e3;
  bool residuals_current = false;
  bool time_out = false;
  int iter = 0;
  for (iter = 1; iter <= settings_.max_iter; ++iter) {
    x_.swap(x_prev_);
    z_.swap(z_prev_);
    double* b = xz_tilde_.data();
    const double* xp = x_prev_.data();
    const double* zp = z_prev_.data();
    const double* q = q_.data();
    double* y = y_.data();
    const double* rinv = rho_inv_vec_.data();
    const double* rv = rho_vec_.data();
    for (int j = 0; j < n; ++j) b[j] = sigma * xp[j] - q[j];
    for (int i = 0; i < m; ++i) b[n + i] = zp[i] - rinv[i] * y[i];
    ldl_.solve(b);
    double* x = x_.data();
    double* dx = delta_x_.data();
    for (int j = 0; j < n; ++j) {
      x[j] = alpha * b[j] + (1.0 - alpha) * xp[j];
      dx[j] = x[j] - xp[j];
    }
    double* z = z_.data();
    double* dy = delta_y_.data();
    const double* lo = l_.data();
    const double* up = u_.data();
    for (int i = 0; i < m; ++i) {
      const double z_tilde = zp[i] + rinv[i] * (b[n + i] - y[i]);
      const double z_relax = alpha * z_tilde + (1.0 - alpha) * zp[i];
      const double zi = std::min(std::max(z_relax + rinv[i] * y[i], lo[i]), up[i]);
      const double d = rv[i] * (z_relax - zi);
      dy[i] = d;
      y[i] += d;
      z[i] = zi;
    }
    residuals_current = false;
    if (time_limit_ms > 0.0 && ms_since(t0) >= time_limit_ms) {
      time_out = true;
      break;
    }
    const bool can_check = check_every > 0 && iter % check_every == 0 && iter >= check_from;
    const bool can_adapt = settings_.adaptive_rho && iter % adapt_every == 0;
    if (can_check || can_adapt) {
      compute_residuals();
      residuals_current = true;
    }
    if (can_check && check_termination(false)) break;
    if (can_adapt) {
      const double rho_new = rho_estimate();
      if (rho_new > rho_ * settings_.adaptive_rho_tolerance || rho_new < rho_ / settings_.adaptive_rho_tolerance) {
        update_rho(rho_new);
        ++r.rho_updates;
        if (!kkt_ok_) {
          r.status = Status::non_convex;
          break;
        }
      }
    }
  }
  r.iterations = std::min(iter, settings_.max_iter);
  if (r.status == Status::unsolved) {
    if (!residuals_current) compute_residuals();
    if (!time_out) check_termination(false);
    if (r.status == Status::unsolved && !check_termination(true))
      r.status = time_out ? Status::time_limit : Status::max_iterations;
  }
  r.solve_ms = ms_since(t0);
  r.prim_res = prim_res_;
  r.dual_res = dual_res_;
  r.objective = obj_;
  r.duality_gap = gap_;
  if (settings_.polish && r.status == Status::solved) {
    const auto tp = Clock::now();
    polish();
    r.polish_ms = ms_since(tp);
  }
  store_result();
  return r;
}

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

void Solver::store_result() {
  Result& r = result_;
  r.rho = rho_;
  r.factorizations = factorizations_;  // the data updates' and the ρ updates' of this solve()
  factorizations_ = 0;
  if (has_solution(r.status)) {
    r.x = D_.cwiseProduct(x_);
    r.y = cinv_ * E_.cwiseProduct(y_);
    r.z = Einv_.cwiseProduct(z_);
    r.prim_inf_cert.setConstant(kNaN);
    r.dual_inf_cert.setConstant(kNaN);
    return;
  }
  r.x.setConstant(kNaN);
  r.y.setConstant(kNaN);
  r.z.setConstant(kNaN);
  r.prim_inf_cert.setConstant(kNaN);
  r.dual_inf_cert.setConstant(kNaN);
  if (r.status == Status::primal_infeasible || r.status == Status::primal_infeasible_inaccurate) {
    // Assigned in place: a conditional expression of the two would build a VectorXd temporary.
    if (settings_.scaled_termination) r.prim_inf_cert = delta_y_;
    else r.prim_inf_cert = E_.cwiseProduct(delta_y_);
    const double nrm = norm_inf(r.prim_inf_cert);
    if (nrm > 0.0) r.prim_inf_cert /= nrm;
    r.objective = kInfinity;
  } else if (r.status == Status::dual_infeasible || r.status == Status::dual_infeasible_inaccurate) {
    if (settings_.scaled_termination) r.dual_inf_cert = delta_x_;
    else r.dual_inf_cert = D_.cwiseProduct(delta_x_);
    const double nrm = norm_inf(r.dual_inf_cert);
    if (nrm > 0.0) r.dual_inf_cert /= nrm;
    r.objective = -kInfinity;
  } else {
    r.objective = kNaN;
  }
  // The next solve cannot start from these iterates.
  cold_start();
}

}  // namespace pinnpc::qp
