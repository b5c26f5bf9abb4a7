#include <algorithm>
// survey_robot and calibrate_estimator (experiments/adopt/robot_survey.hpp) on Kirin (hard feet, the
// hand calibration of docs/estimator.md) and the go-class robot (soft feet, revolute knees).
// Bounds are the measured figures with the margins stated beside them (docs/estimator.md
// "Calibration on another robot" has the measurements and their commands).
#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "common/error.hpp"
#include "experiments/adopt/robot_survey.hpp"

using namespace pinnpc;
using namespace pinnpc::experiments;

namespace {
const std::string kModels = std::string(PINNPC_SOURCE_DIR) + "/models/";
}  // namespace

// go-class (measured: penetration 17.6 mm unloaded, 22.9 mm with the 26 kg bound; the calves
// the least headroom, 0.54; stands at most 60.1 kg, stopped by the RL calf motor).
TEST(RobotSurvey, GoClassIsMeasured) {
  const RobotSurvey s = survey_robot(kModels + "go-class/go-class.xml");
  std::printf("%s\n", s.to_json().dump().c_str());
  EXPECT_NEAR(s.mass_kg, 12.984, 1e-9);  // 5.204 + 4 × (0.68 + 1.009 + 0.256)
  EXPECT_NEAR(s.leg_mass_kg, 1.945, 1e-9);
  EXPECT_EQ(s.knee, "revolute");
  EXPECT_FALSE(s.keyframe_corrected);
  EXPECT_LT(std::abs(s.keyframe_foot_clearance_m), 1e-6);
  EXPECT_DOUBLE_EQ(s.payload_bound_kg, 26.0);
  // soft feet: tens of mm under load (± 25 % of the measured), softer per newton as they sink
  EXPECT_NEAR(s.penetration_unloaded_m, 0.0176, 0.25 * 0.0176);
  EXPECT_NEAR(s.penetration_at_bound_m, 0.0229, 0.25 * 0.0229);
  EXPECT_GT(s.contact_stiffness_tangent_N_per_m, 2.0 * s.contact_stiffness_secant_N_per_m);
  // standing with the bound: the weight on the feet, the calves the most loaded joints
  EXPECT_NEAR(4.0 * s.normal_force_at_bound_N, (12.984 + 26.0) * 9.81, 0.01 * (12.984 + 26.0) * 9.81);
  EXPECT_TRUE(s.bound_standable);
  EXPECT_NEAR(s.min_headroom, 0.54, 0.05);
  EXPECT_NE(s.min_headroom_joint.find("calf"), std::string::npos) << s.min_headroom_joint;
  // the largest standing payload: above the bound, found (not the search's cap), to 5 % of the bound
  EXPECT_GT(s.max_standing_payload_kg, 26.0);
  EXPECT_LT(s.max_standing_payload_kg, 3.0 * 26.0);
  EXPECT_NE(s.max_standing_payload_limit.find("effort limit of"), std::string::npos) << s.max_standing_payload_limit;
}

// Kirin: hard feet (≈ 1 mm), its bound 225 kg within the motors.
TEST(RobotSurvey, KirinIsMeasured) {
  SurveyOptions o;
  o.search_factor = 1.0;  // the ladder only
  const RobotSurvey s = survey_robot(kModels + "kirin/kirin.xml", o);
  EXPECT_EQ(s.knee, "prismatic");
  EXPECT_LT(s.penetration_at_bound_m, 0.003);  // docs/robot.md: < 3 mm under 275 kg
  EXPECT_TRUE(s.bound_standable);
  EXPECT_GT(s.min_headroom, 0.6);  // docs/robot.md: at most 26 % of any limit with 225 kg centred
  EXPECT_DOUBLE_EQ(s.max_standing_payload_kg, 225.0);
  EXPECT_EQ(s.max_standing_payload_limit, "none within 225 kg");
}

TEST(RobotSurvey, OptionsAreValidated) {
  SurveyOptions o;
  o.stand_time = 0.2;
  try {
    o.validate();
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("survey options: stand_time: expected a time > average_time s, got 0.2"),
              std::string::npos) << e.what();
  }
  EstimatorCalibrationOptions c;
  c.search_factor = 1.0;
  EXPECT_THROW(c.validate(), InputError);
  c = EstimatorCalibrationOptions{};
  c.closed_loop_seeds = 0;
  EXPECT_THROW(c.validate(), InputError);
  c = EstimatorCalibrationOptions{};
  c.closed_loop_margin = 0.5;
  EXPECT_THROW(c.validate(), InputError);
}

