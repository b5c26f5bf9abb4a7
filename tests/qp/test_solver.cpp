// Solver: KKT certificates on random QPs, infeasibility certificates, equality-only QPs
// against linear algebra, warm starts, updates, non-convexity, settings validation.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "qp/solver.hpp"
#include "qp_test_util.hpp"

namespace pinnpc::qp {
namespace {

using test::kkt_residuals;
using test::Problem;
using test::random_qp;
constexpr double kInf = std::numeric_limits<double>::infinity();

SparseMatrix sparse(const Eigen::MatrixXd& M) {
  SparseMatrix S = M.sparseView();
  S.makeCompressed();
  return S;
}

TEST(QpSolver, RandomQpsPolishedToKktResidualsBelow1e6) {
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Problem p = random_qp(20 + static_cast<int>(seed), 30, seed);
    Settings s;
    s.polish = true;
    s.eps_abs = 1e-5;
    s.eps_rel = 1e-5;
    s.max_iter = 20000;
    Solver solver;
    solver.setup(p.P, p.q, p.A, p.l, p.u, s);
    const Result& r = solver.solve();
    ASSERT_EQ(r.status, Status::solved) << "seed " << seed;
    EXPECT_TRUE(r.polished) << "seed " << seed;
    const auto k = kkt_residuals(p, r.x, r.y);
    EXPECT_LE(k.prim, 1e-6) << "seed " << seed;
    EXPECT_LE(k.dual, 1e-6) << "seed " << seed;
    EXPECT_LE(k.comp, 1e-6) << "seed " << seed;
    EXPECT_LE(k.sign, 1e-6) << "seed " << seed;
  }
}

TEST(QpSolver, RandomQpsWithoutPolishMeetTheEpsTolerances) {
  for (unsigned seed = 11; seed <= 20; ++seed) {
    const Problem p = random_qp(30, 40, seed);
    for (double eps : {1e-3, 1e-5}) {
      Settings s;
      s.eps_abs = s.eps_rel = eps;
      s.max_iter = 50000;
      Solver solver;
      solver.setup(p.P, p.q, p.A, p.l, p.u, s);
      const Result& r = solver.solve();
      ASSERT_EQ(r.status, Status::solved) << "seed " << seed;
      // Residuals recomputed here from the returned x, z, y (OSQP's criteria, ∞-norms).
      const Eigen::MatrixXd P = test::full_symmetric(p.P), A = Eigen::MatrixXd(p.A);
      const Eigen::VectorXd ax = A * r.x, px = P * r.x, aty = A.transpose() * r.y;
      const double prim = (ax - r.z).lpNorm<Eigen::Infinity>();
      const double dual = (px + p.q + aty).lpNorm<Eigen::Infinity>();
      const double eps_prim = eps + eps * std::max(ax.lpNorm<Eigen::Infinity>(), r.z.lpNorm<Eigen::Infinity>());
      const double eps_dual = eps + eps * std::max({px.lpNorm<Eigen::Infinity>(), aty.lpNorm<Eigen::Infinity>(),
                                                    p.q.lpNorm<Eigen::Infinity>()});
      EXPECT_LT(prim, eps_prim) << "seed " << seed;
      EXPECT_LT(dual, eps_dual) << "seed " << seed;
      EXPECT_NEAR(prim, r.prim_res, 1e-9 * std::max(1.0, prim));
      EXPECT_TRUE(((r.z - p.l).array() >= -1e-12).all() && ((p.u - r.z).array() >= -1e-12).all());
      EXPECT_NEAR(r.objective, 0.5 * r.x.dot(px) + p.q.dot(r.x), 1e-9 * std::max(1.0, std::abs(r.objective)));
    }
  }
}

TEST(QpSolver, PrimalInfeasibleWithValidCertificate) {
  // x0 + x1 ≥ 2 and x0 + x1 ≤ 1, 0 ≤ x ≤ 5.
  Eigen::MatrixXd A(4, 2);
  A << 1, 1, 1, 1, 1, 0, 0, 1;
  const Eigen::Vector4d l(2, -kInf, 0, 0), u(kInf, 1, 5, 5);
  Problem p{sparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d(1, -1), sparse(A), l, u};
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u);
  const Result& r = solver.solve();
  ASSERT_EQ(r.status, Status::primal_infeasible);
  const Eigen::VectorXd& dy = r.prim_inf_cert;
  EXPECT_NEAR(dy.lpNorm<Eigen::Infinity>(), 1.0, 1e-12);
  // Farkas: Aᵀδy = 0 and uᵀδy⁺ + lᵀδy⁻ < 0 (δy⁺ only where u is finite, δy⁻ where l is).
  EXPECT_LT((A.transpose() * dy).lpNorm<Eigen::Infinity>(), 1e-4);
  double support = 0;
  for (int i = 0; i < 4; ++i) {
    if (dy[i] > 0) { ASSERT_TRUE(std::isfinite(u[i])); support += u[i] * dy[i]; }
    if (dy[i] < 0) { ASSERT_TRUE(std::isfinite(l[i])); support += l[i] * dy[i]; }
  }
  EXPECT_LT(support, -0.1);
  EXPECT_TRUE(r.x.array().isNaN().all());
}

