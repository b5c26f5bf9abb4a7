// The condensed backend (mpc/condensed_qp.hpp) against the sparse QP on a synthetic trot: the
// same optimum (objective, forces, predicted states) to tight tolerances, its own KKT residuals,
// the sparse QP's rows satisfied by the condensed solution; the QP log's round trip and replay.
#include <gtest/gtest.h>

#include <filesystem>

#include "common/error.hpp"

#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc/qp_log.hpp"
#include "mpc_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

namespace {

// Data of step `step` of a synthetic trot with a payload ramp and effort limits the knees reach.
void fill_step(HorizonData& d, const MpcSettings& s, int step) {
  fill_trot(d, s.horizon, s.dt, 0.01 * step);
  d.payload(0) = 0.5 * step;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    d.efforts.M[leg] = -Mat3::Identity();
    d.efforts.tau_max.segment<3>(3 * leg) = Vec3(300.0, 300.0, 420.0);
  }
}

// The sparse QP's rows at z = [δx; ũ] of an Mpc's solution: the worst bound violation.
double sparse_violation(const Mpc& sparse, const Mpc& other) {
  const int N = sparse.horizon();
  VecX z(sparse.num_variables());
  for (int i = 1; i <= N; ++i) z.segment<12>(sparse.x_index(i)) = other.state(i) - sparse.data().x_ref[i];
  for (int j = 0; j < N; ++j) z.segment<12>(sparse.u_index(j)) = other.input(j) / Mpc::kForceUnit;
  const VecX Az = sparse.A() * z;
  return std::max((sparse.lower() - Az).maxCoeff(), (Az - sparse.upper()).maxCoeff());
}

// Worst differences of the condensed backend `c` from the sparse backend's optimum over 60 steps
// of the trot, and its KKT residuals.
struct Comparison {
  double obj = 0.0, u = 0.0, x = 0.0, prim = 0.0, dual = 0.0, comp = 0.0, sparse_rows = 0.0;
  int effort_active = 0, ipm_solves = 0, active_set_solves = 0, fallbacks = 0, warm = 0;
};

Comparison compare(const MpcSettings& s, const MpcSettings& c) {
  auto predictor = std::make_shared<const ConvexSrbPredictor>(kirin_params());
  Mpc sparse(s, predictor), condensed(c, predictor);
  State x = standing_state();
  x(sx::v + 1) = 0.3;  // a lateral push's velocity
  Input u = weight_split(sparse.data(), 50.0);
  Comparison w;
  for (int step = 0; step < 60; ++step) {
    fill_step(sparse.data(), s, step);
    fill_step(condensed.data(), c, step);
    EXPECT_EQ(sparse.solve(x, u), MpcStatus::solved) << step;
    EXPECT_EQ(condensed.solve(x, u), MpcStatus::solved) << step;
    const CondensedResult& r = condensed.condensed_qp().result();
    const double obj = sparse.qp_result().objective;
    w.obj = std::max(w.obj, std::abs(r.objective - obj) / std::max(1.0, std::abs(obj)));
    for (int j = 0; j < s.horizon; ++j) w.u = std::max(w.u, (condensed.input(j) - sparse.input(j)).cwiseAbs().maxCoeff());
    for (int i = 1; i <= s.horizon; ++i) w.x = std::max(w.x, (condensed.state(i) - sparse.state(i)).cwiseAbs().maxCoeff());
    w.prim = std::max(w.prim, condensed.condensed_qp().kkt_primal());
    w.dual = std::max(w.dual, condensed.condensed_qp().kkt_dual());
    w.comp = std::max(w.comp, condensed.condensed_qp().kkt_complementarity());
    w.sparse_rows = std::max(w.sparse_rows, sparse_violation(sparse, condensed));
    if (r.ipm_iterations > 0) ++w.ipm_solves;
    if (r.active_set_iterations > 0) ++w.active_set_solves;
    if (r.active_set_fallback) ++w.fallbacks;
    if (r.active_set_warm > 0) ++w.warm;
    // 3 variables per stance foot and step: 2 feet in a trot (4 where a step has both pairs).
    EXPECT_GE(r.num_variables, 6 * s.horizon);
    EXPECT_LE(r.num_variables, 6 * s.horizon + 6);
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (!sparse.data().stance[0][leg]) EXPECT_EQ(condensed.input(0).segment<3>(3 * leg).norm(), 0.0);
    const VecX& y = sparse.qp_result().y;
    for (int k = 0; k < sparse.effort_steps(); ++k)
      for (int leg = 0; leg < kNumLegs; ++leg)
        if (std::abs(y[sparse.effort_row(k, leg) + 2]) > 1e-6) ++w.effort_active;
    u = sparse.input(0);
    x = sparse.state(1);
  }
  std::printf("worst: objective %.2e (rel), forces %.2e N, states %.2e, KKT primal %.2e dual %.2e compl %.2e, "
              "sparse rows %.2e; %d interior-point solves\n",
              w.obj, w.u, w.x, w.prim, w.dual, w.comp, w.sparse_rows, w.ipm_solves);
  return w;
}

