#include "experiments/campaigns/trials.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <stdexcept>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/random.hpp"
#include "common/robot_description.hpp"
#include "common/text.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/scenario/controller_registry.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// docs/ident.md's "noise on" values (noise: true).
constexpr const char* kNoiseYaml =
    "{joint_torque: 0.02, joint_velocity: 0.02, imu_gyro: 0.0055, imu_acc: 0.04, imu_orientation: 0.001}";
constexpr double kLogRateHz = 10.0;  // log.csv of the runs: kept small (the summary reads metrics.json)

double round_to(double v, int decimals) {
  const double s = std::pow(10.0, decimals);
  const double r = std::round(v * s) / s;
  return r == 0.0 ? 0.0 : r;  // no "-0.000"
}

void parse_controllers(const ConfigNode& root, TrialsConfig& c) {
  const ConfigNode list = root.node("controllers");
  if (!list.is_sequence() || list.size() == 0)
    list.fail("", "expected a list of scenario controller values, e.g. [" + controller_name(ControllerId::acql) + ", " +
                      scenario_yaml(variant_entry(VariantId::opi_pinnpc)) + "]");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode e = list.element(i);
    CampaignController k;
    k.config = parse_controller(e);
    k.value_yaml = flow_yaml(e.yaml());
    k.label = "c" + std::to_string(i) + "-" + k.config.name;
    for (const CampaignController& other : c.controllers)
      if (other.value_yaml == k.value_yaml) e.fail("", "expected each controller once, got '" + k.value_yaml + "' twice");
    c.controllers.push_back(k);
  }
}

// pinnpc sim's scenario parser checks `robot` (it resolves it like a scenario's).
std::string parse_robot(const ConfigNode& root) {
  YAML::Node probe(YAML::NodeType::Map);
  probe["robot"] = root.get_string("robot");
  probe["controller"] = controller_name(ControllerId::stand);
  probe["duration"] = 1.0;
  const Scenario s = parse_scenario(ConfigNode(probe, root.file(), ""));
  return fs::absolute(s.robot).lexically_normal().string();
}

double uniform(std::mt19937_64& rng, const Range& r) {
  return r.at(uniform01(rng));
}

std::string run_name(const TrialsConfig& c, const CampaignController& k, int trial) {
  const int width = std::max(4, static_cast<int>(std::to_string(c.trials - 1).size()));
  char b[32];
  std::snprintf(b, sizeof b, "t%0*d", width, trial);
  return k.label + "/" + b;
}

json stats(std::vector<double> v) {
  if (v.empty()) return json{{"median", nullptr}, {"p90", nullptr}, {"max", nullptr}};
  std::sort(v.begin(), v.end());
  auto q = [&](double p) {  // linear interpolation between order statistics (numpy's default)
    const double pos = p * static_cast<double>(v.size() - 1);
    const std::size_t i = static_cast<std::size_t>(pos);
    return i + 1 < v.size() ? v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
  };
  return json{{"median", q(0.5)}, {"p90", q(0.9)}, {"max", v.back()}};
}

std::string csv_number(const json& j) { return j.is_number() ? format_general(j.get<double>(), 9) : ""; }

// `payload:`'s realism keys: com_offset_z, box_scale, motion {probability, slosh_share, fraction, range,
// frequency, damping_ratio, friction}.
void parse_payload_realism(const ConfigNode& p, TrialsConfig& c) {
  c.com_offset_z = get_range(p, "com_offset_z", -0.5, 0.5, c.com_offset_z);
  c.box_given = p.has("box_scale");
  c.box_scale = get_range(p, "box_scale", 0.1, 5.0, c.box_scale);
  if (auto m = p.child_opt("motion")) {
    c.motion_probability = m->get_double_in("probability", 0.0, 1.0);
    c.slosh_share = m->get_double_in("slosh_share", 0.0, 1.0, c.slosh_share);
    c.motion_fraction = get_range(*m, "fraction", 0.01, 1.0, c.motion_fraction);
    c.motion_range = get_range(*m, "range", 0.001, 0.3, c.motion_range);
    c.motion_frequency = get_range(*m, "frequency", 0.2, 20.0, c.motion_frequency);
    c.motion_damping = get_range(*m, "damping_ratio", 0.0, 2.0, c.motion_damping);
    c.motion_friction = get_range(*m, "friction", 0.0, 1.0, c.motion_friction);
    m->finish();
  }
}

