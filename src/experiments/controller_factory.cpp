#include "experiments/controller_factory.hpp"

#include <cmath>

#include "common/error.hpp"
#include "control/acql_controller.hpp"
#include "control/cmpc_controller.hpp"
#include "control/l1_mpc_controller.hpp"
#include "control/opi_pinnpc_controller.hpp"
#include "control/robot_scale.hpp"
#include "dynamics/srb_params.hpp"
#include "mpc/pinn_predictor.hpp"
#include "pinn/pinn_model.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "control/stand_controller.hpp"
#include "control/tuned_defaults.hpp"
#include "experiments/identify.hpp"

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

control::PayloadKnowledge knowledge_of(ControllerConfig::MassModel m) {
  switch (m) {
    case ControllerConfig::MassModel::Identified: return control::PayloadKnowledge::identified;
    case ControllerConfig::MassModel::True: return control::PayloadKnowledge::oracle;
    default: return control::PayloadKnowledge::none;
  }
}

// The scenario's payload knowledge and identification phase.
control::IdentifyThenTrotSettings payload_of(const Scenario& sc, const control::RobotScale& k) {
  control::IdentifyThenTrotSettings p;
  p.knowledge = knowledge_of(sc.controller.mass_model);
  p.identify = sc.identification.enabled;
  p.identification = identification_settings(sc);
  control::fit_to_robot(p.identification, k);
  if (sc.controller.payload_model)
    dynamics::parse_payload_model(*sc.controller.payload_model, p.payload_model);  // checked by the parser
  return p;
}

// The controller variant's name as the robot map's `tuned_gains` (and scripts/cases.py) name it.
std::string variant_of(const Scenario& sc) {
  const std::string& n = sc.controller.name;
  if (n == "cmpc") {
    switch (sc.controller.mass_model) {
      case ControllerConfig::MassModel::Identified: return "opi-cmpc";
      case ControllerConfig::MassModel::True: return "cmpc-true";
      default: return "cmpc";
    }
  }
  if (n == "opi-pinnpc") return sc.controller.predictor == "srb-rk4" ? "opi-srb" : "opi-pinnpc";
  return n;
}

// The model's physics is its robot's: another robot's PINN (its SRB mass more than 1 % off the
// robot's) would predict another body.
void require_robots_model(const Scenario& sc, const RobotDescription& robot, const pinn::PinnModel& model) {
  const double robot_mass = dynamics::srb_params_from_robot(robot).mass, model_mass = model.file().srb.mass;
  if (!(std::abs(model_mass - robot_mass) <= 0.01 * robot_mass))
    throw InputError(sc.file, "controller.model",
                     "expected a PINN of the robot " + sc.robot + " (SRB mass " + format_value(robot_mass) +
                         " kg), got one trained for a robot of " + format_value(model_mass) + " kg (" +
                         sc.controller.model + ")");
}

// The multipliers tuned on this robot for the scenario's variant (1 where none).
control::GainMultipliers robot_tuned_gains(const Scenario& sc, const RobotDescription& robot) {
  control::GainMultipliers g;
  const auto it = robot.tuned_gains.find(variant_of(sc));
  if (it == robot.tuned_gains.end()) return g;
  for (const auto& [k, v] : it->second)
    if (double* f = control::gain_field(g, k)) *f = v;  // names checked by the robot map
  return g;
}

}  // namespace