// The bounds of a solve exact to 1e-9 (ADMM to 1e-9, or the active set): the sparse solver's
// optimum and the condensed problem's KKT residuals (its gradient entries are of order 1e4, the
// free response's weight: 1e-9 of the scales the tolerances use); active effort rows covered.
void expect_at_the_sparse_optimum(const Comparison& w) {
  EXPECT_LE(w.obj, 1e-7);
  EXPECT_LE(w.u, 1e-2);
  EXPECT_LE(w.x, 1e-6);
  EXPECT_LE(w.prim, 1e-8);
  EXPECT_LE(w.dual, 2e-5);
  EXPECT_LE(w.comp, 1e-6);
  EXPECT_LE(w.sparse_rows, 1e-8);
  EXPECT_GT(w.effort_active, 0);
}

}  // namespace

TEST(CondensedQp, AdmmReachesTheSparseOptimumOnATrot) {
  MpcSettings s = tight(MpcSettings{});
  s.qp.polish = false;  // the condensed backend does not polish; the sparse one needs no polish at 1e-9
  MpcSettings c = s;
  c.qp_backend = QpBackend::condensed;
  c.condensed_ipm_iterations = 0;  // ADMM to 1e-9
  const Comparison w = compare(s, c);
  expect_at_the_sparse_optimum(w);
  EXPECT_EQ(w.ipm_solves, 0);
}

TEST(CondensedQp, InteriorPointReachesTheSparseOptimumOnATrot) {
  MpcSettings s = tight(MpcSettings{});
  s.qp.polish = false;
  MpcSettings c = s;
  c.qp_backend = QpBackend::condensed;
  c.qp.eps_abs = c.qp.eps_rel = 1e-7;
  c.condensed_admm_iterations = 1;  // the interior point solves every QP
  c.condensed_ipm_iterations = 100;
  const Comparison w = compare(s, c);
  EXPECT_EQ(w.ipm_solves, 60);
  EXPECT_LE(w.obj, 1e-6);
  EXPECT_LE(w.u, 0.5);
  EXPECT_LE(w.x, 1e-3);
  EXPECT_LE(w.prim, 1e-6);
  EXPECT_LE(w.dual, 1e-2);
  EXPECT_LE(w.comp, 1e-3);
  EXPECT_LE(w.sparse_rows, 1e-6);
}

TEST(CondensedQp, ActiveSetReachesTheSparseOptimumOnATrot) {
  // The dual active set at the MPC's own tolerances (1e-3) against the sparse solver at 1e-9:
  // it is exact to rounding, so it meets the ADMM-to-1e-9 bounds above.
  MpcSettings s = tight(MpcSettings{});
  s.qp.polish = false;
  MpcSettings c = MpcSettings{};
  c.qp_backend = QpBackend::condensed;
  c.condensed_active_set_iterations = 500;
  const Comparison w = compare(s, c);
  expect_at_the_sparse_optimum(w);
  EXPECT_GT(w.active_set_solves, 10);  // constraints were added (not only unconstrained minima)
  EXPECT_GT(w.warm, 10);               // and solves started from the last active set
  EXPECT_EQ(w.fallbacks, 0);
  EXPECT_EQ(w.ipm_solves, 0);
}

TEST(CondensedQp, ActiveSetFallsBackOnAnInfeasibleQp) {
  // Knee limits below what f_z ≥ fz_min needs: no force satisfies the rows. The active set
  // finds that (or spends its budget) and the ADMM path answers as it does without it.
  MpcSettings c;
  c.qp_backend = QpBackend::condensed;
  MpcSettings a = c;
  a.condensed_active_set_iterations = 500;
  auto predictor = std::make_shared<const ConvexSrbPredictor>(kirin_params());
  Mpc plain(c, predictor), with(a, predictor);
  for (Mpc* m : {&plain, &with}) {
    fill_step(m->data(), c, 0);
    for (int leg = 0; leg < kNumLegs; ++leg) m->data().efforts.tau_max.segment<3>(3 * leg) = Vec3(300.0, 300.0, 1.0);
  }
  const State x = standing_state();
  const Input u = weight_split(plain.data(), 50.0);
  const MpcStatus sp = plain.solve(x, u), sw = with.solve(x, u);
  EXPECT_TRUE(with.condensed_qp().result().active_set_fallback);
  EXPECT_LT(with.condensed_qp().result().active_set_iterations, 500);  // found infeasible, not the budget
  EXPECT_EQ(sw, sp);
  EXPECT_NE(sw, MpcStatus::solved);
  EXPECT_EQ(with.condensed_qp().result().ipm_iterations, plain.condensed_qp().result().ipm_iterations);
}