// The top-level realism keys: profile, actuators (a fixed mapping, checked as a scenario's),
// ground_friction, mismatch (ranges).
void parse_realism(const ConfigNode& root, TrialsConfig& c) {
  c.profile = root.get_string("profile", c.profile);
  if (c.profile != "ideal" && c.profile != "realistic")
    root.fail("profile", "expected ideal or realistic, got '" + c.profile + "'");
  if (auto a = root.node_opt("actuators")) {
    parse_actuators(*a, sim::ActuatorSpec{});
    c.actuators_yaml = flow_yaml(a->yaml());
  }
  c.friction_given = root.has("ground_friction");
  c.ground_friction = get_range(root, "ground_friction", 0.05, 3.0, c.ground_friction);
  if (auto x = root.child_opt("mismatch")) {
    c.mismatch_given = true;
    c.mm_torso_mass = get_range(*x, "torso_mass", -0.5, 1.0, c.mm_torso_mass);
    c.mm_leg_mass = get_range(*x, "leg_mass", -0.5, 1.0, c.mm_leg_mass);
    c.mm_inertia = get_range(*x, "inertia", -0.5, 1.0, c.mm_inertia);
    c.mm_com_shift_xy = get_range(*x, "com_shift_xy", -0.1, 0.1, c.mm_com_shift_xy);
    c.mm_leg_length = get_range(*x, "leg_length", -0.05, 0.05, c.mm_leg_length);
    c.mm_motor_strength = get_range(*x, "motor_strength", -0.5, 0.5, c.mm_motor_strength);
    x->finish();
  }
}

// The realism values of a trial, after every other draw (their order fixed whatever the ranges).
void draw_realism(const TrialsConfig& c, std::mt19937_64& rng, TrialDraw& d, const Vec3& payload_box) {
  d.com_z = round_to(uniform(rng, c.com_offset_z), 4);
  for (int i = 0; i < 3; ++i) {
    const double scale = uniform(rng, c.box_scale);
    d.box(i) = c.box_given ? round_to(scale * payload_box(i), 4) : 0.0;
  }
  const bool moving = uniform(rng, Range{0.0, 1.0}) < c.motion_probability;
  const bool slosh = uniform(rng, Range{0.0, 1.0}) < c.slosh_share;
  d.motion_fraction = round_to(uniform(rng, c.motion_fraction), 3);
  d.motion_range = round_to(uniform(rng, c.motion_range), 4);
  d.motion_frequency = round_to(uniform(rng, c.motion_frequency), 3);
  d.motion_damping = round_to(uniform(rng, c.motion_damping), 3);
  d.motion_friction = round_to(uniform(rng, c.motion_friction), 3);
  d.motion = moving ? (slosh ? "slosh" : "slide") : "none";
  const double mu = round_to(uniform(rng, c.ground_friction), 3);
  d.friction = c.friction_given ? mu : 0.0;
  d.mm_torso_mass = round_to(uniform(rng, c.mm_torso_mass), 4);
  d.mm_leg_mass = round_to(uniform(rng, c.mm_leg_mass), 4);
  d.mm_inertia = round_to(uniform(rng, c.mm_inertia), 4);
  d.mm_com_x = round_to(uniform(rng, c.mm_com_shift_xy), 4);
  d.mm_com_y = round_to(uniform(rng, c.mm_com_shift_xy), 4);
  for (double& v : d.mm_leg_length) v = round_to(uniform(rng, c.mm_leg_length), 5);
  for (double& v : d.mm_motor_strength) v = round_to(uniform(rng, c.mm_motor_strength), 4);
}

