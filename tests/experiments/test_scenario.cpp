#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "experiments/scenario/scenario.hpp"
#include "experiments/scenario/setup.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

const std::string kBase =
    "robot: models/kirin/kirin.xml\n"
    "controller: opi-pinnpc\n"
    "duration: 12.0\n"
    "seed: 1\n"
    "payload: {mass: 50.0, com_offset: [0.0, 0.0, 0.0]}\n"
    "identification: {enabled: true, max_time: 3.0}\n"
    "reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
    "gait: {type: trot, period: 0.4, duty: 0.5}\n"
    "events:\n"
    "  - {time: 6.0, type: push, force: [0, 150, 0], duration: 0.2}\n"
    "  - {time: 8.0, type: payload, mass: 25.0, com_offset: [0, 0, 0]}\n";

std::string replace(std::string s, const std::string& from, const std::string& to) {
  const auto pos = s.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return s.replace(pos, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    parse_scenario(ConfigNode::from_string(text, "s.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Scenario, DesignExampleParses) {
  const Scenario s = parse_scenario(ConfigNode::from_string(kBase, "s.yaml"));
  EXPECT_EQ(s.controller.name, "opi-pinnpc");
  EXPECT_DOUBLE_EQ(s.duration, 12.0);
  EXPECT_DOUBLE_EQ(s.payload.mass_kg, 50.0);
  EXPECT_TRUE(s.identification.enabled);
  EXPECT_DOUBLE_EQ(s.identification.max_time, 3.0);
  EXPECT_DOUBLE_EQ(s.reference.yaw, 2.95);
  EXPECT_DOUBLE_EQ(s.reference.pitch, -0.05);
  EXPECT_EQ(s.gait.type, "trot");
  ASSERT_EQ(s.pushes.size(), 1u);
  EXPECT_EQ(s.pushes[0].force_W, Vec3(0, 150, 0));
  EXPECT_DOUBLE_EQ(s.pushes[0].duration, 0.2);
  ASSERT_EQ(s.payload_events.size(), 1u);
  EXPECT_DOUBLE_EQ(s.payload_events[0].payload.mass_kg, 25.0);
  EXPECT_DOUBLE_EQ(s.payload_events[0].time, 8.0);
  EXPECT_TRUE(std::filesystem::exists(s.robot));
}

TEST(Scenario, ControllerMappingWithOptions) {
  const Scenario s = parse_scenario(ConfigNode::from_string(
      replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, mass_model: true}"), "s.yaml"));
  EXPECT_EQ(s.controller.name, "cmpc");
  EXPECT_EQ(s.controller.mass_model, ControllerConfig::MassModel::True);
}

TEST(Scenario, QpBackendOfAnMpcController) {
  const auto backend_of = [](const std::string& c) {
    return parse_scenario(ConfigNode::from_string(replace(kBase, "controller: opi-pinnpc", "controller: " + c), "s.yaml"))
        .controller.qp_backend;
  };
  EXPECT_FALSE(backend_of("opi-pinnpc").has_value());
  EXPECT_EQ(backend_of("{name: cmpc, qp_backend: condensed}"), mpc::QpBackend::condensed);
  EXPECT_EQ(backend_of("{name: opi-pinnpc, qp_backend: sparse}"), mpc::QpBackend::sparse);
  EXPECT_EQ(backend_of("{name: l1-mpc, qp_backend: condensed}"), mpc::QpBackend::condensed);
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, qp_backend: dense}")),
            "s.yaml: controller.qp_backend: expected sparse or condensed, got 'dense'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, qp_backend: condensed}")),
            "s.yaml: controller.qp_backend: expected no qp_backend for acql (it has no MPC)");
}

