// After setup, solve() and the data updates perform no heap allocation, as counted by a
// test_support::AllocationCounter.
#include <gtest/gtest.h>

#include "qp/solver.hpp"
#include "qp_test_util.hpp"
#include "support/alloc_counter.hpp"

namespace pinnpc::qp {
namespace {

TEST(QpSolverAllocations, CounterSeesAllocations) {
  test_support::AllocationCounter c;
  auto* v = new std::vector<double>(100);
  const long seen = c.count();
  delete v;
  EXPECT_GE(seen, 2);
}

TEST(QpSolverAllocations, SolveAndUpdatesAllocateNothingAfterSetup) {
  const test::Problem p = test::random_qp(40, 60, 17);
  Settings s;
  s.polish = true;
  s.time_limit = 10.0;  // exercises the clock path
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u, s);
  Eigen::VectorXd q2 = 1.01 * p.q, l2 = p.l, u2 = p.u;
  l2[0] = u2[0];  // row type change: ρ vector change and refactorization
  const SparseMatrix P2 = 1.2 * p.P, A2 = 0.9 * p.A;
  const Eigen::VectorXd x0 = Eigen::VectorXd::Zero(40), y0 = Eigen::VectorXd::Zero(60);
  Status s1, s2, s3, s4;
  bool polished = false;
  {
    test_support::AllocationCounter c;
    s1 = solver.solve().status;
    polished = solver.result().polished;
    solver.update_q(q2);
    s2 = solver.solve().status;
    solver.update_bounds(l2, u2);
    s3 = solver.solve().status;
    solver.update_P_values(P2);
    solver.update_A_values(A2);
    solver.warm_start(x0, y0);
    s4 = solver.solve().status;
    EXPECT_EQ(c.count(), 0);
  }
  EXPECT_EQ(s1, Status::solved);
  EXPECT_TRUE(polished);
  EXPECT_EQ(s2, Status::solved);
  EXPECT_EQ(s3, Status::solved);
  EXPECT_EQ(s4, Status::solved);
}

TEST(QpSolverAllocations, InfeasibleSolveAllocatesNothing) {
  Eigen::MatrixXd A(2, 1);
  A << 1, 1;
  SparseMatrix As = A.sparseView(), P(1, 1);
  Solver solver;
  solver.setup(P, Eigen::VectorXd::Ones(1), As, Eigen::Vector2d(1, -1e30), Eigen::Vector2d(1e30, 0));
  Status st;
  {
    test_support::AllocationCounter c;
    st = solver.solve().status;
    EXPECT_EQ(c.count(), 0);
  }
  EXPECT_EQ(st, Status::primal_infeasible);
  EXPECT_DOUBLE_EQ(solver.result().prim_inf_cert.cwiseAbs().maxCoeff(), 1.0);
}

// Both certificates, in the scaled and the unscaled termination: each is written into the
// result's preallocated vector (a conditional of the two forms would build a temporary).
TEST(QpSolverAllocations, InfeasibilityCertificatesAllocateNothing) {
  for (const bool scaled : {false, true}) {
    Settings s;
    s.scaled_termination = scaled;
    // Primal: x ≥ 1 and x ≤ 0.
    Eigen::MatrixXd A(2, 1);
    A << 1, 1;
    const SparseMatrix As = A.sparseView(), P0(1, 1);
    Solver primal;
    primal.setup(P0, Eigen::VectorXd::Ones(1), As, Eigen::Vector2d(1, -1e30), Eigen::Vector2d(1e30, 0), s);
    // Dual: min −x over x ≥ 0 (unbounded below).
    Eigen::MatrixXd A1(1, 1);
    A1 << 1;
    Solver dual;
    dual.setup(P0, -Eigen::VectorXd::Ones(1), SparseMatrix(A1.sparseView()), Eigen::VectorXd::Zero(1),
               Eigen::VectorXd::Constant(1, 1e30), s);
    Status sp, sd;
    long n = -1;
    {
      test_support::AllocationCounter c;
      sp = primal.solve().status;
      sd = dual.solve().status;
      n = c.count();
    }
    EXPECT_EQ(n, 0) << "scaled_termination " << scaled;
    EXPECT_EQ(sp, Status::primal_infeasible) << scaled;
    EXPECT_EQ(sd, Status::dual_infeasible) << scaled;
    // Normalized certificates: ∞-norm 1, y₀ > 0 on the row x ≥ 1 and y₁ < 0 on x ≤ 0, δx > 0.
    const Eigen::VectorXd& y = primal.result().prim_inf_cert;
    EXPECT_DOUBLE_EQ(y.cwiseAbs().maxCoeff(), 1.0) << scaled;
    EXPECT_LT(y[0], 0.0) << scaled;
    EXPECT_GT(y[1], 0.0) << scaled;
    EXPECT_NEAR(y[0] + y[1], 0.0, 1e-9) << scaled;
    EXPECT_DOUBLE_EQ(dual.result().dual_inf_cert[0], 1.0) << scaled;
  }
}

}  // namespace
}  // namespace pinnpc::qp