std::string numbers_yaml(const double* v, std::size_t n, int decimals) {
  std::string s = "[";
  for (std::size_t i = 0; i < n; ++i) s += (i ? ", " : "") + format_fixed(v[i], decimals);
  return s + "]";
}

// The realism lines of a trial's scenario (none for a config without them).
void write_realism_yaml(std::ostringstream& s, const TrialsConfig& c, const TrialDraw& d) {
  if (c.profile != "ideal") s << "profile: " << c.profile << '\n';
  if (!c.actuators_yaml.empty()) s << "actuators: " << c.actuators_yaml << '\n';
  if (c.mismatch_given)
    s << "mismatch: {torso_mass: " << format_fixed(d.mm_torso_mass, 4) << ", leg_mass: " << format_fixed(d.mm_leg_mass, 4)
      << ", inertia: " << format_fixed(d.mm_inertia, 4) << ", com_shift: [" << format_fixed(d.mm_com_x, 4) << ", "
      << format_fixed(d.mm_com_y, 4) << ", 0], leg_length: " << numbers_yaml(d.mm_leg_length.data(), kNumLegs, 5)
      << ", motor_strength: " << numbers_yaml(d.mm_motor_strength.data(), kNumJoints, 4) << "}\n";
}

// The payload's mapping in a trial's scenario: mass, offset (with its drawn height), box, motion.
std::string payload_yaml(const TrialDraw& d, const std::string& offset) {
  std::ostringstream s;
  s << "{mass: " << format_fixed(d.mass, 3) << ", com_offset: " << offset;
  if (d.box(0) > 0.0) s << ", box_size: " << numbers_yaml(d.box.data(), 3, 4);
  if (d.motion == "slosh")
    s << ", motion: {type: slosh, fraction: " << format_fixed(d.motion_fraction, 3) << ", range: "
      << format_fixed(d.motion_range, 4) << ", frequency: " << format_fixed(d.motion_frequency, 3)
      << ", damping_ratio: " << format_fixed(d.motion_damping, 3) << "}";
  else if (d.motion == "slide")
    s << ", motion: {type: slide, fraction: " << format_fixed(d.motion_fraction, 3) << ", range: "
      << format_fixed(d.motion_range, 4) << ", friction: " << format_fixed(d.motion_friction, 3) << "}";
  s << "}";
  return s.str();
}

}  // namespace