TEST(Scenario, MpcTimeLimitOfAnMpcController) {
  const auto limit_of = [](const std::string& c) {
    return parse_scenario(ConfigNode::from_string(replace(kBase, "controller: opi-pinnpc", "controller: " + c), "s.yaml"))
        .controller.mpc_time_limit_ms;
  };
  EXPECT_FALSE(limit_of("cmpc").has_value());
  EXPECT_EQ(limit_of("{name: opi-pinnpc, mpc_time_limit_ms: 0.5}"), 0.5);
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, mpc_time_limit_ms: 1}")),
            "s.yaml: controller.mpc_time_limit_ms: expected no mpc_time_limit_ms for acql (it has no MPC)");
  EXPECT_NE(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, mpc_time_limit_ms: 0}"))
                .find("s.yaml: controller.mpc_time_limit_ms: expected"),
            std::string::npos);
}

TEST(Scenario, MpcToleranceOfAnMpcController) {
  const auto tol_of = [](const std::string& c) {
    return parse_scenario(ConfigNode::from_string(replace(kBase, "controller: opi-pinnpc", "controller: " + c), "s.yaml"))
        .controller.mpc_tolerance;
  };
  EXPECT_FALSE(tol_of("cmpc").has_value());
  EXPECT_EQ(tol_of("{name: l1-mpc, mpc_tolerance: 1.0e-5}"), 1e-5);
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, mpc_tolerance: 1.0e-4}")),
            "s.yaml: controller.mpc_tolerance: expected no mpc_tolerance for acql (it has no MPC)");
  EXPECT_NE(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, mpc_tolerance: 0.5}"))
                .find("s.yaml: controller.mpc_tolerance: expected"),
            std::string::npos);
}

TEST(Scenario, PayloadKnowledgeDefaultsAndGains) {
  auto controller_of = [](const std::string& c) {
    return parse_scenario(ConfigNode::from_string(replace(kBase, "controller: opi-pinnpc", "controller: " + c), "s.yaml"))
        .controller;
  };
  // The paper's controllers identify by default; cmpc and stand know nothing by default.
  EXPECT_EQ(controller_of("acql").mass_model, ControllerConfig::MassModel::Identified);
  EXPECT_EQ(controller_of("{name: opi-pinnpc, predictor: srb-rk4}").mass_model, ControllerConfig::MassModel::Identified);
  EXPECT_EQ(controller_of("cmpc").mass_model, ControllerConfig::MassModel::Nominal);
  EXPECT_EQ(controller_of("{name: cmpc, mass_model: identified}").mass_model, ControllerConfig::MassModel::Identified);
  EXPECT_EQ(controller_of("{name: acql, mass_model: nominal}").mass_model, ControllerConfig::MassModel::Nominal);
  const ControllerConfig g = controller_of("{name: opi-pinnpc, predictor: srb-rk4, step_weight: 0.001, gains: {q_pose: 2, kd: 0.5}}");
  EXPECT_DOUBLE_EQ(*g.step_weight, 1e-3);
  EXPECT_DOUBLE_EQ(g.gains.q_pose, 2.0);
  EXPECT_DOUBLE_EQ(g.gains.kd, 0.5);
  EXPECT_DOUBLE_EQ(g.gains.q_twist, 1.0);
  EXPECT_DOUBLE_EQ(controller_of("{name: acql, gains: {kp: 1.5}}").gains.kp, 1.5);
  EXPECT_EQ(controller_of("{name: opi-pinnpc, predictor: srb-rk4}").composite, "nmpc+pid+qp");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, predictor: srb-rk4, composite: nmpc}").composite, "nmpc");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, predictor: srb-rk4}").pid_target, "plan");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, pid_target: reference}").pid_target, "reference");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, pid_target: plan}").pid_target, "plan");
  EXPECT_DOUBLE_EQ(controller_of("{name: cmpc, gains: {r: 0.25}}").gains.r, 0.25);
  // payload_model: unset means the controller's default (composite, control::IdentifyThenTrotSettings).
  EXPECT_FALSE(controller_of("{name: cmpc}").payload_model.has_value());
  EXPECT_EQ(*controller_of("{name: cmpc, mass_model: identified, payload_model: paper}").payload_model, "paper");
  EXPECT_EQ(*controller_of("{name: acql, payload_model: composite}").payload_model, "composite");
  EXPECT_EQ(*controller_of("{name: opi-pinnpc, payload_model: paper}").payload_model, "paper");
  // jacobians: unset means the model's default (rigid_body for residual models, network else).
  EXPECT_FALSE(controller_of("{name: opi-pinnpc}").jacobians.has_value());
  EXPECT_EQ(*controller_of("{name: opi-pinnpc, jacobians: network}").jacobians, "network");
  EXPECT_EQ(*controller_of("{name: opi-pinnpc, jacobians: rigid_body}").jacobians, "rigid_body");
  EXPECT_EQ(controller_of("{name: opi-pinnpc}").precision, "float64");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, precision: float32}").precision, "float32");
  EXPECT_EQ(controller_of("{name: opi-pinnpc}").sqp_iterations, 1);
  EXPECT_EQ(controller_of("{name: opi-pinnpc, sqp_iterations: 3}").sqp_iterations, 3);
  // adaptation: none by default; rls as a word or a mapping with the residual's settings
  EXPECT_EQ(controller_of("{name: opi-pinnpc}").adaptation, "none");
  EXPECT_EQ(controller_of("{name: opi-pinnpc, adaptation: rls}").adaptation, "rls");
  const ControllerConfig a =
      controller_of("{name: opi-pinnpc, predictor: srb-rk4, adaptation: {type: rls, features: 16, forgetting: 0.99}}");
  EXPECT_EQ(a.adaptation, "rls");
  EXPECT_EQ(a.residual.features, 16);
  EXPECT_DOUBLE_EQ(a.residual.forgetting, 0.99);
  EXPECT_DOUBLE_EQ(a.residual.length_scale, mpc::OnlineResidualSettings{}.length_scale);
  // l1-mpc is told no payload; it takes the MPC's gains and the adaptation's.
  EXPECT_EQ(controller_of("l1-mpc").mass_model, ControllerConfig::MassModel::Nominal);
  const ControllerConfig l1 = controller_of("{name: l1-mpc, mass_model: nominal, gains: {q_pose: 2, omega_c: 0.5, a_m: 3}}");
  EXPECT_EQ(l1.name, "l1-mpc");
  EXPECT_DOUBLE_EQ(l1.gains.q_pose, 2.0);
  EXPECT_DOUBLE_EQ(l1.gains.omega_c, 0.5);
  EXPECT_DOUBLE_EQ(l1.gains.a_m, 3.0);
  EXPECT_DOUBLE_EQ(l1.gains.r, 1.0);
}

