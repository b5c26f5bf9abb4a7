#pragma once
// Builds the controller a scenario names, with its options.
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "experiments/scenario.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

// `payload_truth` is handed to the controller only when the scenario asks for
// `mass_model: true` (an oracle). Throws InputError("FILE", "controller", …) for a
// controller this build does not provide.
std::unique_ptr<control::Controller> make_controller(const Scenario& scenario, const RobotDescription& robot,
                                                     const sim::PayloadSpec& payload_truth);

}  // namespace pinnpc::experiments