TEST(QpSolver, DualInfeasibleWithValidCertificate) {
  // min −x0 − x1 + ½x1² s.t. x0 − x1 ≥ 0, x1 ∈ [−1, 1]: x0 is unbounded above.
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(2, 2);
  P(1, 1) = 1;
  Eigen::MatrixXd A(2, 2);
  A << 1, -1, 0, 1;
  const Eigen::Vector2d q(-1, -1), l(0, -1), u(kInf, 1);
  Solver solver;
  solver.setup(sparse(P), q, sparse(A), l, u);
  const Result& r = solver.solve();
  ASSERT_EQ(r.status, Status::dual_infeasible);
  const Eigen::VectorXd& dx = r.dual_inf_cert;
  EXPECT_NEAR(dx.lpNorm<Eigen::Infinity>(), 1.0, 1e-12);
  // Pδx = 0, qᵀδx < 0, Aδx in the recession cone of [l, u].
  EXPECT_LT((P * dx).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_LT(q.dot(dx), -0.1);
  const Eigen::VectorXd adx = A * dx;
  EXPECT_GT(adx[0], -1e-4);
  EXPECT_NEAR(adx[1], 0.0, 1e-4);
}

TEST(QpSolver, EqualityOnlyQpMatchesTheKktLinearSystem) {
  const int n = 12, m = 5;
  Problem p = random_qp(n, m, 99);
  Eigen::MatrixXd A = Eigen::MatrixXd(p.A);
  const Eigen::VectorXd b = A * Eigen::VectorXd::LinSpaced(n, -1, 1);
  p.l = b;
  p.u = b;
  const Eigen::MatrixXd P = test::full_symmetric(p.P);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K << P, A.transpose(), A, Eigen::MatrixXd::Zero(m, m);
  Eigen::VectorXd rhs(n + m);
  rhs << -p.q, b;
  const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
  for (bool polish : {false, true}) {
    Settings s;
    s.eps_abs = s.eps_rel = 1e-9;
    s.polish = polish;
    s.max_iter = 100000;
    Solver solver;
    solver.setup(p.P, p.q, p.A, p.l, p.u, s);
    const Result& r = solver.solve();
    ASSERT_EQ(r.status, Status::solved);
    EXPECT_LT((r.x - sol.head(n)).lpNorm<Eigen::Infinity>(), 1e-6);
    EXPECT_LT((r.y - sol.tail(m)).lpNorm<Eigen::Infinity>(), 1e-6);
  }
}

TEST(QpSolver, UnconstrainedQpSolvesPxEqualsMinusQ) {
  const Problem p = random_qp(15, 1, 5);
  SparseMatrix A(0, 15);
  Settings s;
  s.eps_abs = s.eps_rel = 1e-9;
  Solver solver;
  solver.setup(p.P, p.q, A, Eigen::VectorXd(0), Eigen::VectorXd(0), s);
  const Result& r = solver.solve();
  ASSERT_EQ(r.status, Status::solved);
  const Eigen::VectorXd x_ref = test::full_symmetric(p.P).ldlt().solve(-p.q);
  EXPECT_LT((r.x - x_ref).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(QpSolver, FullSymmetricPEqualsUpperTriangleInput) {
  const Problem p = random_qp(20, 25, 3);
  const SparseMatrix P_full = sparse(test::full_symmetric(p.P));
  Settings s;
  s.polish = true;
  Solver a, b;
  a.setup(p.P, p.q, p.A, p.l, p.u, s);
  b.setup(P_full, p.q, p.A, p.l, p.u, s);
  const Result ra = a.solve();
  const Result& rb = b.solve();
  EXPECT_EQ(ra.status, Status::solved);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_LT((ra.x - rb.x).lpNorm<Eigen::Infinity>(), 1e-12);
}

TEST(QpSolver, ScalingDoesNotChangeThePolishedSolution) {
  Problem p = random_qp(20, 25, 4);
  p.A = p.A * 1e3;  // badly scaled rows
  p.l *= 1e3;
  p.u *= 1e3;
  Settings s;
  s.polish = true;
  s.eps_abs = s.eps_rel = 1e-6;
  s.max_iter = 100000;
  Solver a, b;
  a.setup(p.P, p.q, p.A, p.l, p.u, s);
  s.scaling = 0;
  b.setup(p.P, p.q, p.A, p.l, p.u, s);
  const Result ra = a.solve();
  const Result& rb = b.solve();
  ASSERT_EQ(ra.status, Status::solved);
  ASSERT_EQ(rb.status, Status::solved);
  EXPECT_LT((ra.x - rb.x).lpNorm<Eigen::Infinity>(), 1e-5);
}

TEST(QpSolver, WarmStartAfterSmallChangeOfQTakesFewerIterations) {
  const Problem p = random_qp(40, 60, 21);
  Solver warm;
  warm.setup(p.P, p.q, p.A, p.l, p.u);
  ASSERT_EQ(warm.solve().status, Status::solved);
  Eigen::VectorXd q2 = p.q;
  for (int j = 0; j < q2.size(); ++j) q2[j] *= 1.0 + 0.01 * std::sin(j);
  ASSERT_EQ(warm.update_q(q2), UpdateStatus::ok);
  const Result rw = warm.solve();
  Solver cold;
  cold.setup(p.P, q2, p.A, p.l, p.u);
  const Result& rc = cold.solve();
  ASSERT_EQ(rw.status, Status::solved);
  ASSERT_EQ(rc.status, Status::solved);
  EXPECT_LT(rw.iterations, rc.iterations);
  EXPECT_NEAR(rw.objective, rc.objective, 1e-2 * std::max(1.0, std::abs(rc.objective)));
}

TEST(QpSolver, UserWarmStartAtTheSolutionConvergesAtTheFirstCheck) {
  const Problem p = random_qp(25, 30, 8);
  Settings s;
  s.polish = true;
  Solver ref;
  ref.setup(p.P, p.q, p.A, p.l, p.u, s);
  const Result r0 = ref.solve();
  ASSERT_TRUE(r0.polished);
  s.polish = false;
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u, s);
  ASSERT_EQ(solver.warm_start(r0.x, r0.y), UpdateStatus::ok);
  const Result& r = solver.solve();
  EXPECT_EQ(r.status, Status::solved);
  EXPECT_EQ(r.iterations, s.check_termination);
}

TEST(QpSolver, TerminationChecksStartAtCheckTerminationFrom) {
  // Warm started at the solution, the first check already succeeds: at iteration 5 by
  // default, at the first multiple of 5 from 12 on (15) with check_termination_from = 12.
  const Problem p = random_qp(25, 30, 8);
  Settings s;
  s.polish = true;
  Solver ref;
  ref.setup(p.P, p.q, p.A, p.l, p.u, s);
  const Result r0 = ref.solve();
  ASSERT_TRUE(r0.polished);
  s.polish = false;
  s.check_termination = 5;
  for (const auto& [from, expected] : {std::pair{0, 5}, std::pair{12, 15}}) {
    s.check_termination_from = from;
    Solver solver;
    solver.setup(p.P, p.q, p.A, p.l, p.u, s);
    ASSERT_EQ(solver.warm_start(r0.x, r0.y), UpdateStatus::ok);
    const Result& r = solver.solve();
    EXPECT_EQ(r.status, Status::solved);
    EXPECT_EQ(r.iterations, expected) << from;
  }
}

TEST(QpSolver, UpdatesBetweenEquilibrationsSolveTheNewProblem) {
  // equilibrate_interval = 3: updates 1, 4 re-equilibrate, 2, 3 scale the new values by the
  // equilibration in force. Each solve is the updated problem's optimum (KKT residuals of the
  // unscaled data, polished) and that of a solver re-equilibrating at every update (OSQP).
  const Problem p = random_qp(20, 25, 33);
  Settings s;
  s.polish = true;
  Settings every = s;
  s.equilibrate_interval = 3;
  Solver kept, renewed;
  kept.setup(p.P, p.q, p.A, p.l, p.u, s);
  renewed.setup(p.P, p.q, p.A, p.l, p.u, every);
  Problem pk = p;
  for (int update = 1; update <= 4; ++update) {
    pk.A = pk.A * (update % 2 ? 0.6 : 1.5);
    pk.P = pk.P * (update % 2 ? 1.3 : 0.8);
    pk.A.makeCompressed();
    pk.P.makeCompressed();
    ASSERT_EQ(kept.update_P_A_values(pk.P, pk.A), UpdateStatus::ok);
    ASSERT_EQ(renewed.update_P_A_values(pk.P, pk.A), UpdateStatus::ok);
    const Result rk = kept.solve();
    const Result& rr = renewed.solve();
    ASSERT_EQ(rk.status, Status::solved) << update;
    ASSERT_EQ(rr.status, Status::solved) << update;
    ASSERT_TRUE(rk.polished) << update;
    const auto k = kkt_residuals(pk, rk.x, rk.y);
    EXPECT_LE(k.dual, 1e-6) << update;
    EXPECT_LE(k.prim, 1e-6) << update;
    EXPECT_LT((rk.x - rr.x).lpNorm<Eigen::Infinity>(), 1e-6) << update;
  }
}

TEST(QpSolver, MatrixValueUpdatesMatchAFreshSetup) {
  const Problem p = random_qp(20, 25, 31);
  Problem p2 = p;
  p2.P = p.P * 1.7;
  p2.A = p.A * 0.6;
  p2.A.makeCompressed();
  p2.P.makeCompressed();
  Settings s;
  s.polish = true;
  Solver up;
  up.setup(p.P, p.q, p.A, p.l, p.u, s);
  ASSERT_EQ(up.solve().status, Status::solved);
  ASSERT_EQ(up.update_P_values(p2.P), UpdateStatus::ok);
  ASSERT_EQ(up.update_A_values(p2.A), UpdateStatus::ok);
  const Result ru = up.solve();
  Solver fresh;
  fresh.setup(p2.P, p2.q, p2.A, p2.l, p2.u, s);
  const Result& rf = fresh.solve();
  ASSERT_EQ(ru.status, Status::solved);
  ASSERT_EQ(rf.status, Status::solved);
  EXPECT_LT((ru.x - rf.x).lpNorm<Eigen::Infinity>(), 1e-6);
  const auto k = kkt_residuals(p2, ru.x, ru.y);
  EXPECT_LE(k.dual, 1e-6);
  EXPECT_LE(k.prim, 1e-6);
}

TEST(QpSolver, BoundUpdatesMatchAFreshSetup) {
  const Problem p = random_qp(20, 25, 41);
  Eigen::VectorXd l2 = p.l, u2 = p.u;
  l2[0] = u2[0];          // an inequality becomes an equality (ρ of the row changes)
  u2[3] = kInf;           // a row loses its upper bound
  Settings s;
  s.polish = true;
  Solver up;
  up.setup(p.P, p.q, p.A, p.l, p.u, s);
  ASSERT_EQ(up.solve().status, Status::solved);
  ASSERT_EQ(up.update_bounds(l2, u2), UpdateStatus::ok);
  const Result ru = up.solve();
  Solver fresh;
  fresh.setup(p.P, p.q, p.A, l2, u2, s);
  const Result& rf = fresh.solve();
  ASSERT_EQ(ru.status, Status::solved);
  EXPECT_LT((ru.x - rf.x).lpNorm<Eigen::Infinity>(), 1e-6);
}

TEST(QpSolver, KktUpdatesAreFactoredOnceAtTheNextSolve) {
  // A bound update that changes constraint types and a matrix update both change KKT values;
  // the solver factors once, at the next solve(), for both, whatever their order, and an
  // update of q or of bounds of unchanged types needs no factorization.
  const Problem p = random_qp(20, 25, 61);
  Eigen::VectorXd l2 = p.l, u2 = p.u;
  l2[0] = u2[0];  // an inequality becomes an equality
  u2[3] = kInf;   // and a row loses its upper bound
  SparseMatrix A2 = p.A * 0.7;
  A2.makeCompressed();
  Settings s;
  s.adaptive_rho = false;  // no ρ factorizations: the counts are the updates' alone
  Solver a, b;
  a.setup(p.P, p.q, p.A, p.l, p.u, s);
  b.setup(p.P, p.q, p.A, p.l, p.u, s);
  ASSERT_EQ(a.solve().factorizations, 0);  // setup factored already
  ASSERT_EQ(b.solve().factorizations, 0);
  ASSERT_EQ(a.update_bounds(l2, u2), UpdateStatus::ok);
  ASSERT_EQ(a.update_A_values(A2), UpdateStatus::ok);
  ASSERT_EQ(b.update_A_values(A2), UpdateStatus::ok);
  ASSERT_EQ(b.update_bounds(l2, u2), UpdateStatus::ok);
  const Result ra = a.solve();
  const Result rb = b.solve();
  ASSERT_EQ(ra.status, Status::solved);
  EXPECT_EQ(ra.factorizations, 1);
  EXPECT_EQ(rb.factorizations, 1);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_EQ((ra.x - rb.x).lpNorm<Eigen::Infinity>(), 0.0);  // the same KKT values, bit for bit
  // The same as a fresh setup on the new data.
  Solver fresh;
  fresh.setup(p.P, p.q, A2, l2, u2, s);
  const Result& rf = fresh.solve();
  ASSERT_EQ(rf.status, Status::solved);
  EXPECT_LT((ra.x - rf.x).lpNorm<Eigen::Infinity>(), 1e-3);
  // q and bounds shifted without a change of type: no factorization.
  const Eigen::VectorXd q3 = p.q * 1.1;
  const Eigen::VectorXd l3 = l2.array() + 0.1, u3 = u2.array() + 0.1;
  ASSERT_EQ(a.update_q(q3), UpdateStatus::ok);
  ASSERT_EQ(a.update_bounds(l3, u3), UpdateStatus::ok);
  EXPECT_EQ(a.solve().factorizations, 0);
}

TEST(QpSolver, UpdatesRejectBadData) {
  const Problem p = random_qp(10, 12, 2);
  Solver solver;
  EXPECT_EQ(solver.update_q(p.q), UpdateStatus::not_set_up);
  solver.setup(p.P, p.q, p.A, p.l, p.u);
  EXPECT_EQ(solver.update_q(Eigen::VectorXd::Zero(3)), UpdateStatus::dimension_mismatch);
  Eigen::VectorXd qn = p.q;
  qn[0] = std::nan("");
  EXPECT_EQ(solver.update_q(qn), UpdateStatus::non_finite);
  Eigen::VectorXd l2 = p.l;
  l2[1] = p.u[1] + 1.0;
  EXPECT_EQ(solver.update_bounds(l2, p.u), UpdateStatus::invalid_bounds);
  ASSERT_GT(p.P.nonZeros(), 10);
  const SparseMatrix P2 = sparse(Eigen::MatrixXd::Identity(10, 10));  // another pattern
  EXPECT_EQ(solver.update_P_values(P2), UpdateStatus::pattern_mismatch);
  SparseMatrix A2(12, 11);
  EXPECT_EQ(solver.update_A_values(A2), UpdateStatus::dimension_mismatch);
}

TEST(QpSolver, IndefiniteObjectiveIsNonConvex) {
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(3, 3);
  P(1, 1) = -2.0;
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(3, 3);
  Solver solver;
  const SparseMatrix P_full = sparse(P);
  const SparseMatrix P_upper = P_full.triangularView<Eigen::Upper>();
  solver.setup(P_upper, Eigen::Vector3d(1, 1, 1), sparse(A),
               Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(solver.solve().status, Status::non_convex);
}

TEST(QpSolver, NonSymmetricFullPIsNonConvex) {
  Eigen::MatrixXd P(2, 2);
  P << 2, 1, 0.5, 2;
  Solver solver;
  solver.setup(sparse(P), Eigen::Vector2d(1, 1), sparse(Eigen::Matrix2d::Identity()), Eigen::Vector2d(-1, -1),
               Eigen::Vector2d(1, 1));
  EXPECT_EQ(solver.solve().status, Status::non_convex);
}

TEST(QpSolver, IterationAndTimeLimits) {
  const Problem p = random_qp(30, 40, 6);
  Settings s;
  s.max_iter = 3;
  s.eps_abs = s.eps_rel = 1e-9;
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u, s);
  const Result& r = solver.solve();
  EXPECT_EQ(r.status, Status::max_iterations);
  EXPECT_EQ(r.iterations, 3);
  s.max_iter = 1000000;
  s.time_limit = 1e-9;
  solver.update_settings(s);
  solver.cold_start();
  const Result& r2 = solver.solve();
  EXPECT_EQ(r2.status, Status::time_limit);
  EXPECT_EQ(r2.iterations, 1);
}

TEST(QpSolver, CombinedMatrixUpdateEqualsSeparateUpdates) {
  const Problem p = random_qp(15, 20, 51);
  SparseMatrix P2 = p.P * 0.5, A2 = p.A * 2.0;
  P2.makeCompressed();
  A2.makeCompressed();
  Settings s;
  s.polish = true;
  Solver a, b;
  a.setup(p.P, p.q, p.A, p.l, p.u, s);
  b.setup(p.P, p.q, p.A, p.l, p.u, s);
  ASSERT_EQ(a.update_P_A_values(P2, A2), UpdateStatus::ok);
  ASSERT_EQ(b.update_P_values(P2), UpdateStatus::ok);
  ASSERT_EQ(b.update_A_values(A2), UpdateStatus::ok);
  const Result ra = a.solve();
  const Result& rb = b.solve();
  ASSERT_EQ(ra.status, Status::solved);
  EXPECT_EQ(ra.iterations, rb.iterations);
  EXPECT_LT((ra.x - rb.x).lpNorm<Eigen::Infinity>(), 1e-12);
  EXPECT_EQ(a.update_P_A_values(P2, SparseMatrix(20, 15)), UpdateStatus::pattern_mismatch);
}

TEST(QpSolver, SettingsThatShapeTheFactorizationCannotChangeAfterSetup) {
  const Problem p = random_qp(5, 5, 1);
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u);
  Settings s = solver.settings();
  s.eps_abs = 1e-6;
  s.polish = true;
  EXPECT_NO_THROW(solver.update_settings(s));
  EXPECT_EQ(solver.settings().eps_abs, 1e-6);
  s.sigma = 1e-3;
  EXPECT_THROW(solver.update_settings(s), InputError);
  s = solver.settings();
  s.alpha = 3.0;
  EXPECT_THROW(solver.update_settings(s), InputError);
}

TEST(QpSolver, BadSettingsAreRejected) {
  const Problem p = random_qp(5, 5, 1);
  auto rejects = [&](auto change, const char* field) {
    Settings s;
    change(s);
    Solver solver;
    try {
      solver.setup(p.P, p.q, p.A, p.l, p.u, s);
      ADD_FAILURE() << field << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), field);
      EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
    }
  };
  rejects([](Settings& s) { s.rho = 0.0; }, "rho");
  rejects([](Settings& s) { s.rho = -1.0; }, "rho");
  rejects([](Settings& s) { s.sigma = 0.0; }, "sigma");
  rejects([](Settings& s) { s.alpha = 0.0; }, "alpha");
  rejects([](Settings& s) { s.alpha = 2.0; }, "alpha");
  rejects([](Settings& s) { s.max_iter = 0; }, "max_iter");
  rejects([](Settings& s) { s.eps_abs = -1e-3; }, "eps_abs");
  rejects([](Settings& s) { s.eps_abs = 0.0; s.eps_rel = 0.0; }, "eps_abs");
  rejects([](Settings& s) { s.eps_prim_inf = 0.0; }, "eps_prim_inf");
  rejects([](Settings& s) { s.eps_dual_inf = 0.0; }, "eps_dual_inf");
  rejects([](Settings& s) { s.scaling = -1; }, "scaling");
  rejects([](Settings& s) { s.adaptive_rho_interval = 0; }, "adaptive_rho_interval");
  rejects([](Settings& s) { s.adaptive_rho_tolerance = 0.5; }, "adaptive_rho_tolerance");
  rejects([](Settings& s) { s.delta = 0.0; }, "delta");
  rejects([](Settings& s) { s.polish_refine_iter = -1; }, "polish_refine_iter");
  rejects([](Settings& s) { s.time_limit = -1.0; }, "time_limit");
  rejects([](Settings& s) { s.rho_max = 1e-7; }, "rho_max");
  rejects([](Settings& s) { s.check_termination = -1; }, "check_termination");
  rejects([](Settings& s) { s.check_termination_from = -1; }, "check_termination_from");
  rejects([](Settings& s) { s.equilibrate_interval = 0; }, "equilibrate_interval");
  EXPECT_NO_THROW(Settings{}.validate());
}

TEST(QpSolver, BadDataIsRejectedAtSetup) {
  const Problem p = random_qp(5, 5, 1);
  Solver solver;
  EXPECT_THROW(solver.setup(p.P, Eigen::VectorXd::Zero(4), p.A, p.l, p.u), InputError);
  Eigen::VectorXd l = p.l;
  l[0] = p.u[0] + 1.0;
  EXPECT_THROW(solver.setup(p.P, p.q, p.A, l, p.u), InputError);
  EXPECT_THROW(solver.setup(p.P, p.q, p.A, p.l.head(4), p.u), InputError);
  EXPECT_FALSE(solver.is_set_up());
}

}  // namespace
}  // namespace pinnpc::qp