TEST(Scenario, BadInputNamesFileAndKey) {
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, adaptation: lms}")),
            "s.yaml: controller.adaptation: expected none or rls, got 'lms'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc",
                             "controller: {name: opi-pinnpc, adaptation: {type: rls, forgetting: 0.5}}")),
            "s.yaml: controller.adaptation.forgetting: expected a forgetting factor in [0.9, 1], got 0.5");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, adaptation: {type: rls, rate: 2}}")),
            "s.yaml: controller.adaptation.rate: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "duration: 12.0\n", "")), "s.yaml: duration: required key is missing");
  EXPECT_EQ(error_of(replace(kBase, "duration: 12.0", "duration: long")),
            "s.yaml: duration: expected a number, got 'long'");
  EXPECT_EQ(error_of(replace(kBase, "mass: 50.0", "mass: 300.0")),
            "s.yaml: payload.mass: expected a number in [0, 225], got 300");
  EXPECT_EQ(error_of(replace(kBase, "mass: 50.0", "mass: -1")),
            "s.yaml: payload.mass: expected a number in [0, 225], got -1");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: mpc9")),
            "s.yaml: controller: expected one of stand | cmpc | acql | opi-pinnpc | l1-mpc, got 'mpc9'");
  EXPECT_EQ(error_of(replace(kBase, "models/kirin/kirin.xml", "models/none.xml")),
            "s.yaml: robot: file not found: models/none.xml");
  EXPECT_EQ(error_of(kBase + "colour: red\n"), "s.yaml: colour: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "max_time: 3.0", "max_tme: 3.0")), "s.yaml: identification.max_tme: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "type: push", "type: shove")),
            "s.yaml: events[0].type: expected push or payload, got 'shove'");
  EXPECT_EQ(error_of(replace(kBase, "force: [0, 150, 0]", "force: [0, 150]")),
            "s.yaml: events[0].force: expected a list of 3 numbers, got a list of 2");
  EXPECT_EQ(error_of(replace(kBase, "mass: 25.0", "mass: 250.0")),
            "s.yaml: events[1].mass: expected a number in [0, 225], got 250");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, mass_model: maybe}")),
            "s.yaml: controller.mass_model: expected nominal, identified or true, got 'maybe'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: stand, mass_model: identified}")),
            "s.yaml: controller.mass_model: expected nominal or true, got 'identified'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, gains: {q_pose: 2}}")),
            "s.yaml: controller.gains.q_pose: expected no 'q_pose' gain for controller acql");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, gains: {kp: 2}}")),
            "s.yaml: controller.gains.kp: expected no 'kp' gain for controller cmpc");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, gains: {r: 0}}")),
            "s.yaml: controller.gains.r: expected a number in [0.001, 1000], got 0");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, gains: {rr: 2}}")),
            "s.yaml: controller.gains.rr: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, mass_model: true}")),
            "s.yaml: controller.mass_model: expected nominal (l1-mpc adapts to a payload it is not told), got 'true'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, mass_model: identified}")),
            "s.yaml: controller.mass_model: expected nominal (l1-mpc adapts to a payload it is not told), got 'identified'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, gains: {kp: 2}}")),
            "s.yaml: controller.gains.kp: expected no 'kp' gain for controller l1-mpc");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: cmpc, gains: {omega_c: 2}}")),
            "s.yaml: controller.gains.omega_c: expected no 'omega_c' gain for controller cmpc");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, gains: {a_m: 5000}}")),
            "s.yaml: controller.gains.a_m: expected a number in [0.001, 1000], got 5000");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, predictor: pinn}")),
            "s.yaml: controller.predictor: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc",
                             "controller: {name: opi-pinnpc, predictor: srb-rk4, model: none.h5}")),
            "s.yaml: controller.model: expected no model file with predictor srb-rk4 (it is the rigid-body model)");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc",
                             "controller: {name: opi-pinnpc, predictor: srb-rk4, composite: pid}")),
            "s.yaml: controller.composite: expected nmpc, nmpc+qp or nmpc+pid+qp, got 'pid'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, pid_target: ref}")),
            "s.yaml: controller.pid_target: expected reference or plan, got 'ref'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, composite: nmpc+qp, pid_target: plan}")),
            "s.yaml: controller.pid_target: expected no pid_target with composite nmpc+qp (it has no PID)");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, pid_target: plan}")),
            "s.yaml: controller.pid_target: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: acql, payload_model: box}")),
            "s.yaml: controller.payload_model: expected paper or composite, got 'box'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: l1-mpc, payload_model: paper}")),
            "s.yaml: controller.payload_model: expected no payload_model for l1-mpc (only cmpc, acql and opi-pinnpc take one)");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, jacobians: exact}")),
            "s.yaml: controller.jacobians: expected network or rigid_body, got 'exact'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc",
                             "controller: {name: opi-pinnpc, predictor: srb-rk4, jacobians: network}")),
            "s.yaml: controller.jacobians: expected no jacobians option with predictor srb-rk4");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, precision: float16}")),
            "s.yaml: controller.precision: expected float64 or float32, got 'float16'");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc",
                             "controller: {name: opi-pinnpc, predictor: srb-rk4, precision: float32}")),
            "s.yaml: controller.precision: expected no precision option with predictor srb-rk4");
  EXPECT_EQ(error_of(replace(kBase, "controller: opi-pinnpc", "controller: {name: opi-pinnpc, sqp_iterations: 0}")),
            "s.yaml: controller.sqp_iterations: expected an integer in [1, 10], got 0");
  EXPECT_EQ(error_of(replace(kBase, "enabled: true", "enabled: 3")),
            "s.yaml: identification.enabled: expected true or false, got '3'");
}

