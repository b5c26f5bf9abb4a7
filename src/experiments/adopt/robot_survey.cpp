#include "experiments/adopt/robot_survey.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "common/error.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/scenario/setup.hpp"
#include "closed_loop/loop.hpp"
#include "locomotion/kinematic_inertial_estimator.hpp"
#include "sim/robot_map.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace {

nlohmann::json per_leg(const std::array<double, kNumLegs>& v) { return std::vector<double>(v.begin(), v.end()); }
nlohmann::json per_joint(const Vec12& v) { return std::vector<double>(v.data(), v.data() + kNumJoints); }

// The scenario every survey and calibration run starts from: the robot, standing at its own
// height, heading +x, ground-truth estimator, no identification phase, no noise.
Scenario base_scenario(const std::string& mjcf, const RobotDescription& robot) {
  Scenario sc;
  sc.file = "robot survey";
  sc.robot = mjcf;
  sc.estimator = "ground_truth";
  sc.identification.enabled = false;
  sc.reference.height = robot.stand_height;
  sc.reference.yaw = 0.0;
  return sc;
}

// ---------------------------------------------------------------------------------------------
// Survey

// Stands the robot with a centred payload of `payload_kg` (the stand controller told its mass).
StandRun stand_run(sim::Simulator& sim, const std::string& mjcf, double payload_kg, const SurveyOptions& o) {
  const RobotDescription& robot = sim.description();
  Scenario sc = base_scenario(mjcf, robot);
  sc.controller.name = controller_name(ControllerId::stand);
  sc.controller.mass_model = ControllerConfig::MassModel::True;
  sc.payload.mass_kg = payload_kg;
  sc.duration = o.stand_time;
  prepare_simulator(sc, sim);
  const auto controller = make_controller(sc, robot, payload_spec(sc.payload));
  closed_loop::FallCriteria fall;
  fall.reference_height_m = robot.stand_height;
  StandRun r;
  r.payload_kg = payload_kg;
  const long window_start = std::lround((o.stand_time - o.average_time) / sim.timestep());
  long n = 0;
  const closed_loop::LoopResult loop = closed_loop::run_loop(sim, *controller, o.stand_time, fall, [&](closed_loop::LoopTick& t) {
    if (t.k < window_start) return closed_loop::LoopControl::next;
    const auto contacts = sim.foot_contacts();
    for (int l = 0; l < kNumLegs; ++l) {
      r.penetration_m[l] += contacts[l].penetration_m;
      r.normal_force_N[l] += contacts[l].normal_force_N;
    }
    r.peak_effort = r.peak_effort.cwiseMax(t.m.tau.cwiseAbs());
    for (int j = 0; j < kNumJoints && r.first_saturated_joint < 0; ++j)
      if (std::abs(t.m.tau(j)) >= o.saturation * robot.effort_limit(j)) r.first_saturated_joint = j;
    r.base_height_m += t.m.p_WB.z();
    ++n;
    return closed_loop::LoopControl::next;
  });
  r.fell = loop.fell;
  if (n > 0) {
    for (int l = 0; l < kNumLegs; ++l) {
      r.penetration_m[l] /= static_cast<double>(n);
      r.normal_force_N[l] /= static_cast<double>(n);
    }
    r.base_height_m /= static_cast<double>(n);
  }
  r.saturated = r.first_saturated_joint >= 0;
  return r;
}

bool stands(const StandRun& r) { return !r.fell && !r.saturated; }

double mean4(const std::array<double, kNumLegs>& v) { return (v[0] + v[1] + v[2] + v[3]) / kNumLegs; }

// Least-squares slope of the feet's normal force on their penetration over the runs that stood.
double tangent_stiffness(const std::vector<StandRun>& runs) {
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const StandRun& r : runs) {
    if (r.fell) continue;
    for (int l = 0; l < kNumLegs; ++l) {
      const double x = r.penetration_m[l], y = r.normal_force_N[l];
      n += 1;
      sx += x, sy += y, sxx += x * x, sxy += x * y;
    }
  }
  const double den = n * sxx - sx * sx;
  return den > 0.0 ? (n * sxy - sx * sy) / den : 0.0;
}

// The largest standing payload: beyond the ladder in its steps while the robot stands, then a
// bisection of the bracket [stood, failed].
void search_max_payload(sim::Simulator& sim, const std::string& mjcf, const SurveyOptions& o, RobotSurvey& s,
                        const std::vector<std::string>& joint_names) {
  const double bound = s.payload_bound_kg, step = bound / o.payload_steps, cap = o.search_factor * bound;
  double ok = -1.0, failed = -1.0;
  const StandRun* failure = nullptr;
  for (const StandRun& r : s.stands) {
    if (!stands(r)) {
      failed = r.payload_kg;
      break;
    }
    ok = r.payload_kg;
  }
  for (double m = bound + step; failed < 0.0 && m <= cap + 1e-9; m += step) {
    s.stands.push_back(stand_run(sim, mjcf, m, o));
    if (stands(s.stands.back())) ok = m;
    else failed = m;
  }
  while (failed >= 0.0 && failed - std::max(ok, 0.0) > o.search_resolution * bound) {
    const double mid = 0.5 * (std::max(ok, 0.0) + failed);
    s.stands.push_back(stand_run(sim, mjcf, mid, o));
    if (stands(s.stands.back())) ok = mid;
    else failed = mid;
  }
  s.max_standing_payload_kg = std::max(ok, 0.0);
  if (failed < 0.0) {
    s.max_standing_payload_limit = "none within " + format_value(cap) + " kg";
    return;
  }
  for (const StandRun& r : s.stands)
    if (r.payload_kg == failed) failure = &r;
  if (failure->fell) {
    s.max_standing_payload_limit = "fall";
    return;
  }
  s.max_standing_payload_limit = "effort limit of " + joint_names[static_cast<std::size_t>(failure->first_saturated_joint)];
}

}  // namespace

