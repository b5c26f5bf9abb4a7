// The scenario factory's estimator defaults: the filter's code defaults, the robot map's
// calibration over them (control::LocomotionAssemblySettings::estimator of the controller built).
#include <gtest/gtest.h>

#include <functional>

#include "control/acql_controller.hpp"
#include "control/cmpc_controller.hpp"
#include "control/opi_pinnpc_controller.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "sim/simulator.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

TEST(ControllerFactory, RobotCalibrationIsTheFiltersDefault) {
  const sim::Simulator kirin(std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml");
  RobotDescription robot = kirin.description();
  Scenario sc;
  sc.robot = robot.model_file;
  sc.controller.name = "cmpc";
  sc.estimator = "kf";
  const locomotion::KinematicInertialSettings code;
  {
    const auto c = make_controller(sc, robot, sim::PayloadSpec{});
    const auto& e = dynamic_cast<const control::CmpcController&>(*c).settings().locomotion.estimator;
    EXPECT_EQ(e.kind, locomotion::EstimatorKind::kf);
    EXPECT_EQ(e.kf.foot_stiffness, code.foot_stiffness);  // Kirin: no calibration, the code defaults
    EXPECT_EQ(e.kf.meas_foot_height, code.meas_foot_height);
  }
  robot.estimator.foot_stiffness = 9.0e4;
  robot.estimator.meas_foot_velocity = 0.05;
  for (const std::string name : {"cmpc", "acql"}) {
    sc.controller.name = name;
    const auto c = make_controller(sc, robot, sim::PayloadSpec{});
    const auto& e = name == "cmpc" ? dynamic_cast<const control::CmpcController&>(*c).settings().locomotion.estimator
                                   : dynamic_cast<const control::AcqlController&>(*c).settings().locomotion.estimator;
    EXPECT_EQ(e.kf.foot_stiffness, 9.0e4) << name;
    EXPECT_EQ(e.kf.meas_foot_velocity, 0.05) << name;
    EXPECT_EQ(e.kf.process_velocity, code.process_velocity) << name;  // not set: the code default
  }
}

// The MPC settings of the cmpc that the factory builds for Kirin, the controller config edited
// by `edit` first.
namespace {
mpc::MpcSettings cmpc_mpc_settings(const std::function<void(ControllerConfig&)>& edit) {
  const sim::Simulator kirin(std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml");
  const RobotDescription robot = kirin.description();
  Scenario sc;
  sc.robot = robot.model_file;
  sc.controller.name = "cmpc";
  edit(sc.controller);
  const auto c = make_controller(sc, robot, sim::PayloadSpec{});
  return dynamic_cast<const control::CmpcController&>(*c).mpc().settings();
}
}  // namespace

// `qp_backend:` reaches the MPC the controller builds (cmpc's; the controllers' default is
// condensed, mpc::default_controller_mpc_settings).
TEST(ControllerFactory, QpBackendReachesTheMpc) {
  EXPECT_EQ(cmpc_mpc_settings([](ControllerConfig&) {}).qp_backend, mpc::QpBackend::condensed);
  EXPECT_EQ(cmpc_mpc_settings([](ControllerConfig& c) { c.qp_backend = mpc::QpBackend::sparse; }).qp_backend,
            mpc::QpBackend::sparse);
  EXPECT_EQ(mpc::MpcSettings{}.qp_backend, mpc::QpBackend::sparse);  // the MPC library's own default: the reference
}

// `mpc_time_limit_ms:` reaches the MPC's QP settings (s); unset, no limit.
TEST(ControllerFactory, MpcTimeLimitReachesTheQpSettings) {
  EXPECT_EQ(cmpc_mpc_settings([](ControllerConfig&) {}).qp.time_limit, 0.0);
  EXPECT_DOUBLE_EQ(cmpc_mpc_settings([](ControllerConfig& c) { c.mpc_time_limit_ms = 0.5; }).qp.time_limit, 5e-4);
}

// `mpc_tolerance:` sets both of the MPC's QP tolerances; unset, the MPC's 1e-3.
TEST(ControllerFactory, MpcToleranceReachesTheQpSettings) {
  const mpc::MpcSettings d = cmpc_mpc_settings([](ControllerConfig&) {});
  EXPECT_EQ(d.qp.eps_abs, 1e-3);
  EXPECT_EQ(d.qp.eps_rel, 1e-3);
  const mpc::MpcSettings t = cmpc_mpc_settings([](ControllerConfig& c) { c.mpc_tolerance = 1e-5; });
  EXPECT_EQ(t.qp.eps_abs, 1e-5);
  EXPECT_EQ(t.qp.eps_rel, 1e-5);
}

// `friction:` reaches every friction pyramid of the controller built (the MPC's and the force
// QP's mu; docs/robustness.md "Ground friction"); unset, the defaults (0.6).
TEST(ControllerFactory, FrictionReachesEveryPyramid) {
  const sim::Simulator kirin(std::string(PINNPC_SOURCE_DIR) + "/models/kirin/kirin.xml");
  const RobotDescription robot = kirin.description();
  Scenario sc;
  sc.robot = robot.model_file;
  sc.controller.name = "cmpc";
  EXPECT_EQ(dynamic_cast<const control::CmpcController&>(*make_controller(sc, robot, {})).mpc().settings().mu, 0.6);
  sc.controller.friction = 0.4;
  EXPECT_EQ(dynamic_cast<const control::CmpcController&>(*make_controller(sc, robot, {})).mpc().settings().mu, 0.4);
  sc.controller.name = "acql";
  sc.controller.mass_model = MassModel::Identified;
  EXPECT_EQ(dynamic_cast<const control::AcqlController&>(*make_controller(sc, robot, {})).settings().qp.mu, 0.4);
  sc.controller.name = "opi-pinnpc";
  sc.controller.predictor = "srb-rk4";
  const auto c = make_controller(sc, robot, {});
  const auto& s = dynamic_cast<const control::OpiPinnpcController&>(*c).settings();
  EXPECT_EQ(s.mpc.mu, 0.4);
  EXPECT_EQ(s.qp.mu, 0.4);
}
