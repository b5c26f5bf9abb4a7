// The identifying controllers and l1-mpc on shipped scenarios, through the factory and the
// runner (the controllers' own closed-loop tests are in tests/control, on the closed loop
// without scenarios): metrics.json's identification block and payload time series, the
// scenario's controller options, the online adaptation in a bound, l1-mpc against cmpc on the
// standard 50 kg case.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/yaml_util.hpp"
#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

using namespace pinnpc;

namespace {

// The scenario file `path` (relative to the working directory) run through the factory and the
// runner, shortened to `duration_s`.
experiments::RunResult run_shortened(const std::string& path, double duration_s) {
  experiments::Scenario sc = experiments::load_scenario(path);
  sc.duration = duration_s;
  return experiments::run_scenario(sc, experiments::RunOptions{});
}

// m, rad: twice l1-mpc's RMSE at its defaults (control::default_l1_mpc_settings) on
// configs/scenarios/l1-mpc-50kg.yaml, the standard set's m50_x+0.05 case, as measured
// (docs/l1-mpc.md "Results"): a regression of the adaptation or the MPC shows.
constexpr double kL1PositionBound = 2.0 * 0.0020;
constexpr double kL1OrientationBound = 2.0 * 0.00082;

}  // namespace

// configs/scenarios/acql-payload-change-50-100.yaml through the factory and the runner, shortened
// to 10 s (2 s after the change at 8 s), into a folder: metrics.json's identification block holds
// the payload at the end (100 kg at (−0.03, 0.02) m; the top-level keys keep the initial one)
// and the final estimate, with the detection time; log.csv has the estimate's and the truth's
// time series (mass_est, offset_est_*, mass_true, offset_true_*; docs/outputs.md).
TEST(AcqlController, ScenarioWithAPayloadEventReportsTheFinalPayloadAndItsTimeSeries) {
  experiments::Scenario sc = experiments::load_scenario("configs/scenarios/acql-payload-change-50-100.yaml");
  ASSERT_TRUE(sc.identification.continuous);
  sc.duration = 10.0;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("pinnpc_contid_" + std::to_string(::getpid()));
  experiments::RunOptions opt;
  opt.out_dir = dir.string();
  const experiments::RunResult r = experiments::run_scenario(sc, opt);
  EXPECT_FALSE(r.fell);
  EXPECT_DOUBLE_EQ(r.metrics["payload_mass_kg"].get<double>(), 50.0);
  const nlohmann::json& id = r.metrics["identification"];
  EXPECT_DOUBLE_EQ(id["mass_true_kg"].get<double>(), 100.0);
  EXPECT_DOUBLE_EQ(id["offset_true_m"][0].get<double>(), -0.03);
  EXPECT_DOUBLE_EQ(id["offset_true_m"][1].get<double>(), 0.02);
  EXPECT_NEAR(id["mass_est_kg"].get<double>(), 100.0, 0.05 * 100.0);
  EXPECT_LT(id["mass_error_rel"].get<double>(), 0.05);
  EXPECT_LT(id["offset_error_xy_m"].get<double>(), 0.005);
  ASSERT_TRUE(id["change_detected_s"].is_number());
  EXPECT_GT(id["change_detected_s"].get<double>(), 8.0);
  EXPECT_LT(id["change_detected_s"].get<double>(), 8.5);
  // log.csv: the header's payload columns and the rows before and after the change.
  std::ifstream log(dir / "log.csv");
  std::string header, line, last, before;
  std::getline(log, header);
  std::vector<std::string> names;
  for (std::stringstream h(header); std::getline(h, line, ',');) names.push_back(line);
  const auto col = [&](const std::string& n) {
    const auto it = std::find(names.begin(), names.end(), n);
    EXPECT_NE(it, names.end()) << n;
    return static_cast<std::size_t>(it - names.begin());
  };
  const std::size_t t_c = col("t"), m_true = col("mass_true"), m_est = col("mass_est"), ox = col("offset_true_x"),
                    oy = col("offset_true_y"), oz = col("offset_true_z");
  EXPECT_EQ(oz, names.size() - 1);  // the last three columns
  const auto fields = [](const std::string& row) {
    std::vector<double> v;
    std::string f;
    for (std::stringstream s(row); std::getline(s, f, ',');) v.push_back(std::stod(f));
    return v;
  };
  while (std::getline(log, line)) {
    if (fields(line)[t_c] < 7.99) before = line;
    last = line;
  }
  const std::vector<double> b = fields(before), e = fields(last);
  EXPECT_DOUBLE_EQ(b[m_true], 50.0);
  EXPECT_DOUBLE_EQ(b[ox], 0.05);
  EXPECT_DOUBLE_EQ(b[oy], 0.0);
  EXPECT_NEAR(b[m_est], 50.0, 0.02 * 50.0);
  EXPECT_DOUBLE_EQ(e[m_true], 100.0);
  EXPECT_DOUBLE_EQ(e[ox], -0.03);
  EXPECT_DOUBLE_EQ(e[oy], 0.02);
  EXPECT_NEAR(e[m_est], 100.0, 0.05 * 100.0);
  std::filesystem::remove_all(dir);
}

