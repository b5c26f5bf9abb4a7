// SparseLdl: solves of quasi-definite systems against dense LU, inertia, refactorization
// with new values, and the fill reduction of the AMD ordering.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <random>

#include "qp/ldl.hpp"

namespace pinnpc::qp {
namespace {

struct UpperCsc {
  int n = 0;
  std::vector<int> p, i;
  std::vector<double> x;
};

UpperCsc to_upper(const Eigen::MatrixXd& K) {
  UpperCsc c;
  c.n = static_cast<int>(K.rows());
  c.p.push_back(0);
  for (int j = 0; j < c.n; ++j) {
    for (int r = 0; r <= j; ++r)
      if (K(r, j) != 0.0 || r == j) {
        c.i.push_back(r);
        c.x.push_back(K(r, j));
      }
    c.p.push_back(static_cast<int>(c.i.size()));
  }
  return c;
}

// Random quasi-definite [H Bᵀ; B −R] with sparse H ≻ 0, sparse B, R ≻ 0 diagonal.
Eigen::MatrixXd random_quasi_definite(int n, int m, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0), P(0.0, 1.0);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < i; ++j)
      if (P(rng) < 0.15) H(i, j) = H(j, i) = U(rng);
  H.diagonal().array() += H.cwiseAbs().rowwise().sum().array() + 0.5;
  Eigen::MatrixXd B = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j)
      if (P(rng) < 0.2) B(i, j) = U(rng);
  Eigen::MatrixXd K(n + m, n + m);
  K << H, B.transpose(), B, -Eigen::MatrixXd::Identity(m, m) * 0.3;
  return K;
}

TEST(QpSparseLdl, SolvesQuasiDefiniteSystemsLikeDenseLu) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const int n = 30, m = 20;
    const Eigen::MatrixXd K = random_quasi_definite(n, m, seed);
    const UpperCsc c = to_upper(K);
    SparseLdl ldl;
    ldl.analyze(c.n, c.p, c.i);
    ASSERT_TRUE(ldl.factor(c.x.data()));
    EXPECT_EQ(ldl.positive_pivots(), n);  // inertia (n, m) of a quasi-definite matrix
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n + m, -1.0, 2.0);
    Eigen::VectorXd x = b;
    ldl.solve(x.data());
    const Eigen::VectorXd x_ref = K.partialPivLu().solve(b);
    EXPECT_LT((x - x_ref).lpNorm<Eigen::Infinity>(), 1e-10);
    EXPECT_LT((K * x - b).lpNorm<Eigen::Infinity>(), 1e-10);
  }
}

