#include "experiments/scenario/scenario.hpp"

#include <cmath>
#include <sstream>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>

#include "locomotion/gait_scheduler.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

namespace {

// A relative path against the working directory, then the scenario's folder and its parents.
std::string resolve_path(const ConfigNode& node, const std::string& key, const std::string& path,
                         const std::string& scenario_file) {
  const fs::path p(path);
  if (path.empty()) node.fail(key, "expected a file name, got an empty one");
  if (fs::is_directory(p)) node.fail(key, "expected a file, got the directory '" + path + "'");
  if (p.is_absolute()) {
    if (!fs::exists(p)) node.fail(key, "file not found: " + path);
    return path;
  }
  if (fs::exists(p)) return p.lexically_normal().string();
  fs::path dir = fs::absolute(fs::path(scenario_file)).parent_path();
  while (!dir.empty()) {
    if (fs::exists(dir / p)) return (dir / p).lexically_normal().string();
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  node.fail(key, "file not found: " + path);
}

// The `gains:` of a controller mapping: only multipliers the controller takes (its registry entry).
control::GainMultipliers parse_gains(const ConfigNode& n, const ControllerEntry& controller) {
  control::GainMultipliers g;
  for (const std::string& key : n.keys()) {
    double* field = control::gain_field(g, key);
    if (!field) continue;  // finish() refuses it
    if (!controller.takes_gain(key)) n.fail(key, "expected no '" + key + "' gain for controller " + controller.name);
    *field = n.get_double_in(key, control::kGainMultiplierMin, control::kGainMultiplierMax);
  }
  n.finish();
  return g;
}

// `qp_backend:` of a controller mapping: sparse | condensed, for a controller with an MPC.
mpc::QpBackend parse_qp_backend(const ConfigNode& n, const ControllerEntry& controller) {
  if (!controller.has_mpc) n.fail("qp_backend", "expected no qp_backend for " + controller.name + " (it has no MPC)");
  const std::string v = n.get_string("qp_backend");
  mpc::QpBackend b = mpc::QpBackend::sparse;
  if (!mpc::parse_qp_backend(v, b)) n.fail("qp_backend", "expected sparse or condensed, got '" + v + "'");
  return b;
}

// `mass_model:` of a controller mapping: one of the controller's payload knowledge options.
MassModel parse_mass_model(const ConfigNode& n, const ControllerEntry& controller, MassModel fallback) {
  const std::string mm = n.get_string("mass_model", to_string(fallback));
  for (const MassModel m : controller.mass_models)
    if (mm == to_string(m)) return m;
  n.fail("mass_model", "expected " + controller.mass_model_choices() + ", got '" + mm + "'");
}

void parse_events(const ConfigNode& list, Scenario& s, double max_mass_kg) {
  if (!list.is_sequence()) list.fail("", "expected a list of events");
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ConfigNode e = list.element(i);
    if (!e.is_map()) e.fail("", "expected an event mapping {time: ..., type: ...}");
    const double time = e.get_double_in("time", 0.0, s.duration);
    const std::string type = e.get_string("type");
    if (type == "push") {
      PushEventConfig p;
      p.time = time;
      p.force_W = e.get_vec3("force");
      if (!(p.force_W.norm() <= 5000.0))
        e.fail("force", "expected a push of at most 5000 N (|force|), got " + format_value(p.force_W.norm()) + " N");
      p.duration = e.get_double_in("duration", 1e-3, 10.0);
      s.pushes.push_back(p);
    } else if (type == "payload") {
      PayloadEventConfig p;
      p.time = time;
      p.payload.mass_kg = e.get_double_in("mass", 0.0, max_mass_kg);
      p.payload.com_offset_B = e.get_vec3("com_offset", Vec3::Zero());
      for (int k = 0; k < 3; ++k)
        if (std::abs(p.payload.com_offset_B[k]) > 0.5) e.fail("com_offset", "expected offsets within ±0.5 m");
      s.payload_events.push_back(p);
    } else {
      e.fail("type", "expected push or payload, got '" + type + "'");
    }
    e.finish();
  }
}

}  // namespace

// `terrain:` {type: flat} | {type: rough, height: H, seed: S} | {type: slope, angle: A}; a key of
// another type is an error (it would be ignored).
TerrainConfig parse_terrain(const ConfigNode& n, int default_seed) {
  if (!n.is_map()) n.fail("", "expected a mapping {type: flat | rough | slope, ...}");
  TerrainConfig t;
  t.seed = default_seed;
  t.type = n.get_string("type");
  if (t.type == "rough") {
    t.height = n.get_double_in("height", 1e-6, 0.1);
    t.seed = n.get_int("seed", t.seed);
  } else if (t.type == "slope") {
    t.angle = n.get_double_in("angle", -0.3, 0.3);
  } else if (t.type != "flat") {
    n.fail("type", "expected flat, rough or slope, got '" + t.type + "'");
  }
  if (n.has("friction")) t.friction = n.get_double_in("friction", 0.05, 3.0);
  for (const char* key : {"height", "seed", "angle"})
    if (n.has(key) && !((t.type == "rough" && std::string(key) != "angle") || (t.type == "slope" && std::string(key) == "angle")))
      n.fail(key, "expected no '" + std::string(key) + "' for terrain type " + t.type);
  n.finish();
  return t;
}

