#pragma once
// The allocation runs of the payload-identifying controllers (acql, opi-pinnpc), written once:
// every tick from reset through the identification phase, the hand-over and `trot_ticks`
// trotting ticks, with every heap allocation counted (tests/support/alloc_counter.hpp).
#include <cmath>

#include <string>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "control/controller.hpp"
#include "sim/simulator.hpp"
#include "support/alloc_counter.hpp"

namespace pinnpc::test_util {

// The standing robot with 50 kg 5 cm forward of the torso origin (unknown to the controller).
inline void stand_with_50kg_forward(sim::Simulator& s) {
  s.reset_standing(0.5);
  sim::PayloadSpec p;
  p.mass_kg = 50.0;
  p.com_offset_B = Vec3(0.05, 0.0, 0.0);
  s.set_payload(p);
}

// The tracking RMSE over the ticks the controller reports tracking, as the runner computes it:
// position of the base and wrapped roll-pitch-yaw against the telemetry's reference.
class TrackingRmse {
 public:
  void add(const RobotMeasurement& m, const control::ControllerTelemetry& tel) {
    if (!tel.tracking) return;
    sp_ += (m.p_WB - tel.x_ref.segment<3>(sx::p)).squaredNorm();
    so_ += wrap_angles(rpy_from_quat(m.quat_WB) - tel.x_ref.segment<3>(sx::theta)).squaredNorm();
    ++n_;
  }
  double position_m() const { return n_ ? std::sqrt(sp_ / n_) : 0.0; }
  double orientation_rad() const { return n_ ? std::sqrt(so_ / n_) : 0.0; }

 private:
  double sp_ = 0.0, so_ = 0.0;
  long n_ = 0;
};

// The field the InputError thrown by f() names ("none" if f does not throw one).
template <class F>
std::string error_field(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.field();
  }
  return "none";
}

struct HandOverRun {
  long allocations = -1;  // heap allocations over all ticks of the run
  int handover = -1;      // tick at which the controller reported trotting (−1: never)
  int ticks = 0;          // ticks run
};

// Resets `c` on `s`'s measurement and runs it until `trot_ticks` after the hand-over (at most
// 8000 ticks in all). `c`: a controller composing the payload phase (acql, opi-pinnpc).
template <class IdentifyingController>
HandOverRun run_through_hand_over(sim::Simulator& s, IdentifyingController& c, int trot_ticks) {
  c.reset(s.measure());
  HandOverRun r;
  Vec12 tau;
  test_support::AllocationCounter counter;
  for (; r.ticks < 8000; ++r.ticks) {
    c.step(s.measure(), tau);
    s.step(tau);
    if (r.handover < 0 && c.trotting()) r.handover = r.ticks;
    if (r.handover >= 0 && r.ticks >= r.handover + trot_ticks) break;
  }
  r.allocations = counter.count();
  return r;
}

}  // namespace pinnpc::test_util
