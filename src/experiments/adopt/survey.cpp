// `pinnpc adopt` stages 1-2: the robot measured (experiments/adopt/robot_survey.hpp survey_robot) and
// the estimator calibrated on it (calibrate_estimator), their results into the robot's map.
#include <algorithm>

#include "common/error.hpp"
#include "common/text.hpp"
#include "experiments/adopt/stages.hpp"
#include "experiments/adopt/robot_survey.hpp"
#include "sim/robot_map.hpp"

namespace pinnpc::experiments::adoption {

namespace fs = std::filesystem;
using nlohmann::json;

void stage_survey(Context& ctx) {
  const fs::path result = ctx.out / "survey.json";
  if (fs::exists(result)) return;
  ctx.stage(1, "masses, keyframe, foot compliance, torque headroom, the largest standing payload");
  const RobotSurvey s = survey_robot(ctx.mjcf);
  json j = s.to_json();
  // The scenario bound: the largest payload it stands with, never above the map's bound (its own
  // or the default 4.5 × the robot's mass): a search that stood to its cap found no limit there.
  const double stand_max = s.max_standing_payload_kg;
  const double bound = std::min(ctx.robot.payload_mass_max, stand_max);
  j["payload_stand_max_kg"] = bound;
  if (bound > 0.0) ctx.update_map([&](sim::RobotMap& m) { m.payload_mass_max = bound; });
  write_json_file(result, j);
  if (s.keyframe_corrected)
    ctx.say("survey: the keyframe put the feet " + format_general(s.keyframe_foot_clearance_m * 1e3, 3) +
            " mm off the floor; the robot stands with them on it, base height " + format_general(s.stand_height_m, 4) + " m");
  ctx.say("survey: stands with up to " + format_general(stand_max, 4) + " kg (" + s.max_standing_payload_limit +
          "); foot penetration " + format_general(s.penetration_at_bound_m * 1e3, 3) + " mm at the bound; least torque headroom " +
          format_general(s.min_headroom, 3) + " (" + s.min_headroom_joint + ")");
}

void stage_calibrate(Context& ctx) {
  const fs::path result = ctx.out / "calibration.json";
  if (fs::exists(result)) return;
  ctx.stage(2, "the Kalman filter's contact model and covariances from the robot's stance data");
  EstimatorCalibrationOptions o;
  if (ctx.options.quick) {
    o.search_passes = 1;
    o.closed_loop_seeds = 1;
  }
  const json state = read_json_file(ctx.out / "map.json");
  if (state.contains("previous_estimator"))
    for (const auto& f : kEstimatorCalibrationFields)
      if (state["previous_estimator"].contains(f.name)) o.incumbent.*f.member = state["previous_estimator"][f.name].get<double>();
  const EstimatorCalibrationResult r = calibrate_estimator(ctx.mjcf, o);
  ctx.update_map([&](sim::RobotMap& m) { m.estimator = r.calibration; });
  write_json_file(result, r.to_json());
  ctx.say("calibrate: " + std::string(r.closed_loop_choice_name()) + " taken by the closed-loop check; held-out estimator "
          "position RMSE " + format_general(r.holdout_before.position_rmse_m * 1e3, 3) +
          " -> " + format_general(r.holdout_after.position_rmse_m * 1e3, 3) + " mm, velocity " +
          format_general(r.holdout_before.velocity_rmse_mps * 1e3, 3) + " -> " +
          format_general(r.holdout_after.velocity_rmse_mps * 1e3, 3) + " mm/s");
}

}  // namespace pinnpc::experiments::adoption
