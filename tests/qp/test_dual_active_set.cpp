// The dual active-set solver (qp/dual_active_set.hpp) on random short-row QPs: KKT residuals
// computed here, the optimum against the sparse OSQP-algorithm solver polished to 1e-9, the warm
// start, and the failures it reports (infeasible, not positive definite, iteration limit).
#include <gtest/gtest.h>

#include <chrono>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "qp/dual_active_set.hpp"
#include "qp/settings.hpp"
#include "qp/solver.hpp"

namespace pinnpc::qp {
namespace {

struct DenseQp {
  int n = 0, m = 0;
  Eigen::MatrixXd H;
  Eigen::VectorXd g, l, u;
  std::vector<ShortRow> rows;
  Eigen::MatrixXd C() const {
    Eigen::MatrixXd c = Eigen::MatrixXd::Zero(m, n);
    for (int r = 0; r < m; ++r)
      for (int e = 0; e < rows[r].nnz; ++e) c(r, rows[r].col[e]) += rows[r].val[e];
    return c;
  }
};

// H = MᵀM + 0.05 I; rows of 1–3 entries, two-sided, one-sided or equalities around C x₀, so the
// QP is feasible; g large enough that many rows are active at the optimum.
DenseQp random_short_row_qp(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N01(0.0, 1.0);
  std::uniform_int_distribution<int> col(0, n - 1), nnz(1, 3), kind(0, 3);
  DenseQp p;
  p.n = n;
  p.m = m;
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = N01(rng);
  p.H = M.transpose() * M + 0.05 * Eigen::MatrixXd::Identity(n, n);
  p.g.resize(n);
  for (int i = 0; i < n; ++i) p.g[i] = 5.0 * N01(rng);
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0[i] = 0.3 * N01(rng);
  p.rows.assign(m, ShortRow{});
  p.l.resize(m);
  p.u.resize(m);
  for (int r = 0; r < m; ++r) {
    ShortRow& row = p.rows[r];
    row.nnz = nnz(rng);
    for (int e = 0; e < row.nnz; ++e) {
      row.col[e] = col(rng);
      row.val[e] = N01(rng);
    }
    row.key = r;
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x0[row.col[e]];
    const double w = 0.1 + std::abs(N01(rng));
    switch (kind(rng)) {
      case 0: p.l[r] = cx - w; p.u[r] = cx + w; break;
      case 1: p.l[r] = cx - w; p.u[r] = kInfinity; break;
      case 2: p.l[r] = -kInfinity; p.u[r] = cx + w; break;
      default: p.l[r] = cx; p.u[r] = cx; break;
    }
  }
  return p;
}

// KKT residuals of (x, y): primal max violation, stationarity ‖Hx + g + Cᵀy‖∞, complementarity
// max |y_r| · distance to the bound y_r's sign points to, and the wrong-sign duals.
struct Kkt {
  double primal = 0, dual = 0, comp = 0, sign = 0;
};
Kkt short_row_kkt(const DenseQp& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::MatrixXd C = p.C();
  const Eigen::VectorXd cx = C * x;
  Kkt k;
  for (int r = 0; r < p.m; ++r) {
    k.primal = std::max({k.primal, p.l[r] - cx[r], cx[r] - p.u[r]});
    if (y[r] > 0) {
      k.comp = std::max(k.comp, y[r] * std::abs(p.u[r] - cx[r]));
      if (!(p.u[r] < kInfinity)) k.sign = std::max(k.sign, y[r]);
    } else if (y[r] < 0) {
      k.comp = std::max(k.comp, -y[r] * std::abs(cx[r] - p.l[r]));
      if (!(p.l[r] > -kInfinity)) k.sign = std::max(k.sign, -y[r]);
    }
  }
  k.dual = (p.H * x + p.g + C.transpose() * y).lpNorm<Eigen::Infinity>();
  return k;
}

Eigen::VectorXd short_row_reference(const DenseQp& p) {
  const Eigen::MatrixXd Hu = p.H.triangularView<Eigen::Upper>();
  const SparseMatrix P = Hu.sparseView();
  const SparseMatrix A = p.C().sparseView();
  Settings s;
  s.eps_abs = 1e-10;
  s.eps_rel = 1e-10;
  s.max_iter = 200000;
  s.polish = true;
  Solver solver;
  solver.setup(P, p.g, A, p.l, p.u, s);
  const Result& res = solver.solve();
  EXPECT_EQ(res.status, Status::solved);
  return res.x;
}

TEST(DualActiveSet, SolvesRandomShortRowQpsToTheirKkt) {
  DualActiveSet as;
  as.setup(20, 60);
  int active_total = 0;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const DenseQp p = random_short_row_qp(12 + static_cast<int>(seed % 9), 20 + static_cast<int>(seed % 40), seed);
    as.forget();
    ASSERT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 500), ActiveSetStatus::solved) << "seed " << seed;
    const Eigen::VectorXd x = as.x().head(p.n);
    Eigen::VectorXd y(p.m);
    as.row_duals(p.m, y);
    const Kkt k = short_row_kkt(p, x, y);
    EXPECT_LT(k.primal, 1e-9) << "seed " << seed;
    EXPECT_LT(k.dual, 1e-9) << "seed " << seed;
    EXPECT_LT(k.comp, 1e-9) << "seed " << seed;
    EXPECT_EQ(k.sign, 0.0) << "seed " << seed;
    const Eigen::VectorXd ref = short_row_reference(p);
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + ref.lpNorm<Eigen::Infinity>())) << "seed " << seed;
    active_total += as.num_active();
    EXPECT_FALSE(as.warm());
  }
  EXPECT_GT(active_total, 40);  // the problems have active constraints: the method did work
}

