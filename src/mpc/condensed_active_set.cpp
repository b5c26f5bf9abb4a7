// The condensed QP's dual active-set solve (MpcSettings::condensed_active_set_iterations > 0;
// docs/mpc.md "The dual active-set solve"): Goldfarb and Idnani's method (Math. Programming 27,
// 1983) on the equilibrated problem  min ½ x̂ᵀ Ĥ x̂ + ĝᵀ x̂  s.t.  l̂ ≤ Ĉ x̂ ≤ û.
//
// Each two-sided row r is two one-sided constraints nᵀ x̂ ≥ b: the lower side (n = ĉ_r, b = l̂_r)
// and the upper side (n = −ĉ_r, b = −û_r). The method starts at the unconstrained minimum
// x̂ = −Ĥ⁻¹ ĝ and adds the most violated constraint at a time, keeping the iterate optimal for
// the active set (dual feasible) and dropping a constraint whose multiplier would turn negative.
// It holds J = L⁻ᵀ Q and the upper triangular R with Jᵀ N_A = [R; 0] (L Lᵀ = Ĥ, N_A the active
// normals): a constraint is added with Givens rotations of J's columns q … n − 1 and dropped with
// rotations of R's rows and J's columns, O(n²) each; no factorization after the first. The
// solution is exact to rounding: no tolerance but the violation's. Warm start: the last solve's
// active constraints (by sparse row, mpc.hpp's layout) are put into the factorization first and
// the most negative multiplier dropped until the start is dual feasible.
//
// Ends with x_, z_ = Π(Ĉ x̂) and y_ = λ_upper − λ_lower (the scaled duals of the ADMM's
// convention), or false: Ĥ not positive definite, the QP infeasible (a violated constraint no
// step can reach), `max_iter` additions and drops spent — the caller then solves with ADMM and
// the interior point — or the time limit (time_out_ set; the caller ends the solve).
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "mpc/condensed_qp.hpp"
#include "qp/settings.hpp"

namespace pinnpc::mpc {

namespace {

// A constraint counts as violated below −(kViolationAbs + kViolationRel |b|) (scaled units).
constexpr double kViolationAbs = 1e-10, kViolationRel = 1e-9;
// A new normal whose part outside the active span is below this share of its norm (squared)
// is linearly dependent on the active normals.
constexpr double kDependent = 1e-14;

// (a, b) ← (c a + s b, −s a + c b) for two columns of equal length.
template <class A, class B>
void givens(A&& a, B&& b, double c, double s) noexcept {
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double ai = a[i], bi = b[i];
    a[i] = c * ai + s * bi;
    b[i] = -s * ai + c * bi;
  }
}

}  // namespace

double CondensedQp::as_normal_dot(int con, const VecX& v) const noexcept {
  const Row& row = rows_s_[con >> 1];
  double s = 0.0;
  for (int e = 0; e < row.nnz; ++e) s += row.val[e] * v[row.col[e]];
  return (con & 1) ? -s : s;
}

double CondensedQp::as_bound(int con) const noexcept { return (con & 1) ? -us_[con >> 1] : ls_[con >> 1]; }

bool CondensedQp::as_project(int con) noexcept {
  const int n = nv_, q = as_q_;
  const Row& row = rows_s_[con >> 1];
  const double sign = (con & 1) ? -1.0 : 1.0;
  auto J = J_.topLeftCorner(n, n);
  as_d_.head(n).setZero();
  for (int e = 0; e < row.nnz; ++e) as_d_.head(n).noalias() += (sign * row.val[e]) * J.row(row.col[e]).transpose();
  return as_d_.segment(q, n - q).squaredNorm() > kDependent * as_d_.head(n).squaredNorm();
}

void CondensedQp::as_direction(int con) noexcept {
  // d = Jᵀ n, z = J₂ d₂ (the primal step per unit multiplier), r = R⁻¹ d₁ (the active
  // multipliers' change).
  const int n = nv_, q = as_q_;
  as_project(con);
  auto J = J_.topLeftCorner(n, n);
  as_z_.head(n).noalias() = J.rightCols(n - q) * as_d_.segment(q, n - q);
  as_r_.head(q) = as_d_.head(q);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(as_r_.head(q));
}