namespace {

std::string resolve_robot(const ConfigNode& root, const std::string& scenario_file) {
  return resolve_path(root, "robot", root.get_string("robot"), scenario_file);
}

}  // namespace

const char* to_string(ControllerConfig::MassModel m) {
  switch (m) {
    case ControllerConfig::MassModel::Identified: return "identified";
    case ControllerConfig::MassModel::True: return "true";
    default: return "nominal";
  }
}

const RobotDescription& robot_description(const std::string& robot) {
  static std::mutex mutex;
  static std::map<std::string, RobotDescription> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(robot);
  if (it == cache.end()) it = cache.emplace(robot, sim::Simulator(robot).description()).first;
  return it->second;
}

PayloadConfig parse_payload(const ConfigNode& n, double max_mass_kg) {
  PayloadConfig p;
  p.mass_kg = n.get_double_in("mass", 0.0, max_mass_kg);
  p.com_offset_B = n.get_vec3("com_offset", Vec3::Zero());
  for (int i = 0; i < 3; ++i)
    if (std::abs(p.com_offset_B[i]) > 0.5)
      n.fail("com_offset", "expected offsets within ±0.5 m, got " + std::to_string(p.com_offset_B[i]));
  if (n.has("box_size")) {
    const Vec3 b = n.get_vec3("box_size");
    if ((b.array() <= 0.0).any()) n.fail("box_size", "expected three positive sizes in m");
    p.box_size = b;
  } else {
    n.node_opt("box_size");  // optional: marks the key as known
  }
  if (auto m = n.node_opt("motion")) p.motion = parse_payload_motion(*m);
  n.finish();
  return p;
}

ControllerConfig parse_controller(const ConfigNode& n, const std::string& robot_model) {
  ControllerConfig c;
  if (!robot_model.empty()) c.model = robot_model;
  std::optional<ConfigNode> opts;
  if (n.is_map()) {
    opts = n;
    c.name = n.get_string("name");
  } else if (n.is_scalar()) {
    c.name = n.as_string();
  } else {
    n.fail("", "expected a controller name or a mapping {name: ..., options}");
  }
  const ControllerEntry* entry = find_controller(c.name);
  if (!entry) n.fail(opts ? "name" : "", "expected one of " + controller_names(" | ") + ", got '" + c.name + "'");
  c.mass_model = entry->default_mass_model;
  if (opts) {
    c.mass_model = parse_mass_model(*opts, *entry, c.mass_model);
    if (entry->parse_options) entry->parse_options(*opts, c);
    if (opts->has("payload_model")) {
      if (!entry->takes_payload_model)
        opts->fail("payload_model", "expected no payload_model for " + c.name + " (only " + payload_model_controllers() +
                                        " take one)");
      c.payload_model = opts->get_string("payload_model");
      if (*c.payload_model != "paper" && *c.payload_model != "composite")
        opts->fail("payload_model", "expected paper or composite, got '" + *c.payload_model + "'");
    }
    if (auto g = opts->child_opt("gains")) c.gains = parse_gains(*g, *entry);
    if (opts->has("qp_backend")) c.qp_backend = parse_qp_backend(*opts, *entry);
    if (opts->has("mpc_time_limit_ms")) {
      if (!entry->has_mpc) opts->fail("mpc_time_limit_ms", "expected no mpc_time_limit_ms for " + c.name + " (it has no MPC)");
      c.mpc_time_limit_ms = opts->get_double_in("mpc_time_limit_ms", 1e-3, 1e4);
    }
    if (opts->has("mpc_tolerance")) {
      if (!entry->has_mpc) opts->fail("mpc_tolerance", "expected no mpc_tolerance for " + c.name + " (it has no MPC)");
      c.mpc_tolerance = opts->get_double_in("mpc_tolerance", 1e-9, 0.1);
    }
    if (opts->has("friction")) {
      if (entry->id == ControllerId::stand) opts->fail("friction", "expected no friction for stand (it has no friction pyramid)");
      c.friction = opts->get_double_in("friction", 0.05, 2.0);
    }
    opts->finish();
  }
  if (uses_pinn(c))
    c.model = opts ? resolve_path(*opts, "model", c.model, n.file()) : resolve_path(n, "", c.model, n.file());
  return c;
}

GaitConfig parse_gait_config(const ConfigNode& g) {
  GaitConfig c;
  c.type = g.get_string("type", c.type);
  const std::optional<locomotion::GaitType> type = locomotion::gait_type_from_string(c.type);
  if (!type) g.fail("type", std::string("expected ") + locomotion::gait_type_names() + ", got '" + c.type + "'");
  const locomotion::GaitSettings d = locomotion::default_gait_settings(*type);
  c.period = g.get_double_in("period", 0.1, 2.0, d.period);
  c.duty = g.get_double_in("duty", 0.3, 0.9, d.duty);
  if (c.duty < locomotion::min_duty(*type)) {  // walk: one leg in swing at a time
    std::ostringstream os;
    os << "expected a number in [" << locomotion::min_duty(*type) << ", 0.9] for " << c.type
       << " (one leg in swing at a time), got " << c.duty;
    g.fail("duty", os.str());
  }
  g.finish();
  return c;
}

