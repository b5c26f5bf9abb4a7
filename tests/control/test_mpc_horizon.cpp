// take_first_input (control/mpc_horizon.hpp): a usable solve's first input; on a failed solve the
// fallback, the last usable plan shifted to the failure's time (its step ⌊Δt / dt⌋, clamped to the
// horizon), swing legs zeroed; without any plan the previous input held.
#include <gtest/gtest.h>

#include "control/mpc_horizon.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"

using namespace pinnpc;

namespace {

dynamics::SrbParams params() {
  dynamics::SrbParams p;
  p.mass = 50.0;
  p.inertia_B = Vec3(1.4, 3.4, 4.2).asDiagonal();
  return p;
}

void fill(mpc::HorizonData& d, int N) {
  for (int k = 0; k <= N; ++k) {
    d.x_ref[k] = State::Zero();
    d.x_ref[k](2) = 0.38;
  }
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      d.r_c[k].segment<3>(3 * leg) = Vec3(leg < 2 ? 0.3 : -0.3, leg % 2 == 0 ? 0.2 : -0.2, -0.38);
      d.stance[k][leg] = true;
    }
}

}  // namespace

TEST(MpcHorizon, FailedSolveFallsBackToTheShiftedPlan) {
  mpc::MpcSettings s;
  mpc::Mpc mpc(s, std::make_shared<const mpc::ConvexSrbPredictor>(params()));
  fill(mpc.data(), s.horizon);
  Input u = Input::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) u(3 * leg + 2) = 50.0 * kGravity / 4.0;
  const Input held = u;
  double t_plan = -1.0;
  // No plan yet: a failure holds u (all feet in stance).
  EXPECT_FALSE(control::take_first_input(mpc, mpc::MpcStatus::failed, mpc.data(), 1.0, t_plan, u));
  EXPECT_EQ(u, held);
  EXPECT_EQ(t_plan, -1.0);
  State x = mpc.data().x_ref[0];
  x(2) = 0.36;  // below the reference: the plan's forces change along the horizon
  ASSERT_TRUE(mpc::usable(mpc.solve(x, u)));
  EXPECT_TRUE(control::take_first_input(mpc, mpc.status(), mpc.data(), 1.0, t_plan, u));
  EXPECT_EQ(u, mpc.input(0));
  EXPECT_EQ(t_plan, 1.0);
  EXPECT_GT((mpc.input(2) - mpc.input(0)).norm(), 1.0);
  // A failure 0.065 s later: step 2 of that plan (dt 0.03 s); LF now in swing gets zero force.
  mpc.data().stance[0][0] = false;
  EXPECT_FALSE(control::take_first_input(mpc, mpc::MpcStatus::failed, mpc.data(), 1.065, t_plan, u));
  Input expected = mpc.input(2);
  expected.head<3>().setZero();
  EXPECT_EQ(u, expected);
  EXPECT_EQ(t_plan, 1.0);
  // Beyond the horizon: its last step.
  EXPECT_FALSE(control::take_first_input(mpc, mpc::MpcStatus::infeasible, mpc.data(), 5.0, t_plan, u));
  expected = mpc.input(s.horizon - 1);
  expected.head<3>().setZero();
  EXPECT_EQ(u, expected);
}