TEST(Scenario, MissingFile) {
  try {
    load_scenario("configs/scenarios/does-not-exist.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "configs/scenarios/does-not-exist.yaml: file not found");
  }
}

TEST(Scenario, ShippedScenariosLoad) {
  for (const auto& f : std::filesystem::recursive_directory_iterator("configs/scenarios")) {
    if (f.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_scenario(f.path().string())) << f.path();
  }
}

TEST(Scenario, NoiseAndIdentificationThreshold) {
  const Scenario plain = parse_scenario(ConfigNode::from_string(kBase, "s.yaml"));
  EXPECT_DOUBLE_EQ(plain.noise.joint_torque, 0.0);
  EXPECT_DOUBLE_EQ(plain.noise.imu_gyro, 0.0);
  EXPECT_EQ(plain.noise.seed, 1);
  EXPECT_DOUBLE_EQ(plain.identification.e_threshold, 0.5);
  const Scenario s = parse_scenario(ConfigNode::from_string(
      replace(replace(kBase, "seed: 1", "seed: 7"), "max_time: 3.0}", "max_time: 3.0, e_threshold: 0.2}") +
          "noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}\n",
      "s.yaml"));
  EXPECT_DOUBLE_EQ(s.identification.e_threshold, 0.2);
  EXPECT_EQ(s.noise.seed, 7);  // the scenario's seed unless given
  EXPECT_DOUBLE_EQ(s.noise.joint_torque, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.joint_velocity, 0.02);
  EXPECT_DOUBLE_EQ(s.noise.imu_gyro, 0.0055);
  EXPECT_DOUBLE_EQ(s.noise.imu_acc, 0.04);
  EXPECT_DOUBLE_EQ(s.noise.imu_orientation, 0.001);
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(kBase + "noise: {seed: 3, imu_gyro: 0.01}\n", "s.yaml")).noise.seed, 3);
  EXPECT_EQ(error_of(kBase + "noise: {joint_torque: -0.1}\n"),
            "s.yaml: noise.joint_torque: expected a number in [0, 0.5], got -0.1");
  EXPECT_EQ(error_of(kBase + "noise: {gyro: 0.01}\n"), "s.yaml: noise.gyro: unknown key");
  EXPECT_EQ(error_of(replace(kBase, "max_time: 3.0}", "max_time: 3.0, e_threshold: 0}")),
            "s.yaml: identification.e_threshold: expected a number in [1e-06, 1000], got 0");
}

