#pragma once
// Helpers of the QP tests: seeded random problems and KKT checks computed independently of
// the solver.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <random>
#include <vector>

#include "qp/solver.hpp"

namespace pinnpc::qp::test {

struct Problem {
  SparseMatrix P;   // upper triangle
  Eigen::VectorXd q;
  SparseMatrix A;
  Eigen::VectorXd l, u;
};

// Random convex QP with a known feasible point: P = MᵀM + 0.1·I (upper part), sparse A,
// rows of four kinds (two-sided, equality, only lower, only upper) around A·x_feasible.
inline Problem random_qp(int n, int m, unsigned seed, double density = 0.3) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Eigen::MatrixXd M(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) M(i, j) = U(rng) < density ? g(rng) : 0.0;
  Eigen::MatrixXd Pd = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j) Ad(i, j) = U(rng) < density ? g(rng) : 0.0;
    Ad(i, static_cast<int>(U(rng) * n) % n) += 1.0;
  }
  Eigen::VectorXd x0(n);
  for (int j = 0; j < n; ++j) x0[j] = g(rng);
  Problem p;
  p.q.resize(n);
  for (int j = 0; j < n; ++j) p.q[j] = 3.0 * g(rng);
  const Eigen::VectorXd ax = Ad * x0;
  p.l.resize(m);
  p.u.resize(m);
  const double inf = std::numeric_limits<double>::infinity();
  for (int i = 0; i < m; ++i) {
    const int kind = i % 4;
    const double lo = ax[i] - U(rng), hi = ax[i] + U(rng);
    p.l[i] = kind == 3 ? -inf : (kind == 1 ? ax[i] : lo);
    p.u[i] = kind == 2 ? inf : (kind == 1 ? ax[i] : hi);
  }
  const SparseMatrix P_full = Pd.sparseView();
  p.P = P_full.triangularView<Eigen::Upper>();
  p.A = Ad.sparseView();
  p.P.makeCompressed();
  p.A.makeCompressed();
  return p;
}

inline Eigen::MatrixXd full_symmetric(const SparseMatrix& P_upper) {
  Eigen::MatrixXd U = Eigen::MatrixXd(P_upper);
  Eigen::MatrixXd F = U + U.transpose();
  F.diagonal() = U.diagonal();
  return F;
}

struct Kkt {
  double prim = 0;   // ‖max(l − Ax, Ax − u, 0)‖∞
  double dual = 0;   // ‖Px + q + Aᵀy‖∞
  double comp = 0;   // complementarity: max over rows of |y⁺·(u − Ax)| and |y⁻·(Ax − l)|
  double sign = 0;   // multiplier sign violation: y_i > 0 needs finite u_i, y_i < 0 finite l_i
};

inline Kkt kkt_residuals(const Problem& p, const Eigen::VectorXd& x, const Eigen::VectorXd& y) {
  const Eigen::MatrixXd P = full_symmetric(p.P);
  const Eigen::MatrixXd A = Eigen::MatrixXd(p.A);
  const Eigen::VectorXd ax = A * x;
  Kkt k;
  for (int i = 0; i < ax.size(); ++i) {
    k.prim = std::max({k.prim, p.l[i] - ax[i], ax[i] - p.u[i]});
    if (y[i] > 0) {
      if (std::isfinite(p.u[i])) k.comp = std::max(k.comp, std::abs(y[i] * (p.u[i] - ax[i])));
      else k.sign = std::max(k.sign, y[i]);
    } else if (y[i] < 0) {
      if (std::isfinite(p.l[i])) k.comp = std::max(k.comp, std::abs(y[i] * (ax[i] - p.l[i])));
      else k.sign = std::max(k.sign, -y[i]);
    }
  }
  k.dual = (P * x + p.q + A.transpose() * y).lpNorm<Eigen::Infinity>();
  return k;
}

}  // namespace pinnpc::qp::test
