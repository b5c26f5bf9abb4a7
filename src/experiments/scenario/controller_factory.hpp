#pragma once
// Builds the controller a scenario names, with its options: a lookup in the controller registry
// (experiments/scenario/controller_registry.hpp) and the steps every controller shares, in the registry's
// one resolution order (defaults → robot scale → robot map tuned gains → scenario gains).
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

// `payload_truth` is handed to the controller only when the scenario asks for
// `mass_model: true` (an oracle). Throws InputError("FILE", "controller", …) for a
// controller this build does not provide.
std::unique_ptr<control::Controller> make_controller(const Scenario& scenario, const RobotDescription& robot,
                                                     const sim::PayloadSpec& payload_truth,
                                                     ControllerDefaults defaults = ControllerDefaults::tuned);

}  // namespace pinnpc::experiments