// The closed-loop check keeps its reference unless a candidate is better by more than the margin,
// then takes the lowest of those that are: kirin-light's session-21 RMSEs (code ramp, scanned
// ramp, incumbent; mm) with the incumbent the reference keep it at a 2 % margin and take the
// scanned ramp (1.8 % lower) without one.
TEST(EstimatorCalibration, TheCheckReplacesItsReferenceOnlyBeyondTheMargin) {
  const std::vector<double> kirin_light = {6.110, 5.998, 6.108};
  EXPECT_EQ(closed_loop_pick(kirin_light, 2, 0.02), 2);
  EXPECT_EQ(closed_loop_pick(kirin_light, 2, 0.0), 1);
  EXPECT_EQ(closed_loop_pick(kirin_light, 1, 0.02), 1);
  const std::vector<double> spread = {10.0, 8.0, 9.9, 7.0};  // two clear the bar of 9.8: the lower is taken
  EXPECT_EQ(closed_loop_pick(spread, 0, 0.02), 3);
  EXPECT_EQ(closed_loop_pick(spread, 2, 0.2), 3);              // 7.0 < 0.8 × 9.9 = 7.92; 8.0 is not
  EXPECT_EQ(closed_loop_pick(spread, 3, 0.02), 3);              // the lowest is the reference
  EXPECT_THROW(closed_loop_pick(spread, 4, 0.02), std::invalid_argument);
  EXPECT_THROW(closed_loop_pick(spread, -1, 0.02), std::invalid_argument);
}

// Kirin: the proportional fit is the hand calibration of docs/estimator.md (4.1e5 N/m from
// per-run F/δ of 3.6–4.2e5: ± 10 %; measured 3.95e5, runs 3.57e5 and 4.14e5), the affine one
// its 0.30–0.43 mm + 1.5–1.9 µm/N (measured 0.36 mm + 1.59 µm/N, R² 0.92 against 0.58: chosen), and the
// calibrated filter is no worse than the hand-calibrated one on the held-out run (measured
// 0.233 against 0.241 mm, 1.21 against 1.23 mm/s; 2 % margin).
TEST(EstimatorCalibration, KirinsFittedStiffnessIsTheHandCalibration) {
  EstimatorCalibrationOptions o;
  o.closed_loop_seeds = 1;  // the fit is under test here, not the check's ranking (one seed: a third of its runs)
  const EstimatorCalibrationResult r = calibrate_estimator(kModels + "kirin/kirin.xml", o);
  std::printf("%s\n", r.to_json().dump().c_str());
  EXPECT_NEAR(r.proportional_stiffness_N_per_m, 4.1e5, 0.1 * 4.1e5);
  for (const double k : r.run_stiffness_N_per_m) EXPECT_NEAR(k, 3.9e5, 0.1 * 3.9e5);
  EXPECT_GT(r.affine_offset_m, 0.0002);
  EXPECT_LT(r.affine_offset_m, 0.0005);
  EXPECT_NEAR(1e6 / r.affine_stiffness_N_per_m, 1.7, 0.3);  // µm/N
  EXPECT_NEAR(r.rolling_fraction_fit, 0.5, 0.05);  // measured 0.51: MuJoCo's contact point, the code default
  EXPECT_LT(r.creep_fit_r2, 0.05);  // Kirin's stiff feet show no creep: the check does not try it
  EXPECT_EQ(r.closed_loop_candidates, (std::vector<std::string>{"code_ramp", "scanned_ramp"}));
  EXPECT_EQ(r.calibration.foot_creep_rate.value_or(1.0), 0.0);
  EXPECT_LE(r.holdout_after.position_rmse_m, 1.02 * r.holdout_before.position_rmse_m);
  EXPECT_LE(r.holdout_after.velocity_rmse_mps, 1.02 * r.holdout_before.velocity_rmse_mps);
}