TrialsConfig parse_trials_config(const ConfigNode& root, const std::string& text) {
  if (!root.is_map()) root.fail("", "expected a mapping of trials keys (docs/trials.md)");
  TrialsConfig c;
  c.file = root.file();
  c.text = text;
  c.robot = parse_robot(root);
  const RobotDescription& robot = robot_description(c.robot);
  // Robot-dependent defaults (Kirin: [25, 225] kg, 0.38 m).
  c.payload_mass = {0.5 * robot.mass_total, robot.payload_mass_max};
  c.height = {robot.stand_height, robot.stand_height};
  c.lost_tracking_m = default_lost_tracking_m(robot);
  c.trials = root.get_int("trials");
  if (c.trials < 1 || c.trials > 100000)
    root.fail("trials", "expected a number of trials in [1, 100000], got " + std::to_string(c.trials));
  c.seed = root.get_int("seed", c.seed);
  parse_controllers(root, c);
  c.duration = root.get_double_in("duration", 1e-3, 3600.0);
  c.lost_tracking_m = root.get_double_in("lost_tracking", 1e-3, 10.0, c.lost_tracking_m);
  if (auto p = root.child_opt("payload")) {
    c.payload_mass = get_range(*p, "mass", 0.0, robot.payload_mass_max, c.payload_mass);
    c.com_offset_xy = get_range(*p, "com_offset_xy", -0.5, 0.5, c.com_offset_xy);
    parse_payload_realism(*p, c);
    p->finish();
  }
  if (auto r = root.child_opt("reference")) {
    c.speed = get_range(*r, "speed", -1.0, 1.0, c.speed);
    c.yaw = get_range(*r, "yaw", -M_PI, M_PI, c.yaw);
    c.height = get_range(*r, "height", 0.2, 0.5, c.height);
    c.pitch = get_range(*r, "pitch", -0.3, 0.3, c.pitch);
    r->finish();
  }
  bool events = false;
  if (auto p = root.child_opt("pushes")) {
    const Range count = get_range(*p, "count", 0.0, 20.0, Range{0.0, 0.0});
    if (count.lo != std::floor(count.lo) || count.hi != std::floor(count.hi))
      p->fail("count", "expected integers, got [" + format_value(count.lo) + ", " + format_value(count.hi) + "]");
    c.push_count = {static_cast<int>(count.lo), static_cast<int>(count.hi)};
    // |force| of a scenario push: at most 5000 N.
    c.push_force = get_range(*p, "force", 0.0, 5000.0, c.push_force);
    c.push_duration = get_range(*p, "duration", 1e-3, 10.0, c.push_duration);
    p->finish();
    events = events || c.push_count.second > 0;
  }
  if (auto p = root.child_opt("payload_change")) {
    c.change_probability = p->get_double_in("probability", 0.0, 1.0);
    c.change_mass = get_range(*p, "mass", 0.0, robot.payload_mass_max, c.change_mass);
    p->finish();
    events = events || c.change_probability > 0.0;
  }
  c.event_window = {std::min(4.0, c.duration), c.duration - 1.0};
  if (root.has("event_window")) {
    c.event_window = get_range(root, "event_window", 0.0, c.duration, c.event_window);
  } else {
    root.node_opt("event_window");
    if (events && c.event_window.hi < c.event_window.lo)
      root.fail("duration", "expected at least 5 s for pushes or a payload change in the default event_window "
                            "[4, duration - 1] s (or an event_window), got " + format_value(c.duration));
  }
  c.noise = root.get_bool("noise", c.noise);
  c.estimator = root.get_string("estimator", c.estimator);
  if (c.estimator != "kf" && c.estimator != "ground_truth")
    root.fail("estimator", "expected kf or ground_truth, got '" + c.estimator + "'");
  if (auto t = root.node_opt("terrain")) {
    c.terrain = parse_terrain(*t, 1);
    c.terrain_seed_given = t->has("seed");
    if (t->has("friction")) t->fail("friction", "expected the trials' friction as the top-level ground_friction range");
  }
  parse_realism(root, c);
  root.finish();
  return c;
}

TrialsConfig load_trials_config(const std::string& file) {
  const ConfigNode root = ConfigNode::load_file(file);
  return parse_trials_config(root, read_text(file));
}

