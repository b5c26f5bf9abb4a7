// Closed-loop trots of the cmpc controller through the scenario runner (the metrics of
// metrics.json): 4 s at 0.2 m/s with 50 kg, mass model true, meets the acceptance bounds
// (position RMSE ≤ 0.03 m, orientation RMSE ≤ 0.03 rad, no fall); the nominal model sags;
// 100 kg survives a 150 N lateral push of 0.2 s.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {

Scenario trot(double mass_kg, ControllerConfig::MassModel mm, double duration) {
  Scenario sc = load_scenario("configs/scenarios/trot-50kg.yaml");
  EXPECT_EQ(sc.controller.name, "cmpc");
  EXPECT_EQ(sc.controller.mass_model, ControllerConfig::MassModel::Nominal);  // the file's default
  sc.controller.mass_model = mm;
  sc.payload.mass_kg = mass_kg;
  sc.duration = duration;
  return sc;
}

}  // namespace

TEST(CmpcTrot, FiftyKilogramsWithTheTrueMassTracksWithinTheAcceptanceBounds) {
  const RunResult r = run_scenario(trot(50.0, ControllerConfig::MassModel::True, 4.5), RunOptions{});
  const nlohmann::json& j = r.metrics;
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_EQ(j["tracked_samples"].get<int>(), 4000);  // 4 s of trot after the 0.5 s stand
  EXPECT_LE(j["rmse_position_m"].get<double>(), 0.03);
  EXPECT_LE(j["rmse_orientation_rad"].get<double>(), 0.03);
  EXPECT_EQ(j["mpc_ms"]["count"].get<int>(), 450);  // 100 Hz over 4.5 s
  EXPECT_DOUBLE_EQ(j["lost_tracking_m"].get<double>(), 0.1);  // Kirin's standing height: 0.1 m exactly
  EXPECT_FALSE(j["lost_tracking"].get<bool>());
}

// metrics.json `lost_tracking` (common/robot_description.hpp default_lost_tracking_m): a 500 N
// lateral push held for 1.5 s carries the trotting robot off its reference without a fall
// (measured: largest position error 0.78 m, upright; 350 N: 0.13 m) — a run that lost tracking;
// 1500 N knocks it over (1.32 m off when it fell): a fall, which is not counted as lost tracking.
TEST(CmpcTrot, ALongPushCarriesTheRobotOffItsReferenceWithoutAFallAndCountsAsLostTracking) {
  Scenario sc = trot(50.0, ControllerConfig::MassModel::True, 4.5);
  sc.pushes.push_back({2.0, 1.5, Vec3(0.0, 500.0, 0.0)});
  const nlohmann::json j = run_scenario(sc, RunOptions{}).metrics;
  ASSERT_FALSE(j["fell"].get<bool>());
  EXPECT_GT(j["max_position_error_m"].get<double>(), 0.3);
  EXPECT_TRUE(j["lost_tracking"].get<bool>());
  sc.pushes.back().force_W = Vec3(0.0, 1500.0, 0.0);
  const nlohmann::json fallen = run_scenario(sc, RunOptions{}).metrics;
  ASSERT_TRUE(fallen["fell"].get<bool>());
  EXPECT_GT(fallen["max_position_error_m"].get<double>(), 0.3);
  EXPECT_FALSE(fallen["lost_tracking"].get<bool>());
}

TEST(CmpcTrot, NominalMassSagsUnderTheUnknownPayload) {
  const RunResult truth = run_scenario(trot(50.0, ControllerConfig::MassModel::True, 2.5), RunOptions{});
  const RunResult nominal = run_scenario(trot(50.0, ControllerConfig::MassModel::Nominal, 2.5), RunOptions{});
  EXPECT_FALSE(nominal.metrics["fell"].get<bool>());
  const double z_truth = truth.metrics["rmse_xyz_m"][2].get<double>();
  const double z_nominal = nominal.metrics["rmse_xyz_m"][2].get<double>();
  std::printf("z RMSE with 50 kg: nominal model %.4f m, true mass %.4f m\n", z_nominal, z_truth);
  // The unknown weight shows as a height error several times the oracle's (the absolute sag
  // depends on the tuned height weight: 0.008 m with the tuned defaults, 0.04 m untuned).
  EXPECT_GT(z_nominal, 4.0 * z_truth);
}

TEST(CmpcTrot, HundredKilogramsSurviveALateralPush) {
  Scenario sc = trot(100.0, ControllerConfig::MassModel::True, 3.5);
  sc.pushes.push_back({2.0, 0.2, Vec3(0.0, 150.0, 0.0)});
  const RunResult r = run_scenario(sc, RunOptions{});
  EXPECT_FALSE(r.metrics["fell"].get<bool>());
  EXPECT_LE(r.metrics["rmse_position_m"].get<double>(), 0.03);
}