void CondensedQp::as_add(int con) noexcept {
  // Zero d_{q+1 … n−1} by rotations of J's columns (i − 1, i); R's new column is d_{0 … q}.
  const int n = nv_, q = as_q_;
  auto J = J_.topLeftCorner(n, n);
  for (int i = n - 1; i > q; --i) {
    const double a = as_d_[i - 1], b = as_d_[i];
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    givens(J.col(i - 1), J.col(i), a / h, b / h);
    as_d_[i - 1] = h;
    as_d_[i] = 0.0;
  }
  R_.col(q).head(q + 1) = as_d_.head(q + 1);
  as_act_[q] = con;
  as_q_ = q + 1;
}

void CondensedQp::as_drop(int k) noexcept {
  // Remove column k of R (and its multiplier); rotations of rows (j, j + 1) restore R's upper
  // triangle, the same rotations of J's columns keep Jᵀ N_A = [R; 0].
  const int n = nv_, q = as_q_;
  auto J = J_.topLeftCorner(n, n);
  for (int j = k; j + 1 < q; ++j) {
    R_.col(j).head(q) = R_.col(j + 1).head(q);
    as_u_[j] = as_u_[j + 1];
    as_act_[j] = as_act_[j + 1];
  }
  for (int j = k; j + 1 < q; ++j) {
    const double a = R_(j, j), b = R_(j + 1, j);
    if (b != 0.0) {
      const double h = std::hypot(a, b);
      const double c = a / h, s = b / h;
      for (int col = j; col + 1 < q; ++col) {
        const double x = R_(j, col), y = R_(j + 1, col);
        R_(j, col) = c * x + s * y;
        R_(j + 1, col) = -s * x + c * y;
      }
      R_(j + 1, j) = 0.0;
      givens(J.col(j), J.col(j + 1), c, s);
    }
  }
  as_q_ = q - 1;
}

void CondensedQp::as_solve_active() noexcept {
  // With x = J w: w₁ = R⁻ᵀ b_A, w₂ = −(Jᵀ ĝ)₂ (the minimum on the active constraints' plane), and
  // Jᵀ (Ĥ x + ĝ) = [R u; 0] gives u = R⁻¹ (w₁ + (Jᵀ ĝ)₁).
  const int n = nv_, q = as_q_;
  auto J = J_.topLeftCorner(n, n);
  as_d_.head(n).noalias() = J.transpose() * gs_.head(n);
  for (int j = 0; j < q; ++j) as_z_[j] = as_bound(as_act_[j]);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(as_z_.head(q));
  x_.head(n).noalias() = J.rightCols(n - q) * as_d_.segment(q, n - q);
  x_.head(n) = -x_.head(n);
  if (q > 0) x_.head(n).noalias() += J.leftCols(q) * as_z_.head(q);
  as_u_.head(q) = as_z_.head(q) + as_d_.head(q);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(as_u_.head(q));
}

void CondensedQp::as_warm_start() noexcept {
  // The last solve's active constraints (by their sparse rows) that this QP has, added to the
  // factorization; then the plane's minimum, dropping the most negative multiplier until all are
  // ≥ 0 (the dual-feasible start the method needs).
  if (as_prev_count_ == 0) return;
  std::fill(slot_row_.begin(), slot_row_.end(), -1);
  for (int r = 0; r < m_; ++r) slot_row_[rows_[r].slot] = r;
  for (int i = 0; i < as_prev_count_ && as_q_ < nv_; ++i) {
    const int slot = as_prev_[i] >> 1, side = as_prev_[i] & 1;
    const int r = slot_row_[slot];
    if (r < 0) continue;
    const int con = 2 * r + side;
    if (side ? !(us_[r] < qp::kInfinity) : !(ls_[r] > -qp::kInfinity)) continue;
    if (as_project(con)) as_add(con);
  }
  if (as_q_ > 0) result_.active_set_warm = 1;
  for (;;) {
    as_solve_active();
    int k = -1;
    double most = 0.0;
    for (int j = 0; j < as_q_; ++j)
      if (as_u_[j] < most) {
        most = as_u_[j];
        k = j;
      }
    if (k < 0) return;
    as_drop(k);
  }
}

void CondensedQp::as_remember() noexcept {
  // This solve's active constraints by sparse row and side, for the next solve's warm start. In
  // place, not one step on: on the logged 140 kg cmpc trot the shifted guess needed 79 additions
  // and drops per QP, the unshifted one 39 (cold: 145) — docs/mpc.md.
  as_prev_count_ = 0;
  for (int j = 0; j < as_q_; ++j) {
    const int con = as_act_[j];
    as_prev_[as_prev_count_++] = 2 * rows_[con >> 1].slot + (con & 1);
  }
}