TEST(CondensedQp, DefaultTolerancesTrackTheSparseForces) {
  MpcSettings s;
  MpcSettings c = s;
  c.qp_backend = QpBackend::condensed;
  auto predictor = std::make_shared<const ConvexSrbPredictor>(kirin_params());
  Mpc sparse(s, predictor), condensed(c, predictor), exact(tight(s), predictor);
  State x = standing_state();
  Input u = weight_split(sparse.data(), 50.0);
  double worst_sparse = 0.0, worst_condensed = 0.0;
  for (int step = 0; step < 60; ++step) {
    for (Mpc* m : {&sparse, &condensed, &exact}) fill_step(m->data(), s, step);
    ASSERT_TRUE(usable(sparse.solve(x, u)));
    ASSERT_TRUE(usable(condensed.solve(x, u)));
    ASSERT_EQ(exact.solve(x, u), MpcStatus::solved);
    worst_sparse = std::max(worst_sparse, (sparse.input(0) - exact.input(0)).cwiseAbs().maxCoeff());
    worst_condensed = std::max(worst_condensed, (condensed.input(0) - exact.input(0)).cwiseAbs().maxCoeff());
    u = exact.input(0);
    x = exact.state(1);
  }
  std::printf("first-step force error at eps 1e-3: sparse %.3f N, condensed %.3f N\n", worst_sparse, worst_condensed);
  // ADMM stopped at the same tolerances (the sparse QP's scales) and the interior point after
  // 25 ADMM iterations: measured 6.5 N against the sparse solver's 20 N.
  EXPECT_LE(worst_condensed, worst_sparse);
  EXPECT_GT(worst_sparse, 1.0);  // the comparison is not against an exact solver
}

TEST(CondensedQp, RejectsStateBounds) {
  MpcSettings s;
  s.qp_backend = QpBackend::condensed;
  s.state_bounds = true;
  try {
    s.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "qp_backend");
  }
  QpBackend b = QpBackend::sparse;
  EXPECT_TRUE(parse_qp_backend("condensed", b));
  EXPECT_EQ(b, QpBackend::condensed);
  EXPECT_FALSE(parse_qp_backend("dense", b));
  EXPECT_EQ(qp_backend_name(QpBackend::sparse), "sparse");
}

TEST(MpcQpLog, RoundTripAndExactReplay) {
  MpcSettings s;
  s.condensed_active_set_iterations = 321;  // recorded with the log (the sparse path ignores it)
  auto predictor = std::make_shared<const ConvexSrbPredictor>(kirin_params());
  Mpc mpc(s, predictor);
  QpLog log;
  log.source = "synthetic trot";
  mpc.set_recorder(&log);
  State x = standing_state();
  Input u = weight_split(mpc.data(), 50.0);
  std::vector<int> iterations;
  for (int step = 0; step < 40; ++step) {
    fill_step(mpc.data(), s, step);
    mpc.data().accel_disturbance(2) = -0.5;  // recorded inside the models' c_k
    ASSERT_TRUE(usable(mpc.solve(x, u)));
    iterations.push_back(mpc.qp_result().iterations);
    u = mpc.input(0);
    x = mpc.state(1);
  }
  ASSERT_EQ(log.size(), 40);
  const std::string path = (std::filesystem::temp_directory_path() / "pinnpc_test_qp_log.h5").string();
  log.write(path);
  const QpLog back = QpLog::read(path);
  std::filesystem::remove(path);
  EXPECT_EQ(back.source, "synthetic trot");
  ASSERT_EQ(back.size(), 40);
  EXPECT_TRUE(back.first(0));
  EXPECT_FALSE(back.first(1));
  EXPECT_EQ(back.settings().qp.max_iter, s.qp.max_iter);
  EXPECT_EQ(back.settings().condensed_active_set_iterations, s.condensed_active_set_iterations);
  QpLogReplay replay(back, QpBackend::sparse);
  for (int i = 0; i < back.size(); ++i) {
    ASSERT_TRUE(usable(replay.solve(i)));
    EXPECT_EQ(replay.mpc().qp_result().iterations, iterations[i]) << i;
    EXPECT_EQ(back.loop_iterations(i), iterations[i]);
  }
  EXPECT_THROW(QpLog::read("/nonexistent/log.h5"), InputError);
}
