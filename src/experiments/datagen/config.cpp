#include "experiments/datagen/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "common/text.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

namespace {

using control::PayloadKnowledge;

const std::vector<std::string> kIdentMethods = {"opi", "truth"};
const std::vector<std::string> kMassModels = {"nominal", "estimate", "true"};
const std::vector<std::string> kDefaults = {"recording", "tuned"};

constexpr double kControlRateHz = 1000.0;  // Hz, the simulator's and the controllers' rate

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " | " : "") + v[i];
  return s;
}

}  // namespace

namespace {

std::string resolve_robot(const ConfigNode& root, const std::string& robot) {
  const fs::path p(robot);
  if (robot.empty()) root.fail("robot", "expected a file name, got an empty one");
  if (fs::is_directory(p)) root.fail("robot", "expected a file, got the directory '" + robot + "'");
  if (p.is_absolute()) {
    if (!fs::exists(p)) root.fail("robot", "file not found: " + robot);
    return robot;
  }
  if (fs::exists(p)) return p.lexically_normal().string();
  fs::path dir = fs::absolute(fs::path(root.file())).parent_path();
  while (!dir.empty()) {
    if (fs::exists(dir / p)) return (dir / p).lexically_normal().string();
    if (dir == dir.root_path()) break;
    dir = dir.parent_path();
  }
  root.fail("robot", "file not found: " + robot);
}

}  // namespace

const char* identification_method_to_string(PayloadKnowledge k) {
  switch (k) {
    case PayloadKnowledge::identified: return "opi";
    case PayloadKnowledge::oracle: return "truth";
    default: return "";
  }
}

const char* mass_model_to_string(PayloadKnowledge k) {
  switch (k) {
    case PayloadKnowledge::none: return "nominal";
    case PayloadKnowledge::identified: return "estimate";
    case PayloadKnowledge::oracle: return "true";
  }
  return "";
}

std::optional<PayloadKnowledge> identification_method_from_string(const std::string& s) {
  for (PayloadKnowledge k : {PayloadKnowledge::identified, PayloadKnowledge::oracle})
    if (s == identification_method_to_string(k)) return k;
  return std::nullopt;
}

std::optional<PayloadKnowledge> mass_model_from_string(const std::string& s) {
  for (PayloadKnowledge k : {PayloadKnowledge::none, PayloadKnowledge::identified, PayloadKnowledge::oracle})
    if (s == mass_model_to_string(k)) return k;
  return std::nullopt;
}

void DatagenConfig::validate() const {
  const auto bad = [&](const std::string& key, const std::string& what) { throw InputError(file, key, what); };
  if (seed < 0) bad("seed", "expected a seed >= 0, got " + std::to_string(seed));
  if (instances < 1) bad("instances", "expected a count >= 1, got " + std::to_string(instances));
  if (!(duration > 0.0 && std::isfinite(duration))) bad("duration", "expected a duration > 0 s, got " + format_value(duration));
  if (!(sample_rate > 0.0 && sample_rate <= 1000.0))
    bad("sample_rate", "expected a rate in (0, 1000] Hz, got " + format_value(sample_rate));
  const double per = 1000.0 / sample_rate;
  if (std::abs(per - std::round(per)) > 1e-9)
    bad("sample_rate", "expected a rate that divides the 1000 Hz control rate, got " + format_value(sample_rate));
  if (*identification_method_to_string(identification.method) == '\0')
    bad("identification.method", "expected one of " + join(kIdentMethods) + " (identified | oracle), got none");
  if (excitation.pushes < 0) bad("excitation.pushes", "expected a count >= 0, got " + std::to_string(excitation.pushes));
  if (excitation.pushes > 0 && !(2.0 * excitation.push_margin_s < duration))
    bad("excitation.push_margin", "expected 2 × margin < duration, got margin " + format_value(excitation.push_margin_s));
  const Range& si = excitation.speed_interval_s;
  if (si.hi > 0.0 && !(si.lo >= 0.1))
    bad("excitation.speed_interval", "expected 0 (one speed per instance) or a range with lo >= 0.1 s, got [" +
                                         format_value(si.lo) + ", " + format_value(si.hi) + "]");
  const ForceDitherConfig& fd = excitation.force_dither;
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(fd.amplitude_N[a]) && fd.amplitude_N[a] >= 0.0 && fd.amplitude_N[a] <= 1000.0))
      bad("excitation.force_dither.amplitude",
          "expected amplitudes in [0, 1000] N, got " + format_value(fd.amplitude_N[a]));
  const double nyquist = 0.5 * kControlRateHz;
  if (!(fd.bandwidth_hz > 0.0 && fd.bandwidth_hz < nyquist))
    bad("excitation.force_dither.bandwidth", "expected a bandwidth in (0, " + format_value(nyquist) +
                                                 ") Hz (below the Nyquist frequency of the " +
                                                 format_value(kControlRateHz) + " Hz control rate), got " +
                                                 format_value(fd.bandwidth_hz));
  if (max_attempts < 1) bad("replacement.max_attempts", "expected a count >= 1, got " + std::to_string(max_attempts));
}