TrialDraw draw_trial(const TrialsConfig& c, int index) {
  // std::seed_seq and mt19937_64 are specified to the bit by the standard; the values are drawn
  // in this order whatever the ranges (a fixed number of draws per push slot), so a trial's
  // values depend on (seed, index) and the ranges only.
  std::seed_seq seq{static_cast<std::uint32_t>(c.seed), static_cast<std::uint32_t>(index), 0x74726961u};
  std::mt19937_64 rng(seq);
  TrialDraw d;
  d.index = index;
  d.mass = round_to(uniform(rng, c.payload_mass), 3);
  d.com_x = round_to(uniform(rng, c.com_offset_xy), 4);
  d.com_y = round_to(uniform(rng, c.com_offset_xy), 4);
  d.speed = round_to(uniform(rng, c.speed), 4);
  d.yaw = round_to(uniform(rng, c.yaw), 4);
  d.height = round_to(uniform(rng, c.height), 4);
  d.pitch = round_to(uniform(rng, c.pitch), 4);
  const Range count{c.push_count.first, c.push_count.second + 1.0};
  const int n = std::min(c.push_count.second, static_cast<int>(std::floor(uniform(rng, count))));
  for (int i = 0; i < c.push_count.second; ++i) {
    TrialPush p;
    p.time = round_to(uniform(rng, c.event_window), 3);
    p.duration = round_to(uniform(rng, c.push_duration), 3);
    const double force = uniform(rng, c.push_force);
    const double angle = uniform(rng, Range{-M_PI, M_PI});
    p.fx = round_to(force * std::cos(angle), 2);
    p.fy = round_to(force * std::sin(angle), 2);
    if (i < n) d.pushes.push_back(p);
  }
  std::stable_sort(d.pushes.begin(), d.pushes.end(), [](const TrialPush& a, const TrialPush& b) { return a.time < b.time; });
  d.change = uniform(rng, Range{0.0, 1.0}) < c.change_probability;
  const double change_time = round_to(uniform(rng, c.event_window), 3);
  const double change_mass = round_to(uniform(rng, c.change_mass), 3);
  if (d.change) {
    d.change_time = change_time;
    d.change_mass = change_mass;
  }
  d.seed = static_cast<int>(rng() >> 34) + 1;  // in [1, 2^30]
  draw_realism(c, rng, d, robot_description(c.robot).payload_box);
  return d;
}

std::string trial_scenario(const TrialsConfig& c, const TrialDraw& d, const CampaignController& k) {
  std::ostringstream s;
  s << "# pinnpc trials: trial " << d.index << ", controller " << k.value_yaml << " (docs/trials.md)\n";
  s << "robot: " << flow_yaml(YAML::Node(c.robot)) << '\n';
  s << "controller: " << controller_run_yaml(k, k.config.model) << '\n';
  s << "duration: " << format_general(c.duration, 9) << '\n';
  s << "seed: " << d.seed << '\n';
  const std::string offset = "[" + format_fixed(d.com_x, 4) + ", " + format_fixed(d.com_y, 4) + ", " +
                             (d.com_z == 0.0 ? std::string("0") : format_fixed(d.com_z, 4)) + "]";
  s << "payload: " << payload_yaml(d, offset) << '\n';
  write_realism_yaml(s, c, d);
  // A payload change is followed only by continuous identification (docs/trials.md).
  if (d.change) s << "identification: {continuous: true}\n";
  s << "reference: {speed: " << format_fixed(d.speed, 4) << ", yaw: " << format_fixed(d.yaw, 4)
    << ", height: " << format_fixed(d.height, 4) << ", pitch: " << format_fixed(d.pitch, 4) << "}\n";
  if (c.noise) s << "noise: " << kNoiseYaml << '\n';
  s << "estimator: " << c.estimator << '\n';
  const std::string friction = d.friction > 0.0 ? ", friction: " + format_fixed(d.friction, 3) : "";
  if (c.terrain.type == "rough")
    s << "terrain: {type: rough, height: " << format_general(c.terrain.height, 9)
      << ", seed: " << (c.terrain_seed_given ? c.terrain.seed : d.seed) << friction << "}\n";
  else if (c.terrain.type == "slope")
    s << "terrain: {type: slope, angle: " << format_general(c.terrain.angle, 9) << friction << "}\n";
  else if (!friction.empty())
    s << "terrain: {type: flat" << friction << "}\n";
  if (!d.pushes.empty() || d.change) {
    s << "events:\n";
    for (const TrialPush& p : d.pushes)
      s << "  - {time: " << format_fixed(p.time, 3) << ", type: push, force: [" << format_fixed(p.fx, 2) << ", "
        << format_fixed(p.fy, 2) << ", 0], duration: " << format_fixed(p.duration, 3) << "}\n";
    if (d.change)
      s << "  - {time: " << format_fixed(d.change_time, 3) << ", type: payload, mass: "
        << format_fixed(d.change_mass, 3) << ", com_offset: " << offset << "}\n";
  }
  return s.str();
}