TEST(Scenario, EstimatorKey) {
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(kBase, "s.yaml")).estimator, "kf");  // the default
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(kBase + "estimator: kf\n", "s.yaml")).estimator, "kf");
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(kBase + "estimator: ground_truth\n", "s.yaml")).estimator,
            "ground_truth");
  const std::string e = error_of(kBase + "estimator: ekf\n");
  EXPECT_NE(e.find("s.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("estimator: expected kf or ground_truth, got 'ekf'"), std::string::npos) << e;
}

// gait: {type, period, duty}: stand, trot, pace, bound, walk, each with its own default period
// and duty (locomotion::default_gait_settings); walk needs duty ≥ 0.75.
TEST(Scenario, GaitTypesTakeTheirOwnDefaults) {
  const std::string trot = "gait: {type: trot, period: 0.4, duty: 0.5}";
  auto gait_of = [&](const std::string& g) { return parse_scenario(ConfigNode::from_string(replace(kBase, trot, g), "s.yaml")).gait; };
  const GaitConfig pace = gait_of("gait: {type: pace}");
  EXPECT_EQ(pace.type, "pace");
  EXPECT_DOUBLE_EQ(pace.period, 0.25);
  EXPECT_DOUBLE_EQ(pace.duty, 0.6);
  const GaitConfig bound = gait_of("gait: {type: bound, period: 0.3}");
  EXPECT_EQ(bound.type, "bound");
  EXPECT_DOUBLE_EQ(bound.period, 0.3);
  EXPECT_DOUBLE_EQ(bound.duty, 0.7);
  const GaitConfig walk = gait_of("gait: {type: walk, duty: 0.8}");
  EXPECT_EQ(walk.type, "walk");
  EXPECT_DOUBLE_EQ(walk.period, 0.8);
  EXPECT_DOUBLE_EQ(walk.duty, 0.8);
  const GaitConfig trot_default = gait_of("gait: {type: trot}");
  EXPECT_DOUBLE_EQ(trot_default.period, 0.4);
  EXPECT_DOUBLE_EQ(trot_default.duty, 0.5);
  const GaitConfig none = parse_scenario(ConfigNode::from_string(replace(kBase, trot + "\n", ""), "s.yaml")).gait;
  EXPECT_EQ(none.type, "trot");
  EXPECT_DOUBLE_EQ(none.period, 0.4);

  EXPECT_EQ(error_of(replace(kBase, trot, "gait: {type: gallop}")),
            "s.yaml: gait.type: expected stand, trot, pace, bound or walk, got 'gallop'");
  EXPECT_EQ(error_of(replace(kBase, trot, "gait: {type: walk, duty: 0.6}")),
            "s.yaml: gait.duty: expected a number in [0.75, 0.9] for walk (one leg in swing at a time), got 0.6");
  EXPECT_EQ(error_of(replace(kBase, trot, "gait: {type: pace, duty: 0.95}")),
            "s.yaml: gait.duty: expected a number in [0.3, 0.9], got 0.95");
  EXPECT_EQ(error_of(replace(kBase, trot, "gait: {type: bound, period: 0.05}")),
            "s.yaml: gait.period: expected a number in [0.1, 2], got 0.05");
  EXPECT_EQ(error_of(replace(kBase, trot, "gait: {type: pace, offsets: [0, 0.5]}")), "s.yaml: gait.offsets: unknown key");
}

TEST(Scenario, TerrainKey) {
  const Scenario flat = parse_scenario(ConfigNode::from_string(kBase, "s.yaml"));
  EXPECT_EQ(flat.terrain.type, "flat");
  const Scenario rough = parse_scenario(ConfigNode::from_string(kBase + "terrain: {type: rough, height: 0.03}\n", "s.yaml"));
  EXPECT_EQ(rough.terrain.type, "rough");
  EXPECT_DOUBLE_EQ(rough.terrain.height, 0.03);
  EXPECT_EQ(rough.terrain.seed, rough.seed);  // the scenario's seed by default
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(kBase + "terrain: {type: rough, height: 0.03, seed: 9}\n", "s.yaml"))
                .terrain.seed,
            9);
  const Scenario slope = parse_scenario(ConfigNode::from_string(kBase + "terrain: {type: slope, angle: -0.1}\n", "s.yaml"));
  EXPECT_EQ(slope.terrain.type, "slope");
  EXPECT_DOUBLE_EQ(slope.terrain.angle, -0.1);
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {"terrain: {type: hills}", "s.yaml: terrain.type: expected flat, rough or slope, got 'hills'"},
           {"terrain: {type: rough}", "s.yaml: terrain.height: required key is missing"},
           {"terrain: {type: rough, height: 0.5}", "s.yaml: terrain.height: expected a number in [1e-06, 0.1], got 0.5"},
           {"terrain: {type: slope, angle: 0.4}", "s.yaml: terrain.angle: expected a number in [-0.3, 0.3], got 0.4"},
           {"terrain: {type: slope, angle: 0.1, height: 0.03}", "s.yaml: terrain.height: expected no 'height' for terrain type slope"},
           {"terrain: {type: flat, seed: 2}", "s.yaml: terrain.seed: expected no 'seed' for terrain type flat"},
           {"terrain: {type: rough, height: 0.03, size: 3}", "s.yaml: terrain.size: unknown key"},
           {"terrain: rough", "s.yaml: terrain: expected a mapping {type: flat | rough | slope, ...}"}}) {
    const std::string e = error_of(kBase + text + "\n");
    EXPECT_NE(e.find(want), std::string::npos) << "got: " << e << "\nwant: " << want;
  }
}

