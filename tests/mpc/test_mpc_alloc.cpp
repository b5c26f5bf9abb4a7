// The MPC step (data update, linearization, QP update and solve; effort rows included) allocates
// nothing after setup (both QP backends): a test_support::AllocationCounter counts heap allocations over a trot of solves.
#include <gtest/gtest.h>

#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc_test_util.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

TEST(MpcAllocations, SolveAllocatesNothingAfterSetup) {
  // sparse, sparse with state bounds, condensed (ADMM and the interior point), condensed with the
  // dual active set
  for (int variant = 0; variant < 4; ++variant) {
    const bool state_bounds = variant == 1;
    MpcSettings s;
    s.state_bounds = state_bounds;
    if (variant >= 2) s.qp_backend = QpBackend::condensed;
    s.condensed_active_set_iterations = variant == 3 ? 500 : 0;
    s.x_max(sx::p + 2) = 0.5;
    Mpc mpc(s, std::make_shared<const ConvexSrbPredictor>(kirin_params()));
    State x = standing_state();
    fill_trot(mpc.data(), s.horizon, s.dt, 0.0);
    // Effort rows with finite limits (the knees' active while the payload grows).
    for (int leg = 0; leg < kNumLegs; ++leg) {
      mpc.data().efforts.M[leg] = -Mat3::Identity();
      mpc.data().efforts.tau_max.segment<3>(3 * leg) = Vec3(300.0, 300.0, 400.0);
    }
    Input u = weight_split(mpc.data(), 50.0);
    int usable_count = 0, active_set_solved = 0, active_set_added = 0;
    test_support::AllocationCounter counter;
    for (int step = 0; step < 100; ++step) {
      fill_trot(mpc.data(), s.horizon, s.dt, 0.01 * step);
      mpc.data().payload(0) = 0.1 * step;
      const MpcStatus st = mpc.solve(x, u);
      if (variant == 3 && !mpc.condensed_qp().result().active_set_fallback) {
        ++active_set_solved;
        if (mpc.condensed_qp().result().active_set_iterations > 0) ++active_set_added;
      }
      if (usable(st)) {
        ++usable_count;
        u = mpc.input(0);
        x = mpc.state(1);
      }
    }
    EXPECT_EQ(counter.count(), 0) << "variant " << variant;
    EXPECT_EQ(usable_count, 100);
    if (variant == 3) {  // every solve by the active set (no fallback), some with constraints added
      EXPECT_EQ(active_set_solved, 100);
      EXPECT_GT(active_set_added, 0);
    }
  }
}