namespace {

// `controller:` — a name, or a mapping {name, mass_model, defaults}.
void parse_controller(const ConfigNode& n, DatagenControllerConfig& controller) {
  if (n.is_map()) {
    controller.name = n.get_string("name");
    const std::string mass_model = n.get_string("mass_model", mass_model_to_string(controller.mass_model));
    const auto k = mass_model_from_string(mass_model);
    if (!k) n.fail("mass_model", "expected one of " + join(kMassModels) + ", got '" + mass_model + "'");
    controller.mass_model = *k;
    const std::string defaults = n.get_string("defaults", "recording");
    if (defaults != "recording" && defaults != "tuned")
      n.fail("defaults", "expected one of " + join(kDefaults) + ", got '" + defaults + "'");
    controller.defaults = defaults == "tuned" ? ControllerDefaults::tuned : ControllerDefaults::recording;
    n.finish();
  } else if (n.is_scalar()) {
    controller.name = n.as_string();
  } else {
    n.fail("", "expected a controller name or a mapping {name: ..., mass_model: ...}");
  }
}

// `gait: {…}` or `gaits: [{…}, …]` (not both); neither keeps `gaits`.
void parse_gaits(const ConfigNode& root, std::vector<GaitConfig>& gaits) {
  if (root.has("gait") && root.has("gaits")) root.fail("gaits", "expected either gait or gaits, got both");
  if (auto g = root.child_opt("gait")) gaits = {parse_gait_config(*g)};
  if (auto g = root.node_opt("gaits")) {
    if (!g->is_sequence() || g->size() == 0) root.fail("gaits", "expected a list of gait mappings {type, period, duty}");
    gaits.clear();
    for (std::size_t i = 0; i < g->size(); ++i) gaits.push_back(parse_gait_config(g->element(i)));
  }
}

// `excitation:` — the reference commands, pushes and force dither drawn per instance.
void parse_excitation(const ConfigNode& e, ExcitationConfig& x) {
  x.yaw_rad = get_range(e, "yaw", -M_PI, M_PI, x.yaw_rad);
  x.speed_mps = get_range(e, "speed", -1.0, 1.0, x.speed_mps);
  x.speed_interval_s = get_range(e, "speed_interval", 0.0, 3600.0, x.speed_interval_s);
  x.height_m = get_range(e, "height", 0.2, 0.5, x.height_m);
  x.pitch_rad = get_range(e, "pitch", -0.3, 0.3, x.pitch_rad);
  x.pushes = e.get_int("pushes", x.pushes);
  if (x.pushes < 0 || x.pushes > 100) e.fail("pushes", "expected a count in [0, 100], got " + std::to_string(x.pushes));
  x.push_force_N = get_range(e, "push_force", 0.0, 5000.0, x.push_force_N);
  x.push_duration_s = get_range(e, "push_duration", 1e-3, 10.0, x.push_duration_s);
  x.push_margin_s = e.get_double_in("push_margin", 0.0, 3600.0, x.push_margin_s);
  if (auto fd = e.child_opt("force_dither")) {
    // Ranges are checked by validate() (below), with the same message for a file and code.
    ForceDitherConfig& f = x.force_dither;
    if (fd->has("amplitude"))
      f.amplitude_N = fd->node("amplitude").is_scalar() ? Vec3::Constant(fd->get_double("amplitude"))
                                                        : fd->get_vec3("amplitude");
    f.bandwidth_hz = fd->get_double("bandwidth", f.bandwidth_hz);
    fd->finish();
  }
  e.finish();
}

}  // namespace