TEST(AcqlController, ScenarioRunFillsTheIdentificationBlock) {
  // configs/scenarios/acql-50kg.yaml through the factory and the runner, shortened to 5 s.
  EXPECT_EQ(experiments::load_scenario("configs/scenarios/acql-50kg.yaml").controller.name, "acql");
  const experiments::RunResult r = run_shortened("configs/scenarios/acql-50kg.yaml", 5.0);
  EXPECT_FALSE(r.fell);
  const nlohmann::json& id = r.metrics["identification"];
  EXPECT_DOUBLE_EQ(id["mass_true_kg"].get<double>(), 50.0);
  EXPECT_NEAR(id["mass_est_kg"].get<double>(), 50.0, 0.02 * 50.0);
  EXPECT_LT(id["offset_error_xy_m"].get<double>(), 0.01);
  // The paper's update law (the default) has no stop rule: no settling time; done once its
  // identification stand is over.
  EXPECT_TRUE(id["converged_s"].is_null());
  EXPECT_TRUE(id["done"].get<bool>());
  EXPECT_LT(r.metrics["rmse_position_m"].get<double>(), 0.04);
  // acql solves its force QP every tick (qp_decimation 1), each by the exact active set.
  const nlohmann::json& fq = r.metrics["force_qp_solves"];
  EXPECT_EQ(fq["active_set"].get<long>(), r.metrics["loop_profile_us"]["ticks"].get<long>());
  EXPECT_EQ(fq["admm_fallback"].get<long>(), 0);
  EXPECT_EQ(fq["failed"].get<long>(), 0);
  // With the OPI phase: its stop rule's settling time.
  experiments::Scenario sc = experiments::load_scenario("configs/scenarios/acql-50kg.yaml");
  sc.controller.update_law = "opi-phase";
  sc.duration = 5.0;
  const nlohmann::json opi = experiments::run_scenario(sc, experiments::RunOptions{}).metrics["identification"];
  ASSERT_FALSE(opi["converged_s"].is_null());
  EXPECT_GT(opi["converged_s"].get<double>(), 0.5);
  EXPECT_LE(opi["converged_s"].get<double>(), 3.0);
  EXPECT_NEAR(opi["mass_est_kg"].get<double>(), 50.0, 0.02 * 50.0);
}

// metrics.json's loop_profile_us on two shipped scenarios, 1 s each: the four stages add up to the
// tick's total; the estimator (kf, the default) and the MPC are parts of the controller's time; acql
// has no MPC; cmpc's MPC ran (its updates spread over the 1000 ticks).
TEST(RunScenario, LoopProfileSplitsTheTickIntoItsStages) {
  for (const char* path : {"configs/scenarios/acql-50kg.yaml", "configs/scenarios/trot-50kg.yaml"}) {
    SCOPED_TRACE(path);
    const experiments::RunResult r = run_shortened(path, 1.0);
    const nlohmann::json& p = r.metrics.at("loop_profile_us");
    EXPECT_EQ(p.at("ticks").get<long>(), 1000);
    const double sum = p.at("simulator_measure").get<double>() + p.at("simulator_step").get<double>() +
                       p.at("controller").get<double>() + p.at("observer").get<double>();
    EXPECT_NEAR(p.at("total").get<double>(), sum, 1e-9 * sum);
    EXPECT_GT(p.at("estimator").get<double>(), 0.0);
    EXPECT_NEAR(p.at("controller").get<double>(),
                p.at("estimator").get<double>() + p.at("mpc").get<double>() + p.at("controller_other").get<double>(),
                1e-9 * p.at("controller").get<double>());
    if (std::string(path).find("acql") != std::string::npos)
      EXPECT_EQ(p.at("mpc").get<double>(), 0.0);
    else
      EXPECT_GT(p.at("mpc").get<double>(), 0.0);
  }
}