// The gap to a real robot (docs/robustness.md): profile, mismatch, actuators, IMU biases,
// ground friction and a moving payload parse, reach the simulator's settings, and bad values
// name their key.
TEST(Scenario, RealismKeys) {
  const Scenario ideal = parse_scenario(ConfigNode::from_string(kBase, "s.yaml"));
  EXPECT_EQ(ideal.profile, "ideal");
  EXPECT_FALSE(ideal.actuators.any());
  EXPECT_FALSE(ideal.mismatch.any());
  EXPECT_EQ(ideal.noise.imu_gyro_bias, 0.0);
  const Scenario real = parse_scenario(ConfigNode::from_string(
      kBase + "profile: realistic\nactuators: {command_delay: 3}\nnoise: {imu_gyro: 0.01}\n"
              "mismatch: {torso_mass: 0.1, com_shift: [0.01, 0, 0], leg_length: [0.001, 0.002, 0.003, 0.004], motor_strength: -0.05}\n"
              "terrain: {type: flat, friction: 0.5}\n",
      "s.yaml"));
  EXPECT_EQ(real.actuators.command_delay_ticks, 3);    // given
  EXPECT_EQ(real.actuators.measurement_delay_ticks, 1);  // the profile's
  EXPECT_EQ(real.actuators.lag_s, 0.003);
  EXPECT_EQ(real.noise.imu_gyro, 0.01);                 // given over the profile's
  EXPECT_EQ(real.noise.imu_acc, 0.04);                  // the profile's
  EXPECT_EQ(real.noise.imu_gyro_bias, 5e-4);
  EXPECT_EQ(real.mismatch.leg_length_m[3], 0.004);
  EXPECT_EQ(real.mismatch.motor_strength(7), -0.05);    // one number: every motor
  const sim::SimSettings st = sim_settings(real);
  EXPECT_EQ(st.ground_friction, 0.5);
  EXPECT_EQ(st.mismatch.torso_mass, 0.1);
  EXPECT_EQ(st.actuators.command_delay_ticks, 3);
  EXPECT_EQ(sensor_noise(real.noise).imu_acc_bias, 0.05);
  EXPECT_FALSE(real.controller.friction);
  EXPECT_EQ(parse_scenario(ConfigNode::from_string(replace(kBase, "controller: opi-pinnpc\n", "controller: {name: cmpc, friction: 0.4}\n"),
                                                   "s.yaml")).controller.friction,
            0.4);
  const std::string kPayload = "payload: {mass: 50.0, com_offset: [0.0, 0.0, 0.0]}\n";
  const Scenario slosh = parse_scenario(ConfigNode::from_string(
      replace(kBase, kPayload, "payload: {mass: 30, com_offset: [0, 0, 0.2], motion: {type: slosh, fraction: 0.4, frequency: 2}}\n"),
      "s.yaml"));
  EXPECT_EQ(slosh.payload.motion.type, sim::PayloadMotion::Type::slosh);
  EXPECT_EQ(sim_settings(slosh).payload_motion.fraction, 0.4);
  EXPECT_EQ(sim_settings(slosh).payload_motion.frequency_hz, 2.0);
  for (const auto& [text, want] : std::vector<std::pair<std::string, std::string>>{
           {"profile: lab", "s.yaml: profile: expected ideal or realistic, got 'lab'"},
           {"controller: {name: stand, friction: 0.4}", "s.yaml: controller.friction: expected no friction for stand"},
           {"controller: {name: acql, friction: 3}", "s.yaml: controller.friction: expected a number in [0.05, 2], got 3"},
           {"mismatch: {torso_mass: 2}", "s.yaml: mismatch.torso_mass: expected a number in [-0.5, 1], got 2"},
           {"mismatch: {leg_length: [0.01, 0.01]}", "s.yaml: mismatch.leg_length"},
           {"mismatch: {motor_strength: 0.9}", "s.yaml: mismatch.motor_strength: expected values in [-0.5, 0.5], got 0.9"},
           {"mismatch: {mass: 0.1}", "s.yaml: mismatch.mass: unknown key"},
           {"actuators: {command_delay: 60}", "s.yaml: actuators.command_delay: expected a number of 1 kHz ticks in [0, 50], got 60"},
           {"actuators: {no_load_speed_hinge: 0.01}", "s.yaml: actuators.no_load_speed_hinge: expected 0 (no speed limit)"},
           {"terrain: {type: flat, friction: 5}", "s.yaml: terrain.friction: expected a number in [0.05, 3], got 5"},
           {"payload: {mass: 10, motion: {type: jelly}}", "s.yaml: payload.motion.type: expected none, slide or slosh, got 'jelly'"},
           {"payload: {mass: 10, motion: {type: slosh, friction: 0.2}}", "s.yaml: payload.motion.friction: expected no 'friction' for motion type slosh"},
           {"payload: {mass: 10, motion: {type: slide, range: 0.5}}", "s.yaml: payload.motion.range: expected a number in [1e-06, 0.3], got 0.5"}}) {
    const std::string e = error_of(text.rfind("payload:", 0) == 0      ? replace(kBase, kPayload, text + "\n")
                                   : text.rfind("controller:", 0) == 0 ? replace(kBase, "controller: opi-pinnpc\n", text + "\n")
                                                                        : kBase + text + "\n");
    EXPECT_NE(e.find(want), std::string::npos) << "got: " << e << "\nwant: " << want;
  }
}

