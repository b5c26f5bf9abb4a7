// The Solver's setup, solve loop and result (OSQP's osqp_api.c); the contract is solver.hpp's.
// setup() validates and stores the data, scales it (scaling.cpp), forms and factors the KKT
// matrix (kkt.cpp) and allocates the iterates. solve() first factors the KKT values that data
// updates (updates.cpp) changed, then runs the ADMM iterations with, at their intervals, the
// termination checks (termination.cpp) and the ρ adaptation (estimate in termination.cpp,
// refactorization in kkt.cpp), polishes (polish.cpp) and stores the unscaled result.
#include "qp/solver.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "qp/solver_internal.hpp"

namespace pinnpc::qp {

using namespace internal;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void bad_data(const std::string& field, const std::string& expected, const std::string& got) {
  throw InputError("qp setup", field, "expected " + expected + ", got " + got);
}

std::string dims(Eigen::Index r, Eigen::Index c) { return std::to_string(r) + "×" + std::to_string(c); }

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

  const double time_limit_ms = settings_.time_limit * 1e3;
  bool residuals_current = false;
  bool time_out = false;
  int iter = 0;
  for (iter = 1; iter <= settings_.max_iter; ++iter) {
    admm_iteration();
    residuals_current = false;
    if (time_limit_ms > 0.0 && ms_since(t0) >= time_limit_ms) {
      time_out = true;
      break;
    }
    if (check_and_adapt(iter, residuals_current)) break;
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

// One ADMM iteration (OSQP's Algorithm 1): the KKT solve for (x̃, ν) with the right-hand side
// [σx − q; z − ρ⁻¹y] of the previous iterates, then x = αx̃ + (1 − α)x_prev,
// z̃ = z_prev + ρ⁻¹(ν − y), z = Π_[l,u](αz̃ + (1 − α)z_prev + ρ⁻¹y) and
// y += ρ(αz̃ + (1 − α)z_prev − z); δx = x − x_prev and δy (the change of y) on the way, for the
// infeasibility tests. x_prev_ and z_prev_ hold the previous iterates afterwards.
void Solver::admm_iteration() {
  const int n = n_, m = m_;
  const double alpha = settings_.alpha, sigma = settings_.sigma;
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
}

// What follows ADMM iteration `iter`, each step at its interval: the residuals (when either
// next step needs them; then `residuals_current` is set), the termination check
// (settings.check_termination, from check_termination_from) and the ρ adaptation
// (settings.adaptive_rho_interval; ρ is refactored only if it changes by more than
// adaptive_rho_tolerance). Returns true if the solve ends here, with result_.status set: solved
// or infeasible, or non_convex after a refactorization of the wrong inertia.
bool Solver::check_and_adapt(int iter, bool& residuals_current) {
  const int check_every = settings_.check_termination;
  const bool can_check = check_every > 0 && iter % check_every == 0 && iter >= settings_.check_termination_from;
  const bool can_adapt = settings_.adaptive_rho && iter % settings_.adaptive_rho_interval == 0;
  if (can_check || can_adapt) {
    compute_residuals();
    residuals_current = true;
  }
  if (can_check && check_termination(false)) return true;
  if (can_adapt) {
    const double rho_new = rho_estimate();
    if (rho_new > rho_ * settings_.adaptive_rho_tolerance || rho_new < rho_ / settings_.adaptive_rho_tolerance) {
      update_rho(rho_new);
      ++result_.rho_updates;
      if (!kkt_ok_) {
        result_.status = Status::non_convex;
        return true;
      }
    }
  }
  return false;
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