TEST(OpiPinnpcController, ScenarioOptions) {
  // The scenario's controller options: predictor, model, step_weight.
  experiments::Scenario sc = experiments::load_scenario("configs/scenarios/opi-pinnpc-50kg.yaml");
  EXPECT_EQ(sc.controller.name, "opi-pinnpc");
  EXPECT_EQ(sc.controller.predictor, "pinn");
  EXPECT_FALSE(sc.controller.step_weight.has_value());  // the predictor's tuned default
}

// The scenario runner with the SRB-RK4 predictor (configs/scenarios/opi-srb-50kg.yaml),
// shortened to 5 s: no fall, the identification block filled.
TEST(OpiPinnpcController, ScenarioRunWithTheSrbRk4Predictor) {
  EXPECT_EQ(experiments::load_scenario("configs/scenarios/opi-srb-50kg.yaml").controller.predictor, "srb-rk4");
  const experiments::RunResult r = run_shortened("configs/scenarios/opi-srb-50kg.yaml", 5.0);
  EXPECT_FALSE(r.fell);
  EXPECT_NEAR(r.metrics["identification"]["mass_est_kg"].get<double>(), 50.0, 0.02 * 50.0);
  EXPECT_LT(r.metrics["rmse_position_m"].get<double>(), 0.04);
  // The composite's forces: the force QP every trot tick, by the active set; none in the OPI phase.
  const nlohmann::json& fq = r.metrics["force_qp_solves"];
  EXPECT_GT(fq["active_set"].get<long>(), 1000);
  EXPECT_LT(fq["active_set"].get<long>(), r.metrics["loop_profile_us"]["ticks"].get<long>());
  EXPECT_EQ(fq["admm_fallback"].get<long>() + fq["failed"].get<long>(), 0);
}

// The composite's PID on the NMPC's plan (`pid_target: plan`, docs/opi-pinnpc.md): Kirin, 50 kg
// 0.05 m ahead, the default PINN, kf without sensor noise, a 150 N lateral push 2.5 s into the trot.
// Measured here: at the round-7 defaults (the plan) with the multi-gait default PINN of session 26
// 4.23 mm / 1.00 mrad, with the trot-only one before it 4.15 / 0.82 (session 23: 4.15 / 0.84); at the round-6
// gains (session 21) 4.26 / 0.91, with the reference target there 4.08 / 0.69. The test asserts no fall and about twice the measured errors: a target off the plan (another step,
// another time) destabilizes the trot or doubles them.
TEST(OpiPinnpcController, PidOnThePlanTrotsThroughAPush) {
  experiments::Scenario sc = experiments::parse_scenario(ConfigNode::from_string(
      "robot: models/kirin/kirin.xml\n"
      "controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-default.h5, pid_target: plan}\n"
      "duration: 9.5\nseed: 1\npayload: {mass: 50.0, com_offset: [0.05, 0.0, 0.0]}\n"
      "identification: {enabled: true, max_time: 3.0}\n"
      "reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
      "gait: {type: trot, period: 0.4, duty: 0.5}\nestimator: kf\n"
      "events:\n  - {time: 6.0, type: push, force: [0.0, 150.0, 0.0], duration: 0.2}\n",
      "plan.yaml"));
  EXPECT_EQ(sc.controller.pid_target, "plan");
  const nlohmann::json m = experiments::run_scenario(sc, experiments::RunOptions{}).metrics;
  ASSERT_FALSE(m["fell"].get<bool>());
  EXPECT_LT(m["rmse_position_m"].get<double>(), 0.008);
  EXPECT_LT(m["rmse_orientation_rad"].get<double>(), 0.002);
}