// go-class: with Kirin's constants the filter reads the base 24 mm high (the feet sink ≈ 23 mm);
// calibrated (the affine compression model: R² 0.11 against −4.2 for the proportional one, and a
// touchdown ramp of 0.14 s: the soft foot sinks at up to 0.9 m/s for 40 ms after touchdown and
// rebounds until ≈ 0.14 s), on the held-out run: position 27.0 → 0.77 mm, velocity 28.2 → 2.0 mm/s,
// height bias 24.2 → −0.2 mm (measured factors 35, 14, 108; asserted ≥ 20, 8, 20; with the code's
// 0.03 s ramp they were 21, 4.1, 75). The rolling fit is MuJoCo's contact point (measured 0.537)
// once the shank rate has the revolute knee's rate (0.93 without it).
TEST(EstimatorCalibration, GoClassCalibrationBeatsKirinsConstants) {
  EstimatorCalibrationOptions o;
  o.closed_loop_seeds = 1;  // the first seed's check, as measured below (`pinnpc adopt` runs three)
  const EstimatorCalibrationResult r = calibrate_estimator(kModels + "go-class/go-class.xml", o);
  std::printf("%s\n", r.to_json().dump().c_str());
  EXPECT_GT(r.holdout_before.height_bias_m, 0.015);
  EXPECT_EQ(r.compression_model, "affine");
  EXPECT_GT(r.holdout_before.position_rmse_m, 20.0 * r.holdout_after.position_rmse_m);
  EXPECT_GT(r.holdout_before.velocity_rmse_mps, 8.0 * r.holdout_after.velocity_rmse_mps);
  // The foot's settling, measured: fast in the first 50 ms, at rest (< 5 cm/s) from 150 ms; the
  // scan's ramp lies beyond the sinking (the code's 0.03 s ramp trusts a foot still sinking).
  ASSERT_GE(r.settle_speed_mps.size(), 16u);
  EXPECT_GT(*std::max_element(r.settle_speed_mps.begin(), r.settle_speed_mps.begin() + 5), 0.5);
  EXPECT_LT(r.settle_speed_mps[15], 0.05);
  ASSERT_TRUE(r.calibration.trust_ramp_time.has_value());
  EXPECT_GE(*r.calibration.trust_ramp_time, 0.07);
  EXPECT_NEAR(r.planned_stance_s, 0.2, 1e-6);
  // The soft feet creep against the force they transmit: the contact points' horizontal velocity
  // against the horizontal ground force, c = −4.2e-4 m/(s·N), R² 0.14 (Kirin: 2e-7, R² 0.002), so
  // the check also tries the scanned ramp modelling 1/16 and 1/8 of it.
  EXPECT_LT(r.creep_rate_fit, 0.0);
  EXPECT_GE(r.creep_fit_r2, 0.05);
  ASSERT_EQ(r.closed_loop_candidates.size(), 4u);
  EXPECT_EQ(r.closed_loop_candidates[3], "scanned_ramp+creep/8");
  // The closed-loop check (10 s trots, the filter in the loop, cmpc + acql) takes the scanned ramp
  // with 1/8 of the creep: tracking 5.59 mm, 5.74 without the creep, 10.4 with the code's 0.03 s
  // ramp (the two controllers' sums, measured; asserted: a scanned-ramp candidate is taken, at
  // least 15 % better than the code's ramp, and the creep modelled is the candidate's).
  EXPECT_GE(r.closed_loop_choice, 1);
  EXPECT_NE(r.closed_loop_candidates[r.closed_loop_choice], "code_ramp");
  EXPECT_LT(r.closed_loop_position_rmse_m[r.closed_loop_choice], 0.85 * r.closed_loop_position_rmse_m[0]);
  if (r.closed_loop_choice >= 2) {
    ASSERT_TRUE(r.calibration.foot_creep_rate.has_value());
    EXPECT_NEAR(*r.calibration.foot_creep_rate, (r.closed_loop_choice == 2 ? 1.0 / 16 : 1.0 / 8) * r.creep_rate_fit, 1e-15);
  }
  EXPECT_GT(std::abs(r.holdout_before.height_bias_m), 20.0 * std::abs(r.holdout_after.height_bias_m));
  EXPECT_NEAR(r.holdout_after.forward_speed_ratio, 1.0, 0.03);
  EXPECT_NEAR(r.rolling_fraction_fit, 0.5, 0.1);
  for (const auto& f : kEstimatorCalibrationFields) EXPECT_TRUE((r.calibration.*f.member).has_value()) << f.name;
}
