#pragma once
// The robot of the closed-loop tests: the MuJoCo Kirin standing at a heading with a payload,
// run under a controller with closed_loop::run_loop (the loop of the runner, identify and
// datagen). Link pinnpc_experiments.
#include <limits>
#include <string>

#include "control/controller.hpp"
#include "closed_loop/loop.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::test_support {

inline const std::string kRobotModel = std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml";

// No fall check but the ones run_loop always makes (non-finite state, divergence) and a base
// below z = 0.
inline closed_loop::FallCriteria no_fall_check() {
  closed_loop::FallCriteria f;
  f.height_fraction = 0.0;
  f.max_tilt_rad = std::numeric_limits<double>::infinity();
  f.torso_contact = false;
  return f;
}

// The criteria of the controller tests: torso contact or the base below 0.19 m (half the
// 0.38 m reference height); no tilt limit.
inline closed_loop::FallCriteria torso_or_height_fall() {
  closed_loop::FallCriteria f;
  f.max_tilt_rad = std::numeric_limits<double>::infinity();
  return f;
}

struct Robot {
  sim::Simulator sim;

  // Standing at heading `yaw` (rad) with a payload of `mass_kg` at `com_offset_B` (m, torso).
  explicit Robot(double yaw = 0.0, double mass_kg = 0.0, const Vec3& com_offset_B = Vec3::Zero()) : sim(kRobotModel) {
    sim.reset_standing(yaw);
    sim::PayloadSpec p;
    p.mass_kg = mass_kg;
    p.com_offset_B = com_offset_B;
    sim.set_payload(p);
  }

  // controller.reset, then `duration_s` of closed loop (closed_loop::run_loop).
  closed_loop::LoopResult run(control::Controller& controller, double duration_s,
                              const closed_loop::LoopObserver& observer = {},
                              const closed_loop::FallCriteria& fall = no_fall_check()) {
    return closed_loop::run_loop(sim, controller, duration_s, fall, observer);
  }
};

}  // namespace pinnpc::test_support