std::vector<CampaignJob> plan_trials(const TrialsConfig& c) {
  std::vector<CampaignJob> plan;
  for (int t = 0; t < c.trials; ++t) {
    const TrialDraw d = draw_trial(c, t);
    for (const CampaignController& k : c.controllers) {
      CampaignJob j;
      j.name = run_name(c, k, t);
      j.controller = k.label;
      j.case_name = std::to_string(t);
      j.scenario_yaml = trial_scenario(c, d, k);
      try {
        parse_scenario(ConfigNode::from_string(j.scenario_yaml, "runs/" + j.name + "/scenario.yaml"));
      } catch (const InputError& e) {
        throw std::logic_error(std::string("trials: the generated scenario does not parse: ") + e.what());
      }
      plan.push_back(std::move(j));
    }
  }
  return plan;
}

namespace {

// One controller's tally over its trials: runs, falls, and the figures of its runs.
struct ControllerTally {
  int trials = 0, fell = 0, lost = 0;  // lost: did not fall, largest position error > lost_tracking_m
  std::vector<double> pos, ori, mass_err, offset_err;
};

// trials.csv's header line: the draws (with up to c.push_count.second pushes) and the results.
std::string trials_csv_header(const TrialsConfig& c) {
  std::ostringstream csv;
  csv << "trial,controller,seed,payload_mass_kg,com_offset_x_m,com_offset_y_m,speed_mps,yaw_rad,height_m,pitch_rad,pushes";
  for (int i = 1; i <= c.push_count.second; ++i)
    csv << ",push" << i << "_time_s,push" << i << "_fx_n,push" << i << "_fy_n,push" << i << "_duration_s";
  csv << ",payload_change,change_time_s,change_mass_kg,fell,fell_time_s,rmse_position_m,rmse_orientation_rad,"
         "max_position_error_m,mass_error_kg,offset_error_xy_m,estimator_rmse_position_m";
  if (c.realism())
    csv << ",com_offset_z_m,box_x_m,box_y_m,box_z_m,motion,ground_friction,mismatch_torso_mass,mismatch_leg_mass,"
           "mismatch_inertia,mismatch_com_x_m,mismatch_com_y_m,mismatch_leg_length_mean_m,mismatch_motor_strength_mean";
  csv << '\n';
  return csv.str();
}

// The metrics.json of a finished run; throws InputError if it is not JSON.
json read_run_metrics(const fs::path& file) {
  try {
    return json::parse(read_text(file));
  } catch (const json::exception& e) {
    throw InputError(file.string(), "", std::string("expected the JSON of a pinnpc sim run: ") + e.what());
  }
}

// One trials.csv row: trial t's draw d with controller k and its run's metrics m.
void write_trials_csv_row(std::ostringstream& csv, const TrialsConfig& c, int t, const CampaignController& k,
                          const TrialDraw& d, const json& m, bool fell, const json& mass_err, const json& offset_err) {
  csv << t << ",\"" << k.value_yaml << "\"," << d.seed << ',' << format_fixed(d.mass, 3) << ','
      << format_fixed(d.com_x, 4) << ',' << format_fixed(d.com_y, 4) << ',' << format_fixed(d.speed, 4) << ','
      << format_fixed(d.yaw, 4) << ',' << format_fixed(d.height, 4) << ',' << format_fixed(d.pitch, 4) << ','
      << d.pushes.size();
  for (int i = 0; i < c.push_count.second; ++i) {
    if (i < static_cast<int>(d.pushes.size())) {
      const TrialPush& p = d.pushes[static_cast<std::size_t>(i)];
      csv << ',' << format_fixed(p.time, 3) << ',' << format_fixed(p.fx, 2) << ',' << format_fixed(p.fy, 2) << ','
          << format_fixed(p.duration, 3);
    } else {
      csv << ",,,,";
    }
  }
  csv << ',' << (d.change ? 1 : 0) << ',' << (d.change ? format_fixed(d.change_time, 3) : "") << ','
      << (d.change ? format_fixed(d.change_mass, 3) : "") << ',' << (fell ? 1 : 0) << ','
      << csv_number(m.value("fell_time_s", json())) << ',' << csv_number(m.value("rmse_position_m", json())) << ','
      << csv_number(m.value("rmse_orientation_rad", json())) << ','
      << csv_number(m.value("max_position_error_m", json())) << ',' << csv_number(mass_err) << ',' << csv_number(offset_err) << ','
      << csv_number(m.value("estimator_rmse_position_m", json()));
  if (c.realism()) {
    double legs = 0.0, motors = 0.0;
    for (const double v : d.mm_leg_length) legs += v / kNumLegs;
    for (const double v : d.mm_motor_strength) motors += v / kNumJoints;
    csv << ',' << format_fixed(d.com_z, 4) << ',' << format_fixed(d.box(0), 4) << ',' << format_fixed(d.box(1), 4) << ','
        << format_fixed(d.box(2), 4) << ',' << d.motion << ',' << format_fixed(d.friction, 3) << ','
        << format_fixed(d.mm_torso_mass, 4) << ',' << format_fixed(d.mm_leg_mass, 4) << ',' << format_fixed(d.mm_inertia, 4)
        << ',' << format_fixed(d.mm_com_x, 4) << ',' << format_fixed(d.mm_com_y, 4) << ',' << format_general(legs, 6) << ','
        << format_general(motors, 6);
  }
  csv << '\n';
}

// metrics.json's `controllers`: per controller its folder, trials, falls and the statistics.
json controllers_json(const TrialsConfig& c, const std::vector<ControllerTally>& acc) {
  json controllers = json::object();
  for (std::size_t i = 0; i < c.controllers.size(); ++i) {
    const ControllerTally& a = acc[i];
    controllers[c.controllers[i].value_yaml] = {
        {"folder", c.controllers[i].label},  {"trials", a.trials},
        {"fell", a.fell},                    {"lost_tracking", a.lost},
        {"rmse_position_m", stats(a.pos)},
        {"rmse_orientation_rad", stats(a.ori)}, {"identification_mass_error_abs_kg", stats(a.mass_err)},
        {"identification_offset_error_xy_m", stats(a.offset_err)}};
  }
  return controllers;
}

}  // namespace

