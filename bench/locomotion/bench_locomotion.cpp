// Per-tick cost of the locomotion layer: one 1 kHz tick of gait phases, footholds, swing
// references and leg efforts for four legs, and the 100 Hz horizon tables (N = 10).
#include <benchmark/benchmark.h>

#include "common/rotation.hpp"
#include "locomotion/foothold_planner.hpp"
#include "locomotion/gait_scheduler.hpp"
#include "locomotion/leg_controller.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "locomotion/swing_trajectory.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
const std::array<Vec3, kNumLegs> kHips = {Vec3(0.3, 0.15, 0), Vec3(0.3, -0.15, 0), Vec3(-0.3, 0.15, 0),
                                         Vec3(-0.3, -0.15, 0)};

RobotMeasurement standing_measurement() {
  RobotMeasurement m;
  m.p_WB = Vec3(0.0, 0.0, 0.38);
  m.v_WB = Vec3(0.2, 0.0, 0.0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    m.p_WF[leg] = m.p_WB + kHips[leg] - Vec3(0, 0, 0.36);
    m.v_WF[leg].setZero();
    m.J_F[leg] << 0.0, 0.3, 0.0, -0.3, 0.0, 0.1, 0.0, 0.0, -1.0;
  }
  return m;
}
}  // namespace

static void BM_LocomotionTick(benchmark::State& bs) {
  const GaitScheduler gait{};
  ReferenceTrajectory ref;
  const FootholdPlanner planner({}, kHips, 0.02);
  std::array<SwingTrajectory, kNumLegs> swing;
  LegController legs({}, Vec12::Constant(200.0));
  GroundTruthEstimator est;
  RobotMeasurement m = standing_measurement();
  est.reset(m);
  LegCommands cmd;
  Vec12 tau;
  std::array<bool, kNumLegs> was_stance{};
  was_stance.fill(true);
  long i = 0;
  for (auto _ : bs) {
    m.t = 0.001 * static_cast<double>(i++ % 100000);
    for (int leg = 0; leg < kNumLegs; ++leg) m.contact[leg] = gait.stance(leg, m.t);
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
    benchmark::DoNotOptimize(tau.data());
  }
}
BENCHMARK(BM_LocomotionTick);

static void BM_HorizonTables(benchmark::State& bs) {
  const GaitScheduler gait{};
  ReferenceTrajectory ref;
  ContactSchedule cs;
  ReferenceHorizon rh;
  double t = 0.0;
  for (auto _ : bs) {
    t += 0.01;
    gait.contact_schedule(t, 0.03, 10, cs);
    ref.horizon(t, 0.03, 10, rh);
    benchmark::DoNotOptimize(cs.stance.data());
    benchmark::DoNotOptimize(rh.x.data());
  }
}
BENCHMARK(BM_HorizonTables);

BENCHMARK_MAIN();
