#pragma once
// The payload-change runs of the continuously identifying controllers (acql, opi-pinnpc),
// written once: the standing robot with one payload, identification (≤ 3 s) and the trot with
// identification continuous, the payload replaced at `change_s` (a simulator payload event), the
// run to `duration_s`; what the closed-loop tests assert (docs/ident.md "Continuous
// identification during the trot").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "common/types.hpp"
#include "control/controller.hpp"
#include "closed_loop/loop.hpp"
#include "hand_over_run.hpp"
#include "sim/simulator.hpp"
#include "support/robot_fixture.hpp"

namespace pinnpc::test_util {

struct PayloadChangeCase {
  double mass_before_kg = 0.0;
  Vec3 offset_before_B = Vec3::Zero();  // m, torso frame
  double mass_after_kg = 0.0;
  Vec3 offset_after_B = Vec3::Zero();
};

struct PayloadChangeRun {
  bool fell = false;
  // s after the change from which |m̂_p − m_p| ≤ 5 % m_p holds at every tick to the end;
  // < 0: it never does (out of the band at the last tick).
  double mass_within_s = -1.0;
  double change_detected_s = -1.0;      // s (absolute), the identifier's detection; < 0 none
  double mass_end_kg = 0.0;             // m̂_p at the last tick
  double offset_error_end_m = 0.0;      // |offset estimate − truth| (x, y) at the last tick
  double rmse_pos_before = 0.0, rmse_ori_before = 0.0;  // m, rad: tracked ticks before the change
  double rmse_pos_after = 0.0, rmse_ori_after = 0.0;    // m, rad: tracked ticks from the change on
};

// Runs `c` (AcqlController or OpiPinnpcController, identification continuous) on `rig` (standing with
// the case's first payload) for `duration_s`, the payload becoming the case's second at
// `change_s`. `on_tick` (optional) sees every tick after the controller's step.
template <class IdentifyingController>
PayloadChangeRun run_payload_change(test_support::Robot& rig, IdentifyingController& c,
                                           const PayloadChangeCase& pc, double change_s, double duration_s,
                                           const std::function<void(const closed_loop::LoopTick&)>& on_tick = {}) {
  sim::PayloadSpec after;
  after.mass_kg = pc.mass_after_kg;
  after.com_offset_B = pc.offset_after_B;
  rig.sim.set_events({}, {{change_s, after}});
  TrackingRmse before_rmse, after_rmse;
  double last_out = -1.0;  // s, the last tick after the change out of the 5 % band
  double last_t = 0.0;
  const auto observe = [&](closed_loop::LoopTick& t) {
    const RobotMeasurement& m = t.m;
    last_t = m.t;
    if (m.t < change_s - 0.5e-3) {
      before_rmse.add(m, t.telemetry);
    } else {
      after_rmse.add(m, t.telemetry);
      if (std::abs(t.telemetry.mass_est_kg - pc.mass_after_kg) > 0.05 * pc.mass_after_kg) last_out = m.t;
    }
    if (on_tick) on_tick(t);
    return closed_loop::LoopControl::next;
  };
  PayloadChangeRun r;
  r.fell = rig.run(c, duration_s, observe, test_support::torso_or_height_fall()).fell;
  const control::ControllerTelemetry& tel = c.telemetry();
  if (last_out < 0.0)
    r.mass_within_s = 0.0;
  else if (last_out < last_t - 0.5e-3)
    r.mass_within_s = last_out + 1e-3 - change_s;  // the next tick is inside
  r.change_detected_s = c.payload_phase().identifier().change_time();
  r.mass_end_kg = tel.mass_est_kg;
  r.offset_error_end_m = (tel.offset_est_m - pc.offset_after_B).head<2>().norm();
  r.rmse_pos_before = before_rmse.position_m();
  r.rmse_ori_before = before_rmse.orientation_rad();
  r.rmse_pos_after = after_rmse.position_m();
  r.rmse_ori_after = after_rmse.orientation_rad();
  return r;
}

// What every controller's payload-change test prints and asserts: no fall; the mass within 5 %
// within 2 s of the change `change_s` and from then on; the change detected within 0.5 s; the
// offset within 5 mm at the end.
inline void print_and_expect_followed(const char* name, const PayloadChangeCase& pc, const PayloadChangeRun& r,
                                      double change_s) {
  std::printf("%s %g -> %g kg: within 5 %% after %.3f s (change detected at %.3f s), m_p %.2f kg, offset error "
              "%.2f mm; rmse before %.2f mm %.2f mrad, after %.2f mm %.2f mrad\n",
              name, pc.mass_before_kg, pc.mass_after_kg, r.mass_within_s, r.change_detected_s, r.mass_end_kg,
              1e3 * r.offset_error_end_m, 1e3 * r.rmse_pos_before, 1e3 * r.rmse_ori_before, 1e3 * r.rmse_pos_after,
              1e3 * r.rmse_ori_after);
  EXPECT_FALSE(r.fell) << name << " " << pc.mass_after_kg;
  EXPECT_GE(r.mass_within_s, 0.0) << name << " " << pc.mass_after_kg;
  EXPECT_LE(r.mass_within_s, 2.0) << name << " " << pc.mass_after_kg;
  EXPECT_GT(r.change_detected_s, change_s) << name << " " << pc.mass_after_kg;
  EXPECT_LT(r.change_detected_s, change_s + 0.5) << name << " " << pc.mass_after_kg;
  EXPECT_LT(r.offset_error_end_m, 0.005) << name << " " << pc.mass_after_kg;
}

// The two changes of the issue: 50 kg 5 cm forward → 100 kg at (−0.03, 0.02) m (mass doubled,
// CoM moved), and 100 kg centred → 25 kg centred.
inline const PayloadChangeCase kChangeUp{50.0, Vec3(0.05, 0.0, 0.0), 100.0, Vec3(-0.03, 0.02, 0.0)};
inline const PayloadChangeCase kChangeDown{100.0, Vec3::Zero(), 25.0, Vec3::Zero()};

}  // namespace pinnpc::test_util
