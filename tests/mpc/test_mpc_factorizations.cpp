// The QP update of an MPC step costs one KKT factorization: the new A values (the predictor's
// affine models) and the bounds of a new contact schedule (rows switching between equality and
// inequality) are factored together at the solve (plus ρ updates, if ADMM adapts ρ). The
// solution is that of a fresh solver set up on the same QP.
#include <gtest/gtest.h>

#include "mpc/mpc.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "mpc_test_util.hpp"
#include "qp/solver.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

TEST(MpcFactorizations, OneKktFactorizationPerUpdateAndTheSolutionOfAFreshSetup) {
  const MpcSettings s;
  const auto pred = std::make_shared<const SrbRk4Predictor>(kirin_params());
  Mpc mpc(s, pred);
  State x = standing_state();
  fill_trot(mpc.data(), s.horizon, s.dt, 0.0);
  Input u = weight_split(mpc.data(), 50.0);
  int type_changes = 0;
  std::array<bool, kNumLegs> stance_prev = mpc.data().stance[s.horizon - 1];
  for (int step = 0; step < 60; ++step) {
    fill_trot(mpc.data(), s.horizon, s.dt, 0.01 * step);
    if (mpc.data().stance[s.horizon - 1] != stance_prev) ++type_changes;
    stance_prev = mpc.data().stance[s.horizon - 1];
    ASSERT_TRUE(usable(mpc.solve(x, u))) << step;
    const MpcStepTimes& t = mpc.step_times();
    const qp::Result& r = mpc.qp_result();
    EXPECT_EQ(t.factorizations, 1 + r.rho_updates) << step;
    EXPECT_EQ(t.qp_iterations, r.iterations);
    EXPECT_GE(t.linearize_ms, 0.0);
    EXPECT_GE(t.build_ms, 0.0);
    EXPECT_GE(t.qp_update_ms, 0.0);
    EXPECT_GE(t.qp_solve_ms, 0.0);
    if (step % 10 == 5) {
      // A fresh solver on the step's QP, solved tightly: the MPC's warm-started solution is the
      // optimum to the MPC's tolerances (eps 1e-3; forces in units of 100 N).
      qp::Settings tight_qp = s.qp;
      tight_qp.eps_abs = tight_qp.eps_rel = 1e-8;
      tight_qp.max_iter = 200000;
      tight_qp.scaling = 10;
      qp::Solver fresh;
      fresh.setup(mpc.P(), mpc.q(), mpc.A(), mpc.lower(), mpc.upper(), tight_qp);
      const qp::Result& rf = fresh.solve();
      ASSERT_EQ(rf.status, qp::Status::solved) << step;
      EXPECT_LT((rf.x - r.x).lpNorm<Eigen::Infinity>(), 0.05) << step;
      EXPECT_NEAR(rf.objective, r.objective, 1e-3 * std::abs(rf.objective) + 1e-2) << step;
    }
    u = mpc.input(0);
    x = mpc.state(1);
  }
  EXPECT_GT(type_changes, 0);  // the schedule did switch rows between equality and inequality
}