TEST(DualActiveSet, WarmStartFromTheLastActiveSetTakesFewerSteps) {
  DualActiveSet as;
  as.setup(16, 40);
  DenseQp p = random_short_row_qp(16, 40, 77);
  ASSERT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 500), ActiveSetStatus::solved);
  const int cold = as.iterations();
  ASSERT_GT(cold, 3);
  // A small change of g, the rows reordered (their keys name them): the same active set, found warm.
  std::mt19937 rng(5);
  std::normal_distribution<double> N01(0.0, 1.0);
  for (int i = 0; i < p.n; ++i) p.g[i] += 0.01 * N01(rng);
  DenseQp q = p;
  for (int r = 0; r < p.m; ++r) {
    const int s = p.m - 1 - r;
    q.rows[r] = p.rows[s];
    q.l[r] = p.l[s];
    q.u[r] = p.u[s];
  }
  ASSERT_EQ(as.solve(q.n, q.m, q.H, q.g, q.rows, q.l, q.u, 500), ActiveSetStatus::solved);
  EXPECT_TRUE(as.warm());
  EXPECT_LT(as.iterations(), cold);
  const Eigen::VectorXd x_warm = as.x().head(q.n);
  const int active_warm = as.num_active();
  // The same problem solved cold: the same active set size and point.
  as.forget();
  ASSERT_EQ(as.solve(q.n, q.m, q.H, q.g, q.rows, q.l, q.u, 500), ActiveSetStatus::solved);
  EXPECT_FALSE(as.warm());
  EXPECT_EQ(as.num_active(), active_warm);
  EXPECT_LT((as.x().head(q.n) - x_warm).lpNorm<Eigen::Infinity>(), 1e-9 * (1.0 + x_warm.lpNorm<Eigen::Infinity>()));
  as.solve(q.n, q.m, q.H, q.g, q.rows, q.l, q.u, 500);  // (warm again for the checks below)
  Eigen::VectorXd y(q.m);
  as.row_duals(q.m, y);
  const Kkt k = short_row_kkt(q, as.x().head(q.n), y);
  EXPECT_LT(k.primal, 1e-9);
  EXPECT_LT(k.dual, 1e-9);
  EXPECT_LT(k.comp, 1e-9);
}

TEST(DualActiveSet, ReportsInfeasibleNotPositiveDefiniteAndItsLimit) {
  DualActiveSet as;
  as.setup(4, 8);
  DenseQp p;
  p.n = 2;
  p.m = 2;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.rows.assign(2, ShortRow{});
  // x₀ + x₁ ≥ 1 and x₀ + x₁ ≤ 0.
  for (int r = 0; r < 2; ++r) {
    p.rows[r].nnz = 2;
    p.rows[r].col = {0, 1, 0};
    p.rows[r].val = {1.0, 1.0, 0.0};
    p.rows[r].key = r;
  }
  p.l = Eigen::Vector2d(1.0, -kInfinity);
  p.u = Eigen::Vector2d(kInfinity, 0.0);
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::infeasible);
  EXPECT_FALSE(as.warm());
  p.u[1] = 2.0;  // feasible now
  ASSERT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::solved);
  ASSERT_EQ(as.num_active(), 1);
  // A failed solve leaves no warm start: solved, infeasible, solved again cold.
  p.u[1] = 0.0;
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::infeasible);
  p.u[1] = 2.0;
  ASSERT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::solved);
  EXPECT_FALSE(as.warm());
  EXPECT_NEAR(as.x()[0], 0.5, 1e-12);
  EXPECT_NEAR(as.x()[1], 0.5, 1e-12);
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 0), ActiveSetStatus::solved);  // warm: no step needed
  EXPECT_TRUE(as.warm());
  as.forget();
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 0), ActiveSetStatus::iteration_limit);
  // A time limit already spent: stopped before the first step (which the cold solve needs).
  as.forget();
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100, 1e-3,
                     std::chrono::steady_clock::now() - std::chrono::seconds(1)),
            ActiveSetStatus::time_limit);
  EXPECT_EQ(as.solve(0, 0, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::not_positive_definite);  // no variable
  p.H(1, 1) = -1.0;
  EXPECT_EQ(as.solve(p.n, p.m, p.H, p.g, p.rows, p.l, p.u, 100), ActiveSetStatus::not_positive_definite);
}

}  // namespace
}  // namespace pinnpc::qp
