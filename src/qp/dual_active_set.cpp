// The dual active-set solve (dual_active_set.hpp): Goldfarb–Idnani with Givens updates of
// J = L⁻ᵀ Q and R, a warm start from the last solve's active constraints by key.
#include "qp/dual_active_set.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <Eigen/Cholesky>

#include "qp/settings.hpp"

namespace pinnpc::qp {

namespace {

// A constraint counts as violated below −(kViolationAbs + kViolationRel |b|).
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

void DualActiveSet::setup(int n_max, int key_max) {
  K_.setZero(n_max, n_max);
  J_.setZero(n_max, n_max);
  R_.setZero(n_max, n_max);
  for (VecX* v : {&x_, &d_, &z_, &r_, &mult_}) v->setZero(n_max);
  act_.assign(n_max, 0);
  prev_.assign(n_max, 0);
  key_row_.assign(key_max, -1);
  prev_count_ = 0;
}

bool DualActiveSet::out_of_time() const noexcept {
  return time_limit_s_ > 0.0 &&
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count() >= time_limit_s_;
}

double DualActiveSet::normal_dot(int con, const VecX& v) const noexcept {
  const ShortRow& row = (*rows_)[con >> 1];
  double s = 0.0;
  for (int e = 0; e < row.nnz; ++e) s += row.val[e] * v[row.col[e]];
  return (con & 1) ? -s : s;
}

double DualActiveSet::bound(int con) const noexcept { return (con & 1) ? -(*u_)[con >> 1] : (*l_)[con >> 1]; }

bool DualActiveSet::project(int con) noexcept {
  const int n = n_, q = q_;
  const ShortRow& row = (*rows_)[con >> 1];
  const double sign = (con & 1) ? -1.0 : 1.0;
  auto J = J_.topLeftCorner(n, n);
  d_.head(n).setZero();
  for (int e = 0; e < row.nnz; ++e) d_.head(n).noalias() += (sign * row.val[e]) * J.row(row.col[e]).transpose();
  return d_.segment(q, n - q).squaredNorm() > kDependent * d_.head(n).squaredNorm();
}

void DualActiveSet::direction(int con) noexcept {
  // d = Jᵀ n, z = J₂ d₂ (the primal step per unit multiplier), r = R⁻¹ d₁ (the active
  // multipliers' change).
  const int n = n_, q = q_;
  project(con);
  auto J = J_.topLeftCorner(n, n);
  z_.head(n).noalias() = J.rightCols(n - q) * d_.segment(q, n - q);
  r_.head(q) = d_.head(q);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(r_.head(q));
}

void DualActiveSet::add(int con) noexcept {
  // Zero d_{q+1 … n−1} by rotations of J's columns (i − 1, i); R's new column is d_{0 … q}.
  const int n = n_, q = q_;
  auto J = J_.topLeftCorner(n, n);
  for (int i = n - 1; i > q; --i) {
    const double a = d_[i - 1], b = d_[i];
    if (b == 0.0) continue;
    const double h = std::hypot(a, b);
    givens(J.col(i - 1), J.col(i), a / h, b / h);
    d_[i - 1] = h;
    d_[i] = 0.0;
  }
  R_.col(q).head(q + 1) = d_.head(q + 1);
  act_[q] = con;
  q_ = q + 1;
}

void DualActiveSet::drop(int k) noexcept {
  // Remove column k of R (and its multiplier); rotations of rows (j, j + 1) restore R's upper
  // triangle, the same rotations of J's columns keep Jᵀ N_A = [R; 0].
  const int q = q_;
  auto J = J_.topLeftCorner(n_, n_);
  for (int j = k; j + 1 < q; ++j) {
    R_.col(j).head(q) = R_.col(j + 1).head(q);
    mult_[j] = mult_[j + 1];
    act_[j] = act_[j + 1];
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
  q_ = q - 1;
}

void DualActiveSet::solve_active() noexcept {
  // With x = J w: w₁ = R⁻ᵀ b_A, w₂ = −(Jᵀ g)₂ (the minimum on the active constraints' plane), and
  // Jᵀ (H x + g) = [R u; 0] gives u = R⁻¹ (w₁ + (Jᵀ g)₁).
  const int n = n_, q = q_;
  auto J = J_.topLeftCorner(n, n);
  d_.head(n).noalias() = J.transpose() * g_->head(n);
  for (int j = 0; j < q; ++j) z_[j] = bound(act_[j]);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().transpose().solveInPlace(z_.head(q));
  x_.head(n).noalias() = J.rightCols(n - q) * d_.segment(q, n - q);
  x_.head(n) = -x_.head(n);
  if (q > 0) x_.head(n).noalias() += J.leftCols(q) * z_.head(q);
  mult_.head(q) = z_.head(q) + d_.head(q);
  R_.topLeftCorner(q, q).triangularView<Eigen::Upper>().solveInPlace(mult_.head(q));
}

void DualActiveSet::warm_start() noexcept {
  // The last solve's active constraints (by their keys) that this problem has, added to the
  // factorization; then the plane's minimum, dropping the most negative multiplier until all are
  // ≥ 0 (the dual-feasible start the method needs).
  if (prev_count_ == 0) return;
  const std::vector<ShortRow>& rows = *rows_;
  std::fill(key_row_.begin(), key_row_.end(), -1);
  for (int r = 0; r < m_; ++r) {
    assert(rows[r].key >= 0 && rows[r].key < static_cast<int>(key_row_.size()));
    key_row_[rows[r].key] = r;
  }
  for (int i = 0; i < prev_count_ && q_ < n_; ++i) {
    const int key = prev_[i] >> 1, side = prev_[i] & 1;
    const int r = key_row_[key];
    if (r < 0) continue;
    const int con = 2 * r + side;
    if (side ? !((*u_)[r] < kInfinity) : !((*l_)[r] > -kInfinity)) continue;
    if (project(con)) add(con);
  }
  if (q_ > 0) warm_ = true;
  for (;;) {
    solve_active();
    int k = -1;
    double most = 0.0;
    for (int j = 0; j < q_; ++j)
      if (mult_[j] < most) {
        most = mult_[j];
        k = j;
      }
    if (k < 0) return;
    drop(k);
  }
}

void DualActiveSet::remember() noexcept {
  // This solve's active constraints by key and side, for the next solve's warm start. In place,
  // not one step on: on the logged 140 kg cmpc trot the shifted guess needed 79 additions and
  // drops per QP, the unshifted one 39 (cold: 145) — docs/mpc.md.
  prev_count_ = 0;
  for (int j = 0; j < q_; ++j) {
    const int con = act_[j];
    prev_[prev_count_++] = 2 * (*rows_)[con >> 1].key + (con & 1);
  }
}

int DualActiveSet::most_violated() const noexcept {
  const std::vector<ShortRow>& rows = *rows_;
  const VecX& l = *l_;
  const VecX& u = *u_;
  int p = -1;
  double worst = 0.0;
  for (int r = 0; r < m_; ++r) {
    const ShortRow& row = rows[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    if (l[r] > -kInfinity) {
      const double s = cx - l[r];
      if (s < -(kViolationAbs + kViolationRel * std::abs(l[r])) && s < worst) {
        worst = s;
        p = 2 * r;
      }
    }
    if (u[r] < kInfinity) {
      const double s = u[r] - cx;
      if (s < -(kViolationAbs + kViolationRel * std::abs(u[r])) && s < worst) {
        worst = s;
        p = 2 * r + 1;
      }
    }
  }
  return p;
}

bool DualActiveSet::satisfy(int p, int& steps, int max_iter, ActiveSetStatus& why) noexcept {
  // Steps towards p: partial (an active multiplier reaches zero: drop it, go on) or full (p
  // satisfied: add it).
  const int n = n_;
  double u_p = 0.0;
  for (;;) {
    if (++steps > max_iter) {
      why = ActiveSetStatus::iteration_limit;
      return false;
    }
    if (out_of_time()) {
      why = ActiveSetStatus::time_limit;
      return false;
    }
    direction(p);
    const int q = q_;
    double t1 = kInfinity;
    int k = -1;
    for (int j = 0; j < q; ++j)
      if (r_[j] > 0.0 && mult_[j] / r_[j] < t1) {
        t1 = mult_[j] / r_[j];
        k = j;
      }
    const double zn = d_.segment(q, n - q).squaredNorm();
    const bool independent = zn > kDependent * d_.head(n).squaredNorm();
    const double s_p = normal_dot(p, x_) - bound(p);
    const double t2 = independent ? -s_p / zn : kInfinity;
    if (k < 0 && !independent) {  // infeasible: nothing reaches p
      why = ActiveSetStatus::infeasible;
      return false;
    }
    const double t = std::min(t1, t2);
    if (independent) x_.head(n) += t * z_.head(n);
    for (int j = 0; j < q; ++j) mult_[j] -= t * r_[j];
    u_p += t;
    ++iterations_;
    if (independent && t2 <= t1) {
      add(p);
      mult_[q_ - 1] = u_p;
      return true;
    }
    drop(k);
  }
}

ActiveSetStatus DualActiveSet::solve(int n, int m, const Eigen::MatrixXd& H, const VecX& g,
                                     const std::vector<ShortRow>& rows, const VecX& l, const VecX& u, int max_iter,
                                     double time_limit_s, std::chrono::steady_clock::time_point start) noexcept {
  assert(n >= 0 && n <= K_.rows() && m >= 0 && m <= static_cast<int>(rows.size()) && m <= l.size() && m <= u.size());
  n_ = n;
  m_ = m;
  g_ = &g;
  rows_ = &rows;
  l_ = &l;
  u_ = &u;
  time_limit_s_ = time_limit_s;
  start_ = start;
  q_ = 0;
  iterations_ = 0;
  factorizations_ = 0;
  warm_ = false;
  if (n == 0) {
    prev_count_ = 0;
    return ActiveSetStatus::not_positive_definite;
  }
  // L Lᵀ = H (in K_), J = L⁻ᵀ, x = −J Jᵀ g.
  auto K = K_.topLeftCorner(n, n);
  K = H.topLeftCorner(n, n);
  {
    Eigen::Ref<Eigen::MatrixXd> ref(K);
    Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
    ++factorizations_;
    if (llt.info() != Eigen::Success) {
      prev_count_ = 0;
      return ActiveSetStatus::not_positive_definite;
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
  d_.head(n).noalias() = J.transpose() * g.head(n);
  x_.head(n).noalias() = J * d_.head(n);
  x_.head(n) = -x_.head(n);
  warm_start();

  int steps = 0;
  ActiveSetStatus why = ActiveSetStatus::solved;
  for (int p = most_violated(); p >= 0; p = most_violated())
    if (!satisfy(p, steps, max_iter, why)) {
      prev_count_ = 0;
      return why;
    }
  remember();
  return ActiveSetStatus::solved;
}

void DualActiveSet::row_duals(int m, VecX& y) const noexcept {
  y.head(m).setZero();
  for (int j = 0; j < q_; ++j) {
    const int con = act_[j];
    y[con >> 1] += (con & 1) ? mult_[j] : -mult_[j];
  }
}

}  // namespace pinnpc::qp