void SurveyOptions::validate() const {
  const char* src = "survey options";
  require_setting(payload_steps >= 1 && payload_steps <= 100, src, "payload_steps", "an integer in [1, 100]", payload_steps);
  require_setting(std::isfinite(average_time) && average_time > 0.0, src, "average_time", "a time > 0 s", average_time);
  require_setting(std::isfinite(stand_time) && stand_time > average_time, src, "stand_time", "a time > average_time s",
                  stand_time);
  require_setting(std::isfinite(search_factor) && search_factor >= 1.0, src, "search_factor", "a factor ≥ 1",
                  search_factor);
  require_setting(search_resolution > 0.0 && search_resolution <= 1.0, src, "search_resolution", "a fraction in (0, 1]",
                  search_resolution);
  require_setting(saturation > 0.0 && saturation <= 1.0, src, "saturation", "a fraction in (0, 1]", saturation);
}

nlohmann::json StandRun::to_json() const {
  return {{"payload_kg", payload_kg},         {"fell", fell},
          {"saturated", saturated},           {"first_saturated_joint", first_saturated_joint},
          {"penetration_m", per_leg(penetration_m)},
          {"normal_force_N", per_leg(normal_force_N)}, {"peak_effort", per_joint(peak_effort)},
          {"base_height_m", base_height_m}};
}

nlohmann::json RobotSurvey::to_json() const {
  nlohmann::json runs = nlohmann::json::array();
  for (const StandRun& r : stands) runs.push_back(r.to_json());
  return {{"model_file", model_file},
          {"mass_kg", mass_kg},
          {"leg_mass_kg", leg_mass_kg},
          {"knee", knee},
          {"foot_radius_m", foot_radius_m},
          {"payload_bound_kg", payload_bound_kg},
          {"keyframe_foot_clearance_m", keyframe_foot_clearance_m},
          {"keyframe_corrected", keyframe_corrected},
          {"stand_height_m", stand_height_m},
          {"penetration_unloaded_m", penetration_unloaded_m},
          {"penetration_at_bound_m", penetration_at_bound_m},
          {"normal_force_at_bound_N", normal_force_at_bound_N},
          {"contact_stiffness_secant_N_per_m", contact_stiffness_secant_N_per_m},
          {"contact_stiffness_tangent_N_per_m", contact_stiffness_tangent_N_per_m},
          {"effort_at_bound", per_joint(effort_at_bound)},
          {"effort_limit", per_joint(effort_limit)},
          {"headroom", per_joint(headroom)},
          {"min_headroom", min_headroom},
          {"min_headroom_joint", min_headroom_joint},
          {"bound_standable", bound_standable},
          {"max_standing_payload_kg", max_standing_payload_kg},
          {"max_standing_payload_limit", max_standing_payload_limit},
          {"stand_runs", runs}};
}

RobotSurvey survey_robot(const std::string& mjcf, const SurveyOptions& o) {
  o.validate();
  sim::Simulator sim(mjcf);
  const RobotDescription& robot = sim.description();
  const sim::RobotMap map = sim::load_robot_map(mjcf);
  std::vector<std::string> joint_names;
  for (const auto& leg : map.legs) joint_names.insert(joint_names.end(), leg.joints.begin(), leg.joints.end());
  RobotSurvey s;
  s.model_file = mjcf;
  s.mass_kg = robot.mass_total;
  s.leg_mass_kg = mean4(robot.mass_leg);
  s.knee = robot.knee == KneeType::revolute ? "revolute" : "prismatic";
  s.foot_radius_m = robot.foot_radius;
  s.payload_bound_kg = robot.payload_mass_max;
  s.keyframe_foot_clearance_m = robot.keyframe_foot_clearance;
  s.keyframe_corrected = robot.keyframe_height_shift != 0.0;
  s.stand_height_m = robot.stand_height;
  s.effort_limit = robot.effort_limit;
  for (int k = 0; k <= o.payload_steps; ++k)
    s.stands.push_back(stand_run(sim, mjcf, s.payload_bound_kg * k / o.payload_steps, o));
  const StandRun& unloaded = s.stands.front();
  const StandRun& at_bound = s.stands.back();
  s.penetration_unloaded_m = mean4(unloaded.penetration_m);
  s.penetration_at_bound_m = mean4(at_bound.penetration_m);
  s.normal_force_at_bound_N = mean4(at_bound.normal_force_N);
  s.contact_stiffness_secant_N_per_m = s.penetration_at_bound_m > 0.0 ? s.normal_force_at_bound_N / s.penetration_at_bound_m : 0.0;
  s.contact_stiffness_tangent_N_per_m = tangent_stiffness(s.stands);
  s.effort_at_bound = at_bound.peak_effort;
  s.headroom = (1.0 - at_bound.peak_effort.array() / robot.effort_limit.array()).matrix();
  Eigen::Index j = 0;
  s.min_headroom = s.headroom.minCoeff(&j);
  s.min_headroom_joint = joint_names[static_cast<std::size_t>(j)];
  s.bound_standable = stands(at_bound);
  search_max_payload(sim, mjcf, o, s, joint_names);
  return s;
}

}  // namespace pinnpc::experiments