TEST(QpSparseLdl, RefactorsNewValuesOnTheSamePattern) {
  const Eigen::MatrixXd K1 = random_quasi_definite(25, 15, 7);
  Eigen::MatrixXd K2 = K1;
  K2.bottomRightCorner(15, 15) *= 10.0;  // as a change of ρ does
  K2.topLeftCorner(25, 25).diagonal().array() += 2.0;
  const UpperCsc c1 = to_upper(K1), c2 = to_upper(K2);
  ASSERT_EQ(c1.i, c2.i);
  SparseLdl ldl;
  ldl.analyze(c1.n, c1.p, c1.i);
  ASSERT_TRUE(ldl.factor(c1.x.data()));
  ASSERT_TRUE(ldl.factor(c2.x.data()));
  Eigen::VectorXd b = Eigen::VectorXd::Ones(40);
  Eigen::VectorXd x = b;
  ldl.solve(x.data());
  EXPECT_LT((K2 * x - b).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(QpSparseLdl, RefactorizationEqualsAFreshAnalysisBitForBit) {
  // factor() runs on the row patterns recorded by analyze(): a factorization of new values
  // after one of other values is exactly that of a fresh analyze() + factor().
  const Eigen::MatrixXd K1 = random_quasi_definite(30, 20, 11);
  Eigen::MatrixXd K2 = K1;
  K2.bottomRightCorner(20, 20) *= 0.2;
  K2.topRightCorner(30, 20) *= 1.5;
  K2.bottomLeftCorner(20, 30) *= 1.5;
  const UpperCsc c1 = to_upper(K1), c2 = to_upper(K2);
  ASSERT_EQ(c1.i, c2.i);
  SparseLdl reused, fresh;
  reused.analyze(c1.n, c1.p, c1.i);
  ASSERT_TRUE(reused.factor(c1.x.data()));
  ASSERT_TRUE(reused.factor(c2.x.data()));
  fresh.analyze(c2.n, c2.p, c2.i);
  ASSERT_TRUE(fresh.factor(c2.x.data()));
  EXPECT_EQ(reused.positive_pivots(), 30);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(50, -1.0, 2.0);
  Eigen::VectorXd x1 = b, x2 = b;
  reused.solve(x1.data());
  fresh.solve(x2.data());
  EXPECT_EQ((x1 - x2).lpNorm<Eigen::Infinity>(), 0.0);
  EXPECT_LT((K2 * x1 - b).lpNorm<Eigen::Infinity>(), 1e-10);
}

TEST(QpSparseLdl, CountsInertiaOfIndefiniteMatrices) {
  Eigen::MatrixXd K = random_quasi_definite(10, 4, 3);
  K(0, 0) = -50.0;  // one negative direction in the "positive" block
  const UpperCsc c = to_upper(K);
  SparseLdl ldl;
  ldl.analyze(c.n, c.p, c.i);
  ASSERT_TRUE(ldl.factor(c.x.data()));
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  EXPECT_EQ(ldl.positive_pivots(), (ev.array() > 0).count());
  EXPECT_LT(ldl.positive_pivots(), 10);
}

TEST(QpSparseLdl, ReportsZeroPivot) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(3, 3);
  K(1, 1) = 0.0;
  const UpperCsc c = to_upper(K);
  SparseLdl ldl;
  ldl.analyze(c.n, c.p, c.i);
  EXPECT_FALSE(ldl.factor(c.x.data()));
}

TEST(QpSparseLdl, AmdOrderingReducesFillOfAGridLaplacian) {
  // 2-D 5-point Laplacian on a k×k grid: natural ordering fills the band (≈ k³ entries).
  const int k = 20, n = k * k;
  UpperCsc c;
  c.n = n;
  c.p.push_back(0);
  for (int j = 0; j < n; ++j) {
    const int r = j / k, s = j % k;
    if (r > 0) { c.i.push_back(j - k); c.x.push_back(-1.0); }
    if (s > 0) { c.i.push_back(j - 1); c.x.push_back(-1.0); }
    c.i.push_back(j);
    c.x.push_back(4.5);
    c.p.push_back(static_cast<int>(c.i.size()));
  }
  SparseLdl ldl;
  ldl.analyze(c.n, c.p, c.i);
  ASSERT_TRUE(ldl.factor(c.x.data()));
  ASSERT_EQ(ldl.size(), n);
  std::vector<int> perm = ldl.permutation();
  std::sort(perm.begin(), perm.end());
  for (int k = 0; k < n; ++k) ASSERT_EQ(perm[k], k);
  // Natural-order fill of the band: each column j has min(j, k) entries below the diagonal.
  long band = 0;
  for (int j = 0; j < n; ++j) band += std::min(n - 1 - j, k);
  EXPECT_LT(ldl.nnz_L(), band / 2);
  Eigen::VectorXd b = Eigen::VectorXd::Ones(n), x = b;
  ldl.solve(x.data());
  Eigen::VectorXd Kx = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j)
    for (int p = c.p[j]; p < c.p[j + 1]; ++p) {
      const int i = c.i[p];
      Kx[i] += c.x[p] * x[j];
      if (i != j) Kx[j] += c.x[p] * x[i];
    }
  EXPECT_LT((Kx - b).lpNorm<Eigen::Infinity>(), 1e-10);
}

}  // namespace
}  // namespace pinnpc::qp