// OPI + cMPC ({name: cmpc, mass_model: identified}): the OPI standing phase (≤ 3 s), then
// cmpc's stand and trot with ω̂. 75 kg off centre, unknown: the identified mass within 2 %
// (the identification's acceptance), the trot within the acceptance bounds, and far below
// the nominal model's sag.
TEST(CmpcTrot, IdentifiedPayloadIsOpiPlusCmpc) {
  Scenario sc = trot(75.0, ControllerConfig::MassModel::Identified, 7.0);
  sc.payload.com_offset_B = Vec3(-0.05, 0.03, 0.0);
  sc.identification.enabled = true;  // the file trots cmpc without it
  sc.identification.max_time = 3.0;
  const RunResult r = run_scenario(sc, RunOptions{});
  const nlohmann::json& j = r.metrics;
  EXPECT_FALSE(j["fell"].get<bool>());
  ASSERT_TRUE(j.contains("identification"));
  EXPECT_NEAR(j["identification"]["mass_est_kg"].get<double>(), 75.0, 0.02 * 75.0);
  // the trot (and the RMSE window) starts after the OPI phase and cmpc's 0.5 s stand
  EXPECT_GT(j["tracked_samples"].get<int>(), 7000 - 3500 - 1);
  EXPECT_LT(j["tracked_samples"].get<int>(), 7000 - 500 - 500);
  EXPECT_LE(j["rmse_position_m"].get<double>(), 0.03);
  EXPECT_LE(j["rmse_orientation_rad"].get<double>(), 0.03);
  sc.controller.mass_model = ControllerConfig::MassModel::Nominal;
  const RunResult nominal = run_scenario(sc, RunOptions{});
  EXPECT_LT(j["rmse_position_m"].get<double>(), 0.5 * nominal.metrics["rmse_position_m"].get<double>());
}

// The kinematic-inertial Kalman filter in the loop (docs/estimator.md): cmpc with the true
// mass trots 50 kg with sensor noise on (docs/ident.md's values) on `estimator: kf`: no fall,
// the estimate's velocity RMSE ≤ 0.05 m/s, and the tracking RMSE (on the truth) within issue
// 14's 1.3× of the ground truth's (the controller tracks its estimate, so the estimator's
// position error shows in full: ‖p − p_ref‖ ≤ ‖p̂ − p_ref‖ + ‖p̂ − p‖), and the orientation RMSE
// within 1.3× of the ground truth's (+ 2 mrad).
TEST(CmpcTrot, KalmanFilterEstimatorTracksLikeTheGroundTruth) {
  Scenario sc = trot(50.0, ControllerConfig::MassModel::True, 6.5);
  sc.noise = {1, 0.02, 0.02, 0.0055, 0.04, 0.001};
  sc.estimator = "ground_truth";
  const RunResult truth = run_scenario(sc, RunOptions{});
  sc.estimator = "kf";  // the default
  const RunResult kf = run_scenario(sc, RunOptions{});
  const nlohmann::json& j = kf.metrics;
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_DOUBLE_EQ(truth.metrics["estimator_rmse_velocity_mps"].get<double>(), 0.0);
  const double v_err = j["estimator_rmse_velocity_mps"].get<double>();
  const double p_err = j["estimator_rmse_position_m"].get<double>();
  const double rmse_kf = j["rmse_position_m"].get<double>(), rmse_gt = truth.metrics["rmse_position_m"].get<double>();
  std::printf("kf: estimator RMSE %.4f m, %.4f m/s; tracking RMSE %.4f m (ground truth %.4f m)\n", p_err, v_err,
              rmse_kf, rmse_gt);
  EXPECT_LE(v_err, 0.05);
  EXPECT_GT(v_err, 0.0);
  EXPECT_LE(rmse_kf, 1.3 * rmse_gt);  // the estimator's acceptance bound (docs/estimator.md)
  EXPECT_LE(p_err, 0.05);
  EXPECT_LE(j["rmse_orientation_rad"].get<double>(), 1.3 * truth.metrics["rmse_orientation_rad"].get<double>() + 0.002);
  // The attitude filter (docs/estimator.md "Attitude"): at its settled gain K ≈ 0.031 the white
  // 1 mrad per axis leaves √3 · 1 mrad · √(K / 2) ≈ 0.22 mrad over the three angles (the sensor
  // itself: √3 mrad); allowed 1.5× that for the closed loop's turning torso.
  const double ori_err = j["estimator_rmse_orientation_rad"].get<double>();
  std::printf("kf: estimator orientation RMSE %.3e rad\n", ori_err);
  EXPECT_LE(ori_err, 1.5 * std::sqrt(3.0) * 1e-3 * std::sqrt(0.031 / 2.0));
  EXPECT_DOUBLE_EQ(truth.metrics["estimator_rmse_orientation_rad"].get<double>(), 0.0);
}