std::unique_ptr<control::Controller> make_controller(const Scenario& sc, const RobotDescription& robot,
                                                     const sim::PayloadSpec& payload_truth, ControllerDefaults defaults) {
  const bool tuned = defaults == ControllerDefaults::tuned;
  const bool oracle = sc.controller.mass_model == ControllerConfig::MassModel::True;
  const control::GainMultipliers& gains = sc.controller.gains;
  // Every default was tuned on Kirin: on another robot its dimensional ones are scaled to it
  // (control/robot_scale.hpp; on Kirin nothing changes).
  const control::RobotScale k = control::RobotScale::of(robot);
  const control::GainMultipliers robot_gains = robot_tuned_gains(sc, robot);  // 1 on Kirin
  if (sc.controller.name == "stand") {
    control::StandSettings s;
    control::fit_to_robot(s, k);
    s.mass_model = oracle;
    auto c = std::make_unique<control::StandController>(robot, s);
    if (oracle) c->set_payload_mass(payload_truth.mass_kg);
    return c;
  }
  if (sc.controller.name == "cmpc") {
    control::CmpcSettings s;
    if (tuned) {
      s = control::default_cmpc_settings(knowledge_of(sc.controller.mass_model));
    } else {
      s.locomotion.com_footholds = false;
    }
    s.payload = payload_of(sc, k);
    control::set_gait(s.locomotion, gait_of(sc));
    control::fit_to_robot(s.locomotion, k);
    control::fit_to_robot(s.mpc, k);
    s.locomotion.estimator = estimator_of(sc, robot);
    s.reference = reference_of(sc);
    control::scale_mpc_weights(s.mpc, robot_gains);
    control::scale_mpc_weights(s.mpc, gains);
    auto c = std::make_unique<control::CmpcController>(robot, s);
    if (oracle) c->set_payload(payload_truth.mass_kg, payload_truth.com_offset_B);
    return c;
  }
  if (sc.controller.name == "acql") {
    control::AcqlSettings s = tuned ? control::default_acql_settings() : control::AcqlSettings{};
    s.payload = payload_of(sc, k);
    control::set_gait(s.locomotion, gait_of(sc));
    control::fit_to_robot(s.locomotion, k);
    control::fit_to_robot(s.pid, k);
    control::fit_to_robot(s.qp, k);
    s.locomotion.estimator = estimator_of(sc, robot);
    s.reference = reference_of(sc);
    control::scale_pid_gains(s.pid, robot_gains);
    control::scale_pid_gains(s.pid, gains);
    auto c = std::make_unique<control::AcqlController>(robot, s);
    if (oracle) c->set_payload(payload_truth.mass_kg, payload_truth.com_offset_B);
    return c;
  }
  if (sc.controller.name == "l1-mpc") {
    control::L1MpcSettings s = tuned ? control::default_l1_mpc_settings() : control::L1MpcSettings{};
    control::set_gait(s.locomotion, gait_of(sc));
    control::fit_to_robot(s.locomotion, k);
    control::fit_to_robot(s.mpc, k);
    s.locomotion.estimator = estimator_of(sc, robot);
    s.reference = reference_of(sc);
    control::scale_mpc_weights(s.mpc, robot_gains);
    control::scale_l1_gains(s.adaptation, robot_gains);
    control::scale_mpc_weights(s.mpc, gains);
    control::scale_l1_gains(s.adaptation, gains);
    return std::make_unique<control::L1MpcController>(robot, s);
  }
  if (sc.controller.name == "opi-pinnpc") {
    const bool srb = sc.controller.predictor == "srb-rk4";
    control::OpiPinnpcSettings s =
        tuned ? control::default_opi_pinnpc_settings(srb ? control::NmpcModel::srb_rk4 : control::NmpcModel::pinn)
              : control::OpiPinnpcSettings{};
    s.payload = payload_of(sc, k);
    s.sqp_iterations = sc.controller.sqp_iterations;
    s.adaptation = sc.controller.adaptation == "rls" ? control::Adaptation::rls : control::Adaptation::none;
    s.residual = sc.controller.residual;
    s.composite = sc.controller.composite == "nmpc"      ? control::Composite::nmpc
                  : sc.controller.composite == "nmpc+qp" ? control::Composite::nmpc_qp
                                                         : control::Composite::nmpc_pid_qp;
    control::set_gait(s.locomotion, gait_of(sc));
    control::fit_to_robot(s.locomotion, k);
    control::fit_to_robot(s.mpc, k);
    control::fit_to_robot(s.pid, k);
    control::fit_to_robot(s.qp, k);
    if (sc.controller.step_weight) s.mpc.step_weight = *sc.controller.step_weight;  // as given, the robot's units
    s.locomotion.estimator = estimator_of(sc, robot);
    s.reference = reference_of(sc);
    control::scale_mpc_weights(s.mpc, robot_gains);
    control::scale_pid_gains(s.pid, robot_gains);
    control::scale_mpc_weights(s.mpc, gains);
    control::scale_pid_gains(s.pid, gains);
    std::shared_ptr<const mpc::Predictor> predictor;
    if (srb) {
      predictor = std::make_shared<const mpc::SrbRk4Predictor>(dynamics::srb_params_from_robot(robot), sc.robot);
    } else {
      auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(sc.controller.model));
      if (s.mpc.dt > model->t_max() + 1e-12)
        throw InputError(sc.file, "controller.model",
                         "expected a PINN trained for the MPC step " + format_value(s.mpc.dt) + " s, got t_max " +
                             format_value(model->t_max()) + " s");
      require_robots_model(sc, robot, *model);
      const bool residual = model->form() == pinn::ModelForm::residual;
      const std::string jac = sc.controller.jacobians.value_or(residual ? "rigid_body" : "network");
      if (jac == "rigid_body" && !residual)
        throw InputError(sc.file, "controller.jacobians",
                         "expected network for the direct-form model " + sc.controller.model +
                             " (rigid_body needs a residual model), got rigid_body");
      const bool float32 = sc.controller.precision == "float32";
      if (float32 && jac != "rigid_body")
        throw InputError(sc.file, "controller.precision",
                         "expected float64 with the network's Jacobians (float32 is the rigid_body path's), got float32");
      predictor = std::make_shared<const mpc::PinnPredictor>(
          std::move(model), jac == "rigid_body" ? mpc::JacobianSource::rigid_body : mpc::JacobianSource::network,
          float32 ? pinn::Precision::float32 : pinn::Precision::float64);
    }
    auto c = std::make_unique<control::OpiPinnpcController>(robot, s, std::move(predictor));
    if (oracle) c->set_payload(payload_truth.mass_kg, payload_truth.com_offset_B);
    return c;
  }
  throw InputError(sc.file, "controller", "controller '" + sc.controller.name + "' is not available in this build");
}

}  // namespace pinnpc::experiments