TrialsSummary summarize_trials(const TrialsConfig& c, const std::vector<CampaignJob>& plan, const fs::path& out) {
  TrialsSummary sum;
  std::ostringstream csv;
  csv << trials_csv_header(c);
  std::vector<ControllerTally> acc(c.controllers.size());
  std::vector<std::string> missing;
  TrialDraw d;
  for (const CampaignJob& j : plan) {
    const int t = std::stoi(j.case_name);
    if (d.index != t || &j == &plan.front()) d = draw_trial(c, t);
    if (run_state(out, j) != RunState::done) {
      missing.push_back(j.name);
      continue;
    }
    json m = read_run_metrics(run_dir(out, j) / "metrics.json");  // non-const: [] of a missing key is null
    std::size_t ci = 0;
    while (c.controllers[ci].label != j.controller) ++ci;
    const bool fell = m.value("fell", false);
    const json none;
    const json& id = m.contains("identification") ? m["identification"] : none;
    const json mass_err = id.is_object() ? id.value("mass_error_kg", json()) : json();
    const json offset_err = id.is_object() ? id.value("offset_error_xy_m", json()) : json();
    ControllerTally& a = acc[ci];
    ++a.trials;
    if (fell) ++a.fell;
    if (m["max_position_error_m"].is_number() && lost_tracking(fell, m["max_position_error_m"].get<double>(), c.lost_tracking_m))
      ++a.lost;
    if (!fell && m["rmse_position_m"].is_number()) a.pos.push_back(m["rmse_position_m"].get<double>());
    if (!fell && m["rmse_orientation_rad"].is_number()) a.ori.push_back(m["rmse_orientation_rad"].get<double>());
    if (mass_err.is_number()) a.mass_err.push_back(std::abs(mass_err.get<double>()));
    if (offset_err.is_number()) a.offset_err.push_back(offset_err.get<double>());
    ++sum.present;
    write_trials_csv_row(csv, c, t, c.controllers[ci], d, m, fell, mass_err, offset_err);
  }
  sum.csv = csv.str();
  sum.missing = static_cast<int>(missing.size());
  sum.metrics = {{"complete", missing.empty()},
                 {"config", c.file},
                 {"trials", c.trials},
                 {"seed", c.seed},
                 {"lost_tracking_m", c.lost_tracking_m},
                 {"runs", plan.size()},
                 {"runs_present", sum.present},
                 {"missing", missing.size() > 20 ? json(std::vector<std::string>(missing.begin(), missing.begin() + 20))
                                                 : json(missing)},
                 {"controllers", controllers_json(c, acc)}};
  return sum;
}

