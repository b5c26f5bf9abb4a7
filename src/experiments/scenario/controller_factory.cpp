#include "experiments/scenario/controller_factory.hpp"

#include "common/error.hpp"
#include "control/robot_scale.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/scenario/controller_recipe.hpp"
#include "experiments/scenario/setup.hpp"

namespace pinnpc::experiments {

namespace {

// The scenario's gait (its per-gait locomotion departures: control::set_gait) and reference,
// as every locomotion controller takes them.
locomotion::GaitSettings gait_of(const Scenario& sc) {
  locomotion::GaitSettings g;
  g.type = locomotion::gait_type_from_string(sc.gait.type).value_or(locomotion::GaitType::trot);  // parse-checked
  g.period = sc.gait.period;
  g.duty = sc.gait.duty;
  return g;
}

locomotion::ReferenceSettings reference_of(const Scenario& sc) {
  locomotion::ReferenceSettings r;
  r.speed = sc.reference.speed;
  r.height = sc.reference.height;
  r.pitch = sc.reference.pitch;
  r.roll = sc.reference.roll;
  r.ramp_time = sc.reference.ramp_time;
  r.speed_changes = sc.reference.speed_changes;
  return r;
}

// The scenario's state estimator: the filter's code defaults, with the robot's calibration (its
// map's `estimator:`, none on Kirin) over them; the scenario picks the kind.
locomotion::EstimatorSettings estimator_of(const Scenario& sc, const RobotDescription& robot) {
  locomotion::EstimatorSettings e;
  e.kind = sc.estimator == "kf" ? locomotion::EstimatorKind::kf : locomotion::EstimatorKind::ground_truth;
  locomotion::apply_calibration(robot.estimator, e.kf);
  return e;
}

// The scenario's payload knowledge and identification phase.
control::IdentifyThenTrotSettings payload_of(const Scenario& sc, const RobotDescription& robot) {
  control::IdentifyThenTrotSettings p;
  p.knowledge = knowledge_of(sc.controller.mass_model);
  p.identify = sc.identification.enabled;
  p.identification = identification_settings(sc, robot);  // fitted to the robot
  if (sc.controller.payload_model)
    dynamics::parse_payload_model(*sc.controller.payload_model, p.payload_model);  // checked by the parser
  return p;
}

// The multipliers tuned on this robot for the scenario's variant (1 where none).
control::GainMultipliers robot_tuned_gains(const Scenario& sc, const RobotDescription& robot) {
  control::GainMultipliers g;
  const ControllerVariant* v = variant_of(sc.controller);
  if (!v) return g;
  const auto it = robot.tuned_gains.find(v->name);
  if (it == robot.tuned_gains.end()) return g;
  for (const auto& [k, value] : it->second)
    if (double* f = control::gain_field(g, k)) *f = value;  // names checked by the robot map
  return g;
}

}  // namespace

std::unique_ptr<control::Controller> make_controller(const Scenario& sc, const RobotDescription& robot,
                                                     const sim::PayloadSpec& payload_truth, ControllerDefaults defaults) {
  const ControllerEntry* entry = find_controller(sc.controller.name);
  if (!entry)
    throw InputError(sc.file, "controller", "controller '" + sc.controller.name + "' is not available in this build");
  // 1. defaults: the controller's tuned (or recording) settings, the scenario's payload phase and gait
  const std::unique_ptr<ControllerRecipe> recipe = entry->recipe(defaults, sc.controller);
  // 2. robot scale: every default was tuned on Kirin; on another robot its dimensional ones are
  // scaled to it (control/robot_scale.hpp; on Kirin nothing changes). Then the scenario's own
  // options (as given), estimator and reference.
  const control::RobotScale k = control::RobotScale::of(robot);
  if (control::IdentifyThenTrotSettings* p = recipe->payload()) *p = payload_of(sc, robot);
  control::LocomotionAssemblySettings* legs = recipe->locomotion();
  if (legs) {
    control::set_gait(*legs, gait_of(sc));
    control::fit_to_robot(*legs, k);
  }
  recipe->fit(k);
  recipe->configure(sc.controller);
  if (sc.controller.qp_backend) recipe->mpc()->qp_backend = *sc.controller.qp_backend;
  if (sc.controller.mpc_time_limit_ms) recipe->mpc()->qp.time_limit = 1e-3 * *sc.controller.mpc_time_limit_ms;
  if (sc.controller.mpc_tolerance) recipe->mpc()->qp.eps_abs = recipe->mpc()->qp.eps_rel = *sc.controller.mpc_tolerance;
  if (sc.controller.friction) recipe->set_friction(*sc.controller.friction);
  if (legs) {
    legs->estimator = estimator_of(sc, robot);
    *recipe->reference() = reference_of(sc);
  }
  // 3. the robot map's multipliers for the variant (1 on Kirin), 4. the scenario's `gains:`
  recipe->scale(robot_tuned_gains(sc, robot));
  recipe->scale(sc.controller.gains);
  const bool oracle = sc.controller.mass_model == MassModel::True;
  return recipe->build(sc, robot, oracle ? &payload_truth : nullptr);
}

}  // namespace pinnpc::experiments