DatagenConfig parse_datagen_config(const ConfigNode& root) {
  if (!root.is_map()) root.fail("", "expected a mapping of datagen keys");
  DatagenConfig c;
  c.file = root.file();
  c.robot = root.get_string("robot");
  c.robot_path = resolve_robot(root, c.robot);
  c.seed = root.get_int("seed", 1);
  if (c.seed < 0) root.fail("seed", "expected a seed >= 0, got " + std::to_string(c.seed));
  c.instances = root.get_int("instances");
  if (c.instances < 1 || c.instances > 100000)
    root.fail("instances", "expected a count in [1, 100000], got " + std::to_string(c.instances));
  c.duration = root.get_double_in("duration", 0.01, 3600.0);
  c.sample_rate = root.get_double_in("sample_rate", 1.0, 1000.0, c.sample_rate);
  if (auto p = root.child_opt("payload")) {
    c.payload.mass_kg = get_range(*p, "mass", 0.0, robot_description(c.robot_path).payload_mass_max, c.payload.mass_kg);
    c.payload.com_offset_xy_m = get_range(*p, "com_offset_xy", -0.5, 0.5, c.payload.com_offset_xy_m);
    c.payload.com_offset_z_m = p->get_double_in("com_offset_z", -0.5, 0.5, c.payload.com_offset_z_m);
    p->finish();
  }
  if (auto id = root.child_opt("identification")) {
    const std::string method = id->get_string("method", identification_method_to_string(c.identification.method));
    const auto k = identification_method_from_string(method);
    if (!k) id->fail("method", "expected one of " + join(kIdentMethods) + ", got '" + method + "'");
    c.identification.method = *k;
    c.identification.max_time = parse_identification_max_time(*id, c.identification.max_time);
    id->finish();
  }
  parse_controller(root.node("controller"), c.controller);
  parse_gaits(root, c.gaits);
  {  // the base height commands default to the robot's standing height ± 0.02 m (Kirin: [0.36, 0.40])
    const double h = robot_description(c.robot_path).stand_height;
    c.excitation.height_m = {h - 0.02, h + 0.02};
  }
  if (auto e = root.child_opt("excitation")) parse_excitation(*e, c.excitation);
  if (auto r = root.child_opt("replacement")) {
    c.max_attempts = r->get_int("max_attempts", c.max_attempts);
    if (c.max_attempts < 1 || c.max_attempts > 1000)
      r->fail("max_attempts", "expected a count in [1, 1000], got " + std::to_string(c.max_attempts));
    r->finish();
  }
  if (auto f = root.child_opt("fall")) {
    c.fall.height_fraction = f->get_double_in("height_fraction", 0.0, 1.0, c.fall.height_fraction);
    c.fall.max_tilt_rad = f->get_double_in("tilt", 0.0, M_PI, c.fall.max_tilt_rad);
    f->finish();
  }
  c.start_timeout = root.get_double_in("start_timeout", 0.0, 60.0, c.start_timeout);
  root.finish();
  c.validate();
  return c;
}

DatagenConfig load_datagen_config(const std::string& file) { return parse_datagen_config(ConfigNode::load_file(file)); }

namespace {
// `gait: {…}` for one gait (the text of the configurations before several existed), `gaits: [{…}, …]`.
std::string gaits_yaml(const std::vector<GaitConfig>& gaits) {
  const auto one = [](const GaitConfig& g) {
    return "{type: " + g.type + ", period: " + format_shortest(g.period) + ", duty: " + format_shortest(g.duty) + "}";
  };
  if (gaits.size() == 1) return "gait: " + one(gaits.front()) + "\n";
  std::string y = "gaits: [";
  for (std::size_t i = 0; i < gaits.size(); ++i) y += (i ? ", " : "") + one(gaits[i]);
  return y + "]\n";
}
}  // namespace

std::string DatagenConfig::to_yaml() const {
  std::ostringstream y;
  const auto range = [](const Range& r) { return "[" + format_shortest(r.lo) + ", " + format_shortest(r.hi) + "]"; };
  y << "robot: " << robot << "\n"
    << "seed: " << seed << "\n"
    << "instances: " << instances << "\n"
    << "duration: " << format_shortest(duration) << "\n"
    << "sample_rate: " << format_shortest(sample_rate) << "\n"
    << "payload: {mass: " << range(payload.mass_kg) << ", com_offset_xy: " << range(payload.com_offset_xy_m)
    << ", com_offset_z: " << format_shortest(payload.com_offset_z_m) << "}\n"
    << "identification: {method: " << identification_method_to_string(identification.method) << ", max_time: " << format_shortest(identification.max_time) << "}\n"
    << "controller: {name: " << controller.name << ", mass_model: " << mass_model_to_string(controller.mass_model)
    << (controller.defaults == ControllerDefaults::tuned ? ", defaults: tuned" : "") << "}\n"
    << gaits_yaml(gaits)
    << "excitation: {yaw: " << range(excitation.yaw_rad) << ", speed: " << range(excitation.speed_mps)
    << ", height: " << range(excitation.height_m) << ", pitch: " << range(excitation.pitch_rad)
    << ", pushes: " << excitation.pushes << ", push_force: " << range(excitation.push_force_N)
    << ", push_duration: " << range(excitation.push_duration_s) << ", push_margin: " << format_shortest(excitation.push_margin_s);
  // Written only when on, so that configurations without them keep the canonical text (and
  // the dataset bytes) they had before these settings existed.
  if (excitation.speed_interval_s.hi > 0.0) y << ", speed_interval: " << range(excitation.speed_interval_s);
  const ForceDitherConfig& fd = excitation.force_dither;
  if (fd.enabled())
    y << ", force_dither: {amplitude: [" << format_shortest(fd.amplitude_N.x()) << ", " << format_shortest(fd.amplitude_N.y()) << ", "
      << format_shortest(fd.amplitude_N.z()) << "], bandwidth: " << format_shortest(fd.bandwidth_hz) << "}";
  y << "}\n"
    << "replacement: {max_attempts: " << max_attempts << "}\n"
    << "fall: {height_fraction: " << format_shortest(fall.height_fraction) << ", tilt: " << format_shortest(fall.max_tilt_rad) << "}\n"
    << "start_timeout: " << format_shortest(start_timeout) << "\n";
  return y.str();
}

}  // namespace pinnpc::experiments