int run_trials(const TrialsOptions& o) {
  if (o.jobs < 1 || o.jobs > 256)
    throw InputError("", "--jobs", "expected a number of jobs in [1, 256], got " + std::to_string(o.jobs));
  const TrialsConfig c = load_trials_config(o.config);
  OutputCheck()
      .input("--config", o.config)
      .dir("--out", o.out, {"trials.yaml", "trials.csv", "metrics.json"})
      .check();
  const std::vector<CampaignJob> plan = plan_trials(c);
  const auto lock = lock_campaign_folder(o.out, "trials");
  write_file_atomic(o.out / "trials.yaml", c.text);
  // Shards by trial (every controller of a trial in the same shard).
  std::vector<CampaignJob> mine;
  for (const CampaignJob& j : plan)
    if (std::stoi(j.case_name) % o.shard.count == o.shard.index) mine.push_back(j);
  if (o.shard.count > 1)
    std::fprintf(stderr, "trials: shard %d/%d: %zu of the %zu runs of %s\n", o.shard.index, o.shard.count, mine.size(),
                 plan.size(), c.file.c_str());
  RunJobsOptions ro;
  ro.out = o.out;
  ro.pinnpc = o.pinnpc;
  ro.jobs = o.jobs;
  ro.log_rate_hz = kLogRateHz;
  ro.progress = o.progress;
  ro.label = "trials";
  const RunJobsResult r = run_jobs(mine, ro);
  for (const std::string& f : r.failed) std::fprintf(stderr, "trials: run failed: %s\n", f.c_str());
  TrialsSummary sum = summarize_trials(c, plan, o.out);
  sum.metrics["wall_time_s"] = r.wall_time_s;  // this invocation's runs (not in trials.csv)
  sum.metrics["jobs"] = o.jobs;
  sum.metrics["runs_ran"] = r.ran;
  sum.metrics["runs_kept"] = r.kept;
  write_files_atomic({{o.out / "trials.csv", sum.csv}, {o.out / "metrics.json", sum.metrics.dump(2) + "\n"}});
  for (const auto& [name, v] : sum.metrics["controllers"].items())
    std::fprintf(stderr, "trials: %s: %d trials, %d fell, %d lost tracking (> %s m)\n", name.c_str(), v["trials"].get<int>(),
                 v["fell"].get<int>(), v["lost_tracking"].get<int>(), format_general(c.lost_tracking_m, 3).c_str());
  std::fprintf(stderr, "trials: %d of %zu runs present; wrote %s and %s\n", sum.present, plan.size(),
               (o.out / "trials.csv").c_str(), (o.out / "metrics.json").c_str());
  return r.failed.empty() ? 0 : 1;
}

}  // namespace pinnpc::experiments