double parse_identification_max_time(const ConfigNode& identification, double fallback) {
  return identification.get_double_in("max_time", 0.1, 60.0, fallback);
}

Scenario parse_scenario(const ConfigNode& root) {
  if (!root.is_map()) root.fail("", "expected a mapping of scenario keys");
  Scenario s;
  s.file = root.file();
  s.robot = resolve_robot(root, root.file());
  // The robot's own errors name its MJCF (or robot map) and the part.
  const RobotDescription* robot = &robot_description(s.robot);
  check_tuned_gains(*robot);  // the registry's variants and gains
  s.reference.height = robot->stand_height;
  s.controller = parse_controller(root.node("controller"), robot->pinn_model);
  s.duration = root.get_double_in("duration", 1e-3, kMaxScenarioDuration);
  s.seed = root.get_int("seed", 1);

  if (auto p = root.child_opt("payload")) s.payload = parse_payload(*p, robot->payload_mass_max);

  if (auto id = root.child_opt("identification")) {
    s.identification.enabled = id->get_bool("enabled", s.identification.enabled);
    s.identification.max_time = parse_identification_max_time(*id, s.identification.max_time);
    s.identification.continuous = id->get_bool("continuous", s.identification.continuous);
    s.identification.e_threshold = id->get_double_in("e_threshold", 1e-6, 1e3, s.identification.e_threshold);
    id->finish();
  }
  s.estimator = root.get_string("estimator", s.estimator);
  if (s.estimator != "kf" && s.estimator != "ground_truth")
    root.fail("estimator", "expected kf or ground_truth, got '" + s.estimator + "'");
  s.profile = root.get_string("profile", s.profile);
  if (s.profile != "ideal" && s.profile != "realistic")
    root.fail("profile", "expected ideal or realistic, got '" + s.profile + "'");
  const RealismProfile profile = realism_profile(s.profile);
  s.noise = profile.noise;
  s.noise.seed = s.seed;
  if (auto nz = root.child_opt("noise")) {
    NoiseConfig& n = s.noise;
    n.seed = nz->get_int("seed", s.seed);
    n.joint_torque = nz->get_double_in("joint_torque", 0.0, 0.5, n.joint_torque);
    n.joint_velocity = nz->get_double_in("joint_velocity", 0.0, 10.0, n.joint_velocity);
    n.imu_gyro = nz->get_double_in("imu_gyro", 0.0, 1.0, n.imu_gyro);
    n.imu_acc = nz->get_double_in("imu_acc", 0.0, 10.0, n.imu_acc);
    n.imu_orientation = nz->get_double_in("imu_orientation", 0.0, 0.5, n.imu_orientation);
    n.imu_gyro_bias = nz->get_double_in("imu_gyro_bias", 0.0, 1.0, n.imu_gyro_bias);
    n.imu_acc_bias = nz->get_double_in("imu_acc_bias", 0.0, 10.0, n.imu_acc_bias);
    n.imu_gyro_bias_walk = nz->get_double_in("imu_gyro_bias_walk", 0.0, 1.0, n.imu_gyro_bias_walk);
    n.imu_acc_bias_walk = nz->get_double_in("imu_acc_bias_walk", 0.0, 10.0, n.imu_acc_bias_walk);
    nz->finish();
  }
  s.actuators = profile.actuators;
  if (auto a = root.node_opt("actuators")) s.actuators = parse_actuators(*a, s.actuators);
  if (auto x = root.node_opt("mismatch")) s.mismatch = parse_mismatch(*x);
  if (auto r = root.child_opt("reference")) {
    s.reference.speed = r->get_double_in("speed", -1.0, 1.0, s.reference.speed);
    s.reference.height = r->get_double_in("height", 0.2, 0.5, s.reference.height);
    s.reference.pitch = r->get_double_in("pitch", -0.3, 0.3, s.reference.pitch);
    s.reference.roll = r->get_double_in("roll", -0.3, 0.3, s.reference.roll);
    s.reference.yaw = r->get_double_in("yaw", -M_PI, M_PI, s.reference.yaw);
    s.reference.ramp_time = r->get_double_in("ramp_time", 0.0, 10.0, s.reference.ramp_time);
    r->finish();
  }
  if (auto g = root.child_opt("gait")) s.gait = parse_gait_config(*g);
  if (auto ev = root.node_opt("events")) parse_events(*ev, s, robot->payload_mass_max);
  s.terrain.seed = s.seed;
  if (auto t = root.node_opt("terrain")) s.terrain = parse_terrain(*t, s.seed);
  root.finish();
  return s;
}

Scenario load_scenario(const std::string& file) {
  const ConfigNode root = ConfigNode::load_file(file);
  return parse_scenario(root);
}

}  // namespace pinnpc::experiments
