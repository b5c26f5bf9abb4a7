// The per-tick calls of the locomotion layer allocate nothing: a test_support::AllocationCounter
// counts heap allocations while a tick loop of the whole layer runs.
#include <gtest/gtest.h>

#include <functional>
#include <vector>

#include "common/rotation.hpp"
#include "locomotion/foothold_planner.hpp"
#include "locomotion/gait_scheduler.hpp"
#include "locomotion/leg_controller.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "locomotion/swing_trajectory.hpp"
#include "support/alloc_counter.hpp"
#include "zero_measurement.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
long count_allocations(const std::function<void()>& f) {
  test_support::AllocationCounter counter;
  f();
  return counter.count();
}
}  // namespace

TEST(Allocations, CounterSeesAllocations) {
  std::vector<int>* v = nullptr;
  const long n = count_allocations([&] { v = new std::vector<int>(100); });
  delete v;
  EXPECT_EQ(n, 2);
}

TEST(Allocations, LocomotionTickAllocatesNothing) {
  // Setup (may allocate).
  GaitSettings gs;
  gs.t_start = 0.2;
  const GaitScheduler gait(gs);
  ReferenceTrajectory ref;
  ref.start(0.2, 0.0, 0.0, 2.95);
  const std::array<Vec3, kNumLegs> hips = {Vec3(0.3, 0.15, 0), Vec3(0.3, -0.15, 0), Vec3(-0.3, 0.15, 0),
                                           Vec3(-0.3, -0.15, 0)};
  const FootholdPlanner planner({}, hips, 0.02);
  std::array<SwingTrajectory, kNumLegs> swing{};
  LegController legs({}, Vec12::Constant(200.0));
  GroundTruthEstimator est;
  ContactSchedule schedule;
  ReferenceHorizon horizon;
  LegCommands cmd;
  Vec12 tau = Vec12::Zero();
  FootVecs r_c = FootVecs::Zero();
  std::array<bool, kNumLegs> was_stance{};
  was_stance.fill(true);

  RobotMeasurement m = test::zero_measurement();
  m.p_WB = Vec3(0.0, 0.0, 0.38);
  m.quat_WB = Quat(rotation_from_rpy(Vec3(0.0, -0.05, 2.95)));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.p_WF[leg] = m.p_WB + rotation_from_rpy(Vec3(0, 0, 2.95)) * hips[leg] - Vec3(0, 0, 0.36);
    m.J_F[leg] << 0.0, 0.3, 0.0, -0.3, 0.0, 0.1, 0.0, 0.0, -1.0;
  }
  est.reset(m);

  auto tick = [&](int i) {
    m.t = 0.001 * i;
    m.p_WB.x() += 0.0002;
    m.v_WB = Vec3(0.2, 0.0, 0.0);
    for (int leg = 0; leg < kNumLegs; ++leg) m.contact[leg] = gait.stance(leg, m.t - 0.003);
    est.update(m);
    const State& x = est.state();
    const State x_ref = ref.at(m.t);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const LegPhase lp = gait.leg_phase(leg, m.t);
      cmd[leg].stance = lp.stance;
      if (lp.stance) {
        cmd[leg].F = Vec3(0.0, 0.0, 120.0);
      } else {
        const Vec3 target = planner.plan(leg, x, x_ref, lp.remaining, gait.stance_duration());
        if (was_stance[leg])
          swing[leg].start(m.p_WF[leg], target, gait.swing_duration());
        else
          swing[leg].set_target(target);
        const SwingPoint sp = swing[leg].evaluate(lp.phase);
        cmd[leg].swing_phase = lp.phase;
        cmd[leg].p_des = sp.p;
        cmd[leg].v_des = sp.v;
        cmd[leg].a_des = sp.a;
      }
      was_stance[leg] = lp.stance;
    }
    legs.step(m, cmd, tau);
    if (i % 10 == 0) {
      gait.contact_schedule(m.t, 0.03, 10, schedule);
      ref.horizon(m.t, 0.03, 10, horizon);
      r_c = foot_vectors(m, Vec3(x.segment<3>(sx::p)));
    }
  };
  for (int i = 0; i < 100; ++i) tick(i);  // warm-up
  const long n = count_allocations([&] {
    for (int i = 100; i < 2100; ++i) tick(i);
  });
  EXPECT_EQ(n, 0);
  // The loop did real work: legs swung and efforts were produced.
  EXPECT_GT(tau.norm(), 0.0);
  EXPECT_GT(r_c.norm(), 0.0);
  EXPECT_EQ(schedule.N, 10);
}
