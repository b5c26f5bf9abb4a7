#pragma once
// A scenario's run set up: the scenario → simulator conversions, the simulator in its initial
// condition, the OPI phase's settings on the robot and the `identification` block of
// metrics.json — shared by the runner (pinnpc sim), `pinnpc identify`, datagen's episodes, the
// controller factory and adopt's survey.
#include <nlohmann/json.hpp>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/opi_stand_controller.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

// Scenario → simulator conversions.
sim::PayloadSpec payload_spec(const PayloadConfig& p);
sim::SensorNoise sensor_noise(const NoiseConfig& n);
// The simulator settings of a scenario: its terrain (a slope rises along reference.yaw; the
// terrain extends E = clamp(4 + |reference.speed| · duration, 6, 50) m around the start).
sim::SimSettings sim_settings(const Scenario& sc);
// Puts `simulator` in the scenario's initial condition: standing at the reference heading,
// the payload, the sensor noise and the events of the scenario.
void prepare_simulator(const Scenario& sc, sim::Simulator& simulator);
// The OPI phase's settings on `robot`, the one construction `pinnpc identify`, datagen and the
// controllers' payload phase (make_controller) use: the defaults with the phase options of `id`
// (max_time, e_threshold, continuous), the continuous estimate's mass window of one gait period
// (s) and the payload CoM height the offset assumes (offset_z, m, torso frame), then fitted to the
// robot (control::fit_to_robot: the stand gains and the thresholds; nothing changes on Kirin).
control::OpiStandSettings identification_settings(const IdentificationConfig& id, double gait_period, double offset_z,
                                                  const RobotDescription& robot);
// A scenario's: its identification block and gait period, the height 0.
control::OpiStandSettings identification_settings(const Scenario& sc, const RobotDescription& robot);

// The `identification` block of metrics.json: truth (the simulator's payload at the end of
// the run), the controller's estimate and their errors:
//   mass_true_kg, mass_est_kg, mass_error_kg (est − true), mass_error_rel (|error| / true;
//   null for a zero payload), offset_true_m [3], offset_est_m [3], offset_error_xy_m (norm of
//   the x, y error), converged_s (time the estimate settled, e ≤ e_threshold; null if not),
//   done (the phase is over).
nlohmann::json identification_metrics(const sim::PayloadSpec& truth, const control::ControllerTelemetry& tel);

}  // namespace pinnpc::experiments