// Robot-dependent defaults come from the robot (docs/robots.md): the reference height is its
// standing height, the payload bound its payload_mass_max; the speed ramp is a reference key.
TEST(Scenario, RobotDependentDefaultsAndTheSpeedRamp) {
  const std::string base = "controller: stand\nduration: 1.0\n";
  const Scenario kirin = parse_scenario(ConfigNode::from_string("robot: models/kirin/kirin.xml\n" + base, "k.yaml"));
  EXPECT_DOUBLE_EQ(kirin.reference.height, 0.38);
  EXPECT_DOUBLE_EQ(kirin.reference.ramp_time, 0.0);
  const Scenario rev = parse_scenario(ConfigNode::from_string(
      "robot: models/revolute/revolute.xml\n" + base + "reference: {ramp_time: 0.5}\npayload: {mass: 24.9}\n", "r.yaml"));
  EXPECT_DOUBLE_EQ(rev.reference.height, 0.3);
  EXPECT_DOUBLE_EQ(rev.reference.ramp_time, 0.5);
  EXPECT_EQ(error_of("robot: models/revolute/revolute.xml\n" + base + "payload: {mass: 26}\n"),
            "s.yaml: payload.mass: expected a number in [0, 25], got 26");
  EXPECT_EQ(error_of("robot: models/kirin/kirin.xml\n" + base + "reference: {ramp_time: -1}\n"),
            "s.yaml: reference.ramp_time: expected a number in [0, 10], got -1");
}