// The online adaptation in the closed loop (docs/pinn.md "Online adaptation"): the trot-trained
// PINN (models/pinn/kirin-trot.h5, the default until session 26) in a bound it was not trained on (Kirin, 50 kg, kf, sensor noise, 6 s of bound
// after the OPI phase and the stand), with and without `adaptation: rls`, at the round-3 gains
// the adaptation was measured at (at the round-4 defaults the offline model's bound is 3.54 mrad
// and rls does not improve it: 3.65). Measured here (main, 13.5 s runs): orientation 7.83 → 3.84
// mrad, position 5.13 → 4.04 mm, no reset. The test asserts
// no fall, no monitor reset, the adapted orientation RMSE below 0.75× the offline one, and the
// monitor's adapted one-step residual below the model's.
TEST(OpiPinnpcController, OnlineAdaptationImprovesTheTrotModelInABound) {
  const auto run = [](const std::string& adaptation) {
    experiments::Scenario sc = experiments::parse_scenario(ConfigNode::from_string(
        "robot: models/kirin/kirin.xml\n"
        "controller: {name: opi-pinnpc, predictor: pinn, model: models/pinn/kirin-trot.h5, adaptation: " +
            adaptation +
            // the round-3 gains (docs/tuning.md "Round 7": its defaults times these powers of two),
            // the PID on the reference as in round 3
            ", pid_target: reference, step_weight: 5.0e-5, gains: {q_pose: 0.125, q_twist: 8, r: 0.5, kp: 0.0625, "
            "kd: 4, ki: 0.125, qp_force: 4, qp_moment: 0.03125, qp_reg: 0.25}}\n"
            "duration: 9.5\nseed: 1\npayload: {mass: 50.0}\n"
            "identification: {enabled: true, max_time: 3.0}\n"
            "reference: {speed: 0.2, height: 0.38, pitch: -0.05, yaw: 2.95}\n"
            "gait: {type: bound}\nestimator: kf\n"
            "noise: {joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}\n",
        "bound.yaml"));
    return experiments::run_scenario(sc, experiments::RunOptions{}).metrics;
  };
  const nlohmann::json off = run("none"), on = run("rls");
  ASSERT_FALSE(off["fell"].get<bool>());
  ASSERT_FALSE(on["fell"].get<bool>());
  ASSERT_TRUE(on.contains("adaptation"));
  EXPECT_FALSE(off.contains("adaptation"));
  const double ori_off = off["rmse_orientation_rad"].get<double>(), ori_on = on["rmse_orientation_rad"].get<double>();
  EXPECT_LT(ori_on, 0.75 * ori_off) << "orientation RMSE " << ori_off << " -> " << ori_on;
  EXPECT_EQ(on["adaptation"]["resets"].get<int>(), 0);
  EXPECT_LT(on["adaptation"]["adapted_residual_rms"].get<double>(), on["adaptation"]["model_residual_rms"].get<double>());
  EXPECT_GT(on["adaptation"]["updates_ms"]["count"].get<int>(), 500);
}

// The standard 50 kg case (CoM 5 cm forward, never told to the controller): 0.5 s of standing,
// 10 s of trot. cmpc with the payload equally unknown (its tuned nominal defaults) on the same
// case, for the comparison.
TEST(L1MpcController, TrotsTheStandard50KgCaseAndBeatsCmpcWithTheUnknownPayload) {
  const experiments::RunResult r = run_shortened("configs/scenarios/l1-mpc-50kg.yaml", 10.5);
  const nlohmann::json& j = r.metrics;
  experiments::Scenario sc = experiments::load_scenario("configs/scenarios/l1-mpc-50kg.yaml");
  sc.controller.name = "cmpc";
  const nlohmann::json cmpc = experiments::run_scenario(sc, experiments::RunOptions{}).metrics;
  const double pos = j["rmse_position_m"].get<double>(), ori = j["rmse_orientation_rad"].get<double>();
  const double cmpc_pos = cmpc["rmse_position_m"].get<double>(), cmpc_ori = cmpc["rmse_orientation_rad"].get<double>();
  std::printf("50 kg at (0.05, 0): l1-mpc %.4f m %.4f rad, cmpc %.4f m %.4f rad\n", pos, ori, cmpc_pos, cmpc_ori);
  EXPECT_FALSE(j["fell"].get<bool>());
  EXPECT_EQ(j["tracked_samples"].get<int>(), 10000);  // 10 s of trot after the 0.5 s stand
  EXPECT_EQ(j["mpc_ms"]["count"].get<int>(), 1050);   // 100 Hz
  EXPECT_FALSE(j.contains("identification"));         // it identifies nothing
  EXPECT_LT(pos, kL1PositionBound);
  EXPECT_LT(ori, kL1OrientationBound);
  EXPECT_FALSE(cmpc["fell"].get<bool>());
  EXPECT_LT(pos, 0.5 * cmpc_pos);
  EXPECT_LT(ori, 0.5 * cmpc_ori);
}
