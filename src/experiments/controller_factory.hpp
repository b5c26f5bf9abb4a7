#pragma once
// Builds the controller a scenario names, with its options.
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "experiments/scenario.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

// The settings a controller starts from:
//   tuned      each controller's tuned defaults (control/tuned_defaults.hpp, docs/tuning.md):
//              every comparison, `pinnpc sim`
//   recording  the settings the shipped dataset was recorded with (datagen; docs/data.md):
//              each controller's untuned in-class settings, and cmpc's footholds not shifted
//              under the payload — so that retuning a comparison does not change the training
//              data of the shipped PINN
enum class ControllerDefaults { tuned, recording };

// `payload_truth` is handed to the controller only when the scenario asks for
// `mass_model: true` (an oracle). Throws InputError("FILE", "controller", …) for a
// controller this build does not provide.
std::unique_ptr<control::Controller> make_controller(const Scenario& scenario, const RobotDescription& robot,
                                                     const sim::PayloadSpec& payload_truth,
                                                     ControllerDefaults defaults = ControllerDefaults::tuned);

}  // namespace pinnpc::experiments