// A robot map's `pinn` is opi-pinnpc's model when a scenario names none (the shipped revolute
// robot's map names revolute.pinn.h5 beside its MJCF, which `pinnpc adopt` installed); a
// scenario's own model wins; Kirin (no map) keeps models/pinn/kirin-default.h5.
TEST(Scenario, RobotMapsPinnIsTheDefaultModel) {
  const std::string src = PINNPC_SOURCE_DIR;
  const std::string rev = "robot: " + src + "/models/revolute/revolute.xml\nduration: 1.0\n";
  const auto model_of = [](const std::string& text) {
    return parse_scenario(ConfigNode::from_string(text, "map_pinn.yaml")).controller.model;
  };
  EXPECT_EQ(std::filesystem::path(model_of(rev + "controller: opi-pinnpc\n")),
            std::filesystem::path(src + "/models/revolute/revolute.pinn.h5").lexically_normal());
  EXPECT_EQ(std::filesystem::path(model_of(rev + "controller: {name: opi-pinnpc, model: " + src +
                                           "/models/go-class/go-class.pinn.h5}\n")),
            std::filesystem::path(src + "/models/go-class/go-class.pinn.h5"));
  const std::string kirin = model_of("robot: " + src + "/models/kirin/kirin.xml\nduration: 1.0\ncontroller: opi-pinnpc\n");
  EXPECT_EQ(std::filesystem::path(kirin).filename(), "kirin-default.h5");
}
