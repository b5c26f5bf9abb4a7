// The shipped robots other than Kirin (docs/robots.md) in closed loop through the scenario
// runner, with the scenarios users run (configs/scenarios/robots/): each stands 10 s with a
// payload of twice its mass, and trots 0.3 m/s for 10 s with a payload of its mass, unknown to
// the controller (identified), under acql and opi-pinnpc (the robot's own PINN). Each asserts no
// fall, the identified mass against the simulator's truth, and RMSE bounds ≈ 1.5× the values
// measured when the robots were added (docs/robots.md's table: regression guards).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

nlohmann::json run(const std::string& name) {
  const Scenario sc = load_scenario("configs/scenarios/robots/" + name + ".yaml");
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("pinnpc_test_robot_" + name + "_" + std::to_string(::getpid()));
  RunOptions opt;
  opt.out_dir = dir.string();
  opt.log_rate_hz = 10.0;
  nlohmann::json j = run_scenario(sc, opt).metrics;
  std::filesystem::remove_all(dir);
  return j;
}

struct Case {
  const char* scenario;
  double pos_bound_m, ori_bound_rad;
  double mass_rel = 0.05;  // the final mass estimate within this share of the payload
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.scenario; }

class ShippedRobot : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(ShippedRobot, HoldsItsPayloadWithoutFalling) {
  const Case& c = GetParam();
  const nlohmann::json j = run(c.scenario);
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_LE(j["rmse_position_m"].get<double>(), c.pos_bound_m);
  EXPECT_LE(j["rmse_orientation_rad"].get<double>(), c.ori_bound_rad);
  if (j.contains("identification")) {
    const nlohmann::json& id = j["identification"];
    EXPECT_LE(std::abs(id["mass_est_kg"].get<double>() - id["mass_true_kg"].get<double>()),
              c.mass_rel * id["mass_true_kg"].get<double>());
  }
}

// Measured (each robot's map as `pinnpc adopt` wrote it: its tuned_gains, its estimator
// calibration, its PINN; the scenarios' default estimator, kf: docs/robots.md):
// stand revolute 4.1 mm / 1.1 mrad, kirin-light 2.2 / 0.3; acql trot revolute 2.7 / 16.0,
// kirin-light 2.7 / 7.6; opi-pinnpc trot revolute (its own PINN) 1.0 / 1.8, kirin-light 2.5 / 2.6
// (the re-adoptions with the calibrated touchdown ramp: revolute 4.1 / 1.1, 2.7 / 16.1, 1.0 / 1.8;
// kirin-light 2.2 / 0.3, 2.8 / 7.6, 2.5 / 2.9).
// Before the adoption (scripts/tune.py gains, Kirin's estimator constants, whose rolling foot
// ignored the revolute knee's rate) acql on revolute tracked 6.9 mm / 13.5 mrad and opi-pinnpc
// 1.9 / 3.5, on kirin-light 3.9 / 7.7 and 4.2 / 2.3. Bounds ≈ 1.5× the measured values (at most
// the earlier bounds). acql with the paper's update law (issue 24 item 5; the maps' acql gains were
// tuned before it): revolute 3.3 / 1.3, its final mass estimate the law's running one in the trot,
// 11.1 of 12.45 kg (−11 %: the trot's unmodelled leg forces, which the law compensates as payload;
// 12.37 kg at the end of its 3 s stand), hence 15 % for it; kirin-light within 5 %. With
// revolute's session-21 map (re-adopted on the eight tuning cases, docs/robots.md): stand 4.06 /
// 1.13, acql 2.84 / 0.44, opi-pinnpc 1.01 / 1.15; acql with 22 kg (below) 3.29 / 0.43.
INSTANTIATE_TEST_SUITE_P(Robots, ShippedRobot,
                         ::testing::Values(Case{"revolute-stand-2x", 0.0062, 0.0017},
                                           Case{"kirin-light-stand-2x", 0.0033, 0.00045},
                                           Case{"revolute-acql-1x", 0.0041, 0.024, 0.15},
                                           Case{"kirin-light-acql-1x", 0.0041, 0.0114},
                                           Case{"revolute-opi-pinnpc-1x", 0.0015, 0.0027},
                                           Case{"kirin-light-opi-pinnpc-1x", 0.0038, 0.0035}));

// The motors respected (docs/robots.md "Motor limits"): acql trotting the revolute robot with
// 22 kg (1.77× its mass, the scenario's default kf estimator). Before the effort rows its knees
// were clipped in 61 % of stance samples (KFE 56 %) and it fell at 4.2 s; with them no joint
// reached its limit (share 0.0, demand_max 0.950, the force QP at its bound in 11.7 % of stance
// samples) and it tracked to 2.50 mm / 19.4 mrad; with the adopted map (its gains and
// calibration) 2.6 mm / 22.2 mrad, the force QP at its bound in 7.9 %. Bounds: no fall, share ≤
// 0.01 (a tenth of a percent of clipping would already show the rows missing their target), RMSE
// 1.5× the first measured values (the adopted map's are within them).
TEST(ShippedRobotMotors, RevoluteTrotsTwiceItsPayloadWithinItsMotors) {
  const nlohmann::json j = run("revolute-acql-22kg");
  EXPECT_FALSE(j["fell"].get<bool>());
  const nlohmann::json& s = j["motor_saturation"];
  EXPECT_LE(s["share"].get<double>(), 0.01);
  EXPECT_LE(s["demand_max"].get<double>(), 1.0) << "no command clipped";
  EXPECT_GT(s["at_effort_bound_share"].get<double>(), 0.01) << "the trot needs the motors' limit";
  EXPECT_LE(j["rmse_position_m"].get<double>(), 0.0038);
  EXPECT_LE(j["rmse_orientation_rad"].get<double>(), 0.029);
}