int CondensedQp::as_most_violated() const noexcept {
  int p = -1;
  double worst = 0.0;
  for (int r = 0; r < m_; ++r) {
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    if (ls_[r] > -qp::kInfinity) {
      const double s = cx - ls_[r];
      if (s < -(kViolationAbs + kViolationRel * std::abs(ls_[r])) && s < worst) {
        worst = s;
        p = 2 * r;
      }
    }
    if (us_[r] < qp::kInfinity) {
      const double s = us_[r] - cx;
      if (s < -(kViolationAbs + kViolationRel * std::abs(us_[r])) && s < worst) {
        worst = s;
        p = 2 * r + 1;
      }
    }
  }
  return p;
}

bool CondensedQp::as_satisfy(int p, int& steps, int max_iter) noexcept {
  // Steps towards p: partial (an active multiplier reaches zero: drop it, go on) or full (p
  // satisfied: add it).
  const int n = nv_;
  double u_p = 0.0;
  for (;;) {
    if (++steps > max_iter || out_of_time()) return false;
    as_direction(p);
    const int q = as_q_;
    double t1 = qp::kInfinity;
    int k = -1;
    for (int j = 0; j < q; ++j)
      if (as_r_[j] > 0.0 && as_u_[j] / as_r_[j] < t1) {
        t1 = as_u_[j] / as_r_[j];
        k = j;
      }
    const double zn = as_d_.segment(q, n - q).squaredNorm();
    const bool independent = zn > kDependent * as_d_.head(n).squaredNorm();
    const double s_p = as_normal_dot(p, x_) - as_bound(p);
    const double t2 = independent ? -s_p / zn : qp::kInfinity;
    if (k < 0 && !independent) return false;  // infeasible: nothing reaches p
    const double t = std::min(t1, t2);
    if (independent) x_.head(n) += t * as_z_.head(n);
    for (int j = 0; j < q; ++j) as_u_[j] -= t * as_r_[j];
    u_p += t;
    ++result_.active_set_iterations;
    if (independent && t2 <= t1) {
      as_add(p);
      as_u_[as_q_ - 1] = u_p;
      return true;
    }
    as_drop(k);
  }
}

bool CondensedQp::active_set(int max_iter) noexcept {
  const int n = nv_, m = m_;
  as_q_ = 0;
  if (n == 0) {
    as_prev_count_ = 0;
    return false;
  }
  // L Lᵀ = Ĥ (in K_), J = L⁻ᵀ, x̂ = −J Jᵀ ĝ.
  auto K = K_.topLeftCorner(n, n);
  K = Hs_.topLeftCorner(n, n);
  {
    Eigen::Ref<Eigen::MatrixXd> ref(K);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
    ++result_.factorizations;
    if (llt.info() != Eigen::Success) {
      as_prev_count_ = 0;
      return false;
    }
  }
  // J = L⁻ᵀ is upper triangular: column i solves L_iᵀ j = e_i with L_i the leading (i + 1) block
  // (vector solves: Eigen's matrix-RHS solve allocates its blocking workspace).
  auto J = J_.topLeftCorner(n, n);
  J.setZero();
  for (int i = 0; i < n; ++i) {
    J(i, i) = 1.0;
    K.topLeftCorner(i + 1, i + 1).triangularView<Eigen::Lower>().adjoint().solveInPlace(J.col(i).head(i + 1));
  }
  as_d_.head(n).noalias() = J.transpose() * gs_.head(n);
  x_.head(n).noalias() = J * as_d_.head(n);
  x_.head(n) = -x_.head(n);
  as_warm_start();

  int steps = 0;
  for (int p = as_most_violated(); p >= 0; p = as_most_violated())
    if (!as_satisfy(p, steps, max_iter)) {
      as_prev_count_ = 0;
      return false;
    }
  as_remember();
  // Duals and z in the ADMM's convention.
  y_.head(m).setZero();
  for (int j = 0; j < as_q_; ++j) {
    const int con = as_act_[j];
    y_[con >> 1] += (con & 1) ? as_u_[j] : -as_u_[j];
  }
  for (int r = 0; r < m; ++r) {
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    z_[r] = std::clamp(cx, ls_[r], us_[r]);
  }
  return true;
}

}  // namespace pinnpc::mpc
