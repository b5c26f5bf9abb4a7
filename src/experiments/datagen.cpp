#include "experiments/datagen.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/progress.hpp"
#include "common/rotation.hpp"
#include "control/identification_controller.hpp"
#include "dynamics/rk4.hpp"
#include "dynamics/srb_model.hpp"
#include "experiments/controller_factory.hpp"
#include "experiments/metrics.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kIdentMethods = {"opi", "truth"};
const std::vector<std::string> kMassModels = {"nominal", "estimate", "true"};
const std::vector<std::string> kDefaults = {"recording", "tuned"};

// The shortest decimal that reads back as exactly v (canonical and exact).
std::string num(double v) {
  char b[64];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(b, sizeof b, "%.*g", precision, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}

std::string short_num(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " | " : "") + v[i];
  return s;
}

bool one_of(const std::string& s, const std::vector<std::string>& v) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// A range key: a number (lo = hi) or [lo, hi] with lo ≤ hi, inside [min, max].
Range get_range(const ConfigNode& n, const std::string& key, double min, double max, const Range& fallback) {
  if (!n.has(key)) {
    n.node_opt(key);
    return fallback;
  }
  Range r;
  if (n.node(key).is_scalar()) {
    r.lo = r.hi = n.get_double(key);
  } else {
    const std::vector<double> v = n.get_doubles(key, 2);
    r.lo = v[0];
    r.hi = v[1];
  }
  if (!(r.lo <= r.hi))
    n.fail(key, "expected [lo, hi] with lo <= hi, got [" + short_num(r.lo) + ", " + short_num(r.hi) + "]");
  if (!(r.lo >= min && r.hi <= max))
    n.fail(key, "expected a range inside [" + short_num(min) + ", " + short_num(max) + "], got [" + short_num(r.lo) +
                    ", " + short_num(r.hi) + "]");
  return r;
}

std::string resolve_robot(const ConfigNode& root, const std::string& robot) {
  const fs::path p(robot);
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

// Uniform in [0, 1) from 53 bits of a 64-bit generator (std::mt19937_64 is specified by the
// standard, unlike the library's distributions, so draws are the same on every platform).
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

constexpr std::uint32_t kPayloadStream = 0x7061796cU;  // "payl"
constexpr std::uint32_t kCommandStream = 0x636d6473U;  // "cmds"
constexpr std::uint32_t kDitherStream = 0x64697468U;   // "dith"
constexpr std::uint32_t kSpeedStream = 0x73706564U;    // "sped"

constexpr double kControlRateHz = 1000.0;  // Hz, the simulator's and the controllers' rate

std::mt19937_64 stream(std::int64_t seed, std::int64_t index, std::int64_t attempt, std::uint32_t tag) {
  const auto s = static_cast<std::uint64_t>(seed);
  std::seed_seq seq{static_cast<std::uint32_t>(s), static_cast<std::uint32_t>(s >> 32),
                    static_cast<std::uint32_t>(index), static_cast<std::uint32_t>(index >> 32),
                    static_cast<std::uint32_t>(attempt), tag};
  std::array<std::uint32_t, 2> w{};
  seq.generate(w.begin(), w.end());
  return std::mt19937_64((static_cast<std::uint64_t>(w[0]) << 32) | w[1]);
}

sim::PayloadSpec to_spec(const PayloadConfig& p) {
  sim::PayloadSpec s;
  s.mass_kg = p.mass_kg;
  s.com_offset_B = p.com_offset_B;
  return s;
}

// The experiments' fall criteria (runner.cpp): divergence, torso contact, base below a
// fraction of the commanded height, roll or pitch beyond the tilt limit.
bool fallen(const sim::Simulator& simulator, const State& x, double height, const DatagenConfig& c) {
  return !x.allFinite() || simulator.diverged() || simulator.torso_contact() ||
         x[sx::p + 2] < c.fall_height_fraction * height || std::abs(wrap_angle(x[sx::theta])) > c.fall_tilt_rad ||
         std::abs(wrap_angle(x[sx::theta + 1])) > c.fall_tilt_rad;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Configuration

void DatagenConfig::validate() const {
  const auto bad = [&](const std::string& key, const std::string& what) { throw InputError(file, key, what); };
  if (seed < 0) bad("seed", "expected a seed >= 0, got " + std::to_string(seed));
  if (instances < 1) bad("instances", "expected a count >= 1, got " + std::to_string(instances));
  if (!(duration > 0.0 && std::isfinite(duration))) bad("duration", "expected a duration > 0 s, got " + short_num(duration));
  if (!(sample_rate > 0.0 && sample_rate <= 1000.0))
    bad("sample_rate", "expected a rate in (0, 1000] Hz, got " + short_num(sample_rate));
  const double per = 1000.0 / sample_rate;
  if (std::abs(per - std::round(per)) > 1e-9)
    bad("sample_rate", "expected a rate that divides the 1000 Hz control rate, got " + short_num(sample_rate));
  if (!one_of(identification.method, kIdentMethods))
    bad("identification.method", "expected one of " + join(kIdentMethods) + ", got '" + identification.method + "'");
  if (!one_of(controller.mass_model, kMassModels))
    bad("controller.mass_model", "expected one of " + join(kMassModels) + ", got '" + controller.mass_model + "'");
  if (excitation.pushes < 0) bad("excitation.pushes", "expected a count >= 0, got " + std::to_string(excitation.pushes));
  if (excitation.pushes > 0 && !(2.0 * excitation.push_margin_s < duration))
    bad("excitation.push_margin", "expected 2 × margin < duration, got margin " + short_num(excitation.push_margin_s));
  const Range& si = excitation.speed_interval_s;
  if (si.hi > 0.0 && !(si.lo >= 0.1))
    bad("excitation.speed_interval", "expected 0 (one speed per instance) or a range with lo >= 0.1 s, got [" +
                                         short_num(si.lo) + ", " + short_num(si.hi) + "]");
  const ForceDitherConfig& fd = excitation.force_dither;
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(fd.amplitude_N[a]) && fd.amplitude_N[a] >= 0.0 && fd.amplitude_N[a] <= 1000.0))
      bad("excitation.force_dither.amplitude",
          "expected amplitudes in [0, 1000] N, got " + short_num(fd.amplitude_N[a]));
  const double nyquist = 0.5 * kControlRateHz;
  if (!(fd.bandwidth_hz > 0.0 && fd.bandwidth_hz < nyquist))
    bad("excitation.force_dither.bandwidth", "expected a bandwidth in (0, " + short_num(nyquist) +
                                                 ") Hz (below the Nyquist frequency of the " +
                                                 short_num(kControlRateHz) + " Hz control rate), got " +
                                                 short_num(fd.bandwidth_hz));
  if (max_attempts < 1) bad("replacement.max_attempts", "expected a count >= 1, got " + std::to_string(max_attempts));
}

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
    c.payload.mass_kg = get_range(*p, "mass", 0.0, kMaxPayloadKg, c.payload.mass_kg);
    c.payload.com_offset_xy_m = get_range(*p, "com_offset_xy", -0.5, 0.5, c.payload.com_offset_xy_m);
    c.payload.com_offset_z_m = p->get_double_in("com_offset_z", -0.5, 0.5, c.payload.com_offset_z_m);
    p->finish();
  }
  if (auto id = root.child_opt("identification")) {
    c.identification.method = id->get_string("method", c.identification.method);
    if (!one_of(c.identification.method, kIdentMethods))
      id->fail("method", "expected one of " + join(kIdentMethods) + ", got '" + c.identification.method + "'");
    c.identification.max_time = id->get_double_in("max_time", 0.1, 60.0, c.identification.max_time);
    id->finish();
  }
  {
    const ConfigNode n = root.node("controller");
    if (n.is_map()) {
      c.controller.name = n.get_string("name");
      c.controller.mass_model = n.get_string("mass_model", c.controller.mass_model);
      if (!one_of(c.controller.mass_model, kMassModels))
        n.fail("mass_model", "expected one of " + join(kMassModels) + ", got '" + c.controller.mass_model + "'");
      c.controller.defaults = n.get_string("defaults", c.controller.defaults);
      if (!one_of(c.controller.defaults, kDefaults))
        n.fail("defaults", "expected one of " + join(kDefaults) + ", got '" + c.controller.defaults + "'");
      n.finish();
    } else if (n.is_scalar()) {
      c.controller.name = n.as_string();
    } else {
      n.fail("", "expected a controller name or a mapping {name: ..., mass_model: ...}");
    }
  }
  if (auto g = root.child_opt("gait")) {
    c.gait.type = g->get_string("type", c.gait.type);
    if (c.gait.type != "trot" && c.gait.type != "stand")
      g->fail("type", "expected trot or stand, got '" + c.gait.type + "'");
    c.gait.period = g->get_double_in("period", 0.1, 2.0, c.gait.period);
    c.gait.duty = g->get_double_in("duty", 0.3, 0.9, c.gait.duty);
    g->finish();
  }
  if (auto e = root.child_opt("excitation")) {
    ExcitationConfig& x = c.excitation;
    x.yaw_rad = get_range(*e, "yaw", -M_PI, M_PI, x.yaw_rad);
    x.speed_mps = get_range(*e, "speed", -1.0, 1.0, x.speed_mps);
    x.speed_interval_s = get_range(*e, "speed_interval", 0.0, 3600.0, x.speed_interval_s);
    x.height_m = get_range(*e, "height", 0.2, 0.5, x.height_m);
    x.pitch_rad = get_range(*e, "pitch", -0.3, 0.3, x.pitch_rad);
    x.pushes = e->get_int("pushes", x.pushes);
    if (x.pushes < 0 || x.pushes > 100) e->fail("pushes", "expected a count in [0, 100], got " + std::to_string(x.pushes));
    x.push_force_N = get_range(*e, "push_force", 0.0, 5000.0, x.push_force_N);
    x.push_duration_s = get_range(*e, "push_duration", 1e-3, 10.0, x.push_duration_s);
    x.push_margin_s = e->get_double_in("push_margin", 0.0, 3600.0, x.push_margin_s);
    if (auto fd = e->child_opt("force_dither")) {
      // Ranges are checked by validate() (below), with the same message for a file and code.
      ForceDitherConfig& f = x.force_dither;
      if (fd->has("amplitude"))
        f.amplitude_N = fd->node("amplitude").is_scalar() ? Vec3::Constant(fd->get_double("amplitude"))
                                                          : fd->get_vec3("amplitude");
      f.bandwidth_hz = fd->get_double("bandwidth", f.bandwidth_hz);
      fd->finish();
    }
    e->finish();
  }
  if (auto r = root.child_opt("replacement")) {
    c.max_attempts = r->get_int("max_attempts", c.max_attempts);
    if (c.max_attempts < 1 || c.max_attempts > 1000)
      r->fail("max_attempts", "expected a count in [1, 1000], got " + std::to_string(c.max_attempts));
    r->finish();
  }
  if (auto f = root.child_opt("fall")) {
    c.fall_height_fraction = f->get_double_in("height_fraction", 0.0, 1.0, c.fall_height_fraction);
    c.fall_tilt_rad = f->get_double_in("tilt", 0.0, M_PI, c.fall_tilt_rad);
    f->finish();
  }
  c.start_timeout = root.get_double_in("start_timeout", 0.0, 60.0, c.start_timeout);
  root.finish();
  c.validate();
  return c;
}

DatagenConfig load_datagen_config(const std::string& file) { return parse_datagen_config(ConfigNode::load_file(file)); }

std::string DatagenConfig::to_yaml() const {
  std::ostringstream y;
  const auto range = [](const Range& r) { return "[" + num(r.lo) + ", " + num(r.hi) + "]"; };
  y << "robot: " << robot << "\n"
    << "seed: " << seed << "\n"
    << "instances: " << instances << "\n"
    << "duration: " << num(duration) << "\n"
    << "sample_rate: " << num(sample_rate) << "\n"
    << "payload: {mass: " << range(payload.mass_kg) << ", com_offset_xy: " << range(payload.com_offset_xy_m)
    << ", com_offset_z: " << num(payload.com_offset_z_m) << "}\n"
    << "identification: {method: " << identification.method << ", max_time: " << num(identification.max_time) << "}\n"
    << "controller: {name: " << controller.name << ", mass_model: " << controller.mass_model
    << (controller.defaults == "recording" ? "" : ", defaults: " + controller.defaults) << "}\n"
    << "gait: {type: " << gait.type << ", period: " << num(gait.period) << ", duty: " << num(gait.duty) << "}\n"
    << "excitation: {yaw: " << range(excitation.yaw_rad) << ", speed: " << range(excitation.speed_mps)
    << ", height: " << range(excitation.height_m) << ", pitch: " << range(excitation.pitch_rad)
    << ", pushes: " << excitation.pushes << ", push_force: " << range(excitation.push_force_N)
    << ", push_duration: " << range(excitation.push_duration_s) << ", push_margin: " << num(excitation.push_margin_s);
  // Written only when on, so that configurations without them keep the canonical text (and
  // the dataset bytes) they had before these settings existed.
  if (excitation.speed_interval_s.hi > 0.0) y << ", speed_interval: " << range(excitation.speed_interval_s);
  const ForceDitherConfig& fd = excitation.force_dither;
  if (fd.enabled())
    y << ", force_dither: {amplitude: [" << num(fd.amplitude_N.x()) << ", " << num(fd.amplitude_N.y()) << ", "
      << num(fd.amplitude_N.z()) << "], bandwidth: " << num(fd.bandwidth_hz) << "}";
  y << "}\n"
    << "replacement: {max_attempts: " << max_attempts << "}\n"
    << "fall: {height_fraction: " << num(fall_height_fraction) << ", tilt: " << num(fall_tilt_rad) << "}\n"
    << "start_timeout: " << num(start_timeout) << "\n";
  return y.str();
}

// ---------------------------------------------------------------------------------------------
// Draws

InstanceDraw draw_instance(const DatagenConfig& c, std::int64_t index, std::int64_t attempt) {
  InstanceDraw d;
  d.index = index;
  d.attempt = attempt;
  std::mt19937_64 pay = stream(c.seed, index, 0, kPayloadStream);
  d.payload.mass_kg = c.payload.mass_kg.at(uniform01(pay));
  d.payload.com_offset_B.x() = c.payload.com_offset_xy_m.at(uniform01(pay));
  d.payload.com_offset_B.y() = c.payload.com_offset_xy_m.at(uniform01(pay));
  d.payload.com_offset_B.z() = c.payload.com_offset_z_m;

  std::mt19937_64 cmd = stream(c.seed, index, attempt, kCommandStream);
  d.seed = static_cast<std::int64_t>(cmd() >> 1);
  const ExcitationConfig& e = c.excitation;
  d.yaw0 = e.yaw_rad.at(uniform01(cmd));
  d.speed = e.speed_mps.at(uniform01(cmd));
  d.height = e.height_m.at(uniform01(cmd));
  d.pitch = e.pitch_rad.at(uniform01(cmd));
  const double slot = (c.duration - 2.0 * e.push_margin_s) / std::max(1, e.pushes);
  for (int k = 0; k < e.pushes; ++k) {
    pinn::PushRecord p;
    p.duration_s = e.push_duration_s.at(uniform01(cmd));
    const double latest = std::max(0.0, slot - p.duration_s);
    p.time_s = e.push_margin_s + k * slot + latest * uniform01(cmd);
    const double angle = 2.0 * M_PI * uniform01(cmd);
    const double f = e.push_force_N.at(uniform01(cmd));
    p.force_W = Vec3(f * std::cos(angle), f * std::sin(angle), 0.0);
    d.pushes.push_back(p);
  }
  if (e.speed_interval_s.hi > 0.0) {
    std::mt19937_64 sp = stream(c.seed, index, attempt, kSpeedStream);
    for (double t = e.speed_interval_s.at(uniform01(sp)); t < c.duration; t += e.speed_interval_s.at(uniform01(sp)))
      d.speed_changes.push_back({t, e.speed_mps.at(uniform01(sp))});
  }
  return d;
}

// ---------------------------------------------------------------------------------------------
// One instance

InstanceOutcome simulate_instance(const DatagenConfig& c, const InstanceDraw& d, sim::Simulator& simulator,
                                  const std::function<void(double)>& progress) {
  const auto wall0 = std::chrono::steady_clock::now();
  InstanceOutcome out;
  simulator.set_events({}, {});
  simulator.set_payload(to_spec(d.payload));
  simulator.reset_standing(d.yaw0);
  const RobotDescription& robot = simulator.description();
  const double dt = simulator.timestep();
  const dynamics::SrbModel srb(dynamics::srb_params_from_robot(robot), robot.model_file);
  locomotion::GroundTruthEstimator truth(true);
  Vec12 tau = Vec12::Zero();
  const double expected_time =
      (c.identification.method == "opi" ? c.identification.max_time : 0.0) + c.duration + 0.5;
  const auto report = [&](double t) {
    if (progress) progress(std::min(0.99, t / expected_time));
  };
  const auto finish = [&] {
    out.sim_time_s = simulator.time();
    out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return out;
  };

  // Identification phase.
  double mass_est = d.payload.mass_kg;
  Vec3 offset_est = d.payload.com_offset_B;
  if (c.identification.method == "opi") {
    control::IdentificationControllerSettings s;
    s.ident.max_time = c.identification.max_time;
    s.ident.offset_z = c.payload.com_offset_z_m;
    control::IdentificationController ident(robot, s);
    ident.reset(simulator.measure());
    truth.reset(simulator.measure());
    const long max_ticks = std::lround((c.identification.max_time + 1.0) / dt);
    for (long j = 0; !ident.done() && j < max_ticks; ++j) {
      const RobotMeasurement& m = simulator.measure();
      truth.update(m);
      if (fallen(simulator, truth.state(), robot.stand_height, c)) {
        out.fell = true;
        out.fell_time_s = m.t;
        out.fell_phase = "identification";
        return finish();
      }
      ident.step(m, tau);
      simulator.step(tau);
      if (j % 100 == 0) report(simulator.time());
    }
    mass_est = ident.identifier().payload_mass();
    offset_est = ident.identifier().offset_B();
  }
  const double t_ident = simulator.time();

  // Trot phase.
  Scenario sc;
  sc.file = c.file;
  sc.robot = c.robot_path;
  sc.controller.name = c.controller.name;
  sc.controller.mass_model =
      c.controller.mass_model == "nominal" ? ControllerConfig::MassModel::Nominal : ControllerConfig::MassModel::True;
  sc.duration = c.duration;
  sc.seed = static_cast<int>(c.seed);
  sc.payload = d.payload;
  sc.identification.enabled = false;
  sc.reference.speed = d.speed;
  sc.reference.height = d.height;
  sc.reference.pitch = d.pitch;
  sc.reference.roll = 0.0;
  sc.reference.yaw = d.yaw0;
  sc.reference.speed_changes = d.speed_changes;
  sc.gait = c.gait;
  sim::PayloadSpec model_payload = to_spec(d.payload);
  if (c.controller.mass_model == "estimate") {
    model_payload.mass_kg = std::max(0.0, mass_est);
    model_payload.com_offset_B = offset_est;
  }
  const std::unique_ptr<control::Controller> controller =
      make_controller(sc, robot, model_payload,
                      c.controller.defaults == "tuned" ? ControllerDefaults::tuned : ControllerDefaults::recording);

  const int decim = static_cast<int>(std::lround(1.0 / (c.sample_rate * dt)));
  const auto n = static_cast<std::size_t>(std::lround(c.duration * c.sample_rate));
  pinn::InstanceRecord& r = out.record;
  r.index = d.index;
  r.seed = d.seed;
  r.attempt = d.attempt;
  r.payload_mass_kg = d.payload.mass_kg;
  r.payload_com_offset_m = d.payload.com_offset_B;
  r.mass_est_kg = mass_est;
  r.offset_est_m = offset_est;
  r.identification_time_s = t_ident;
  r.yaw0_rad = d.yaw0;
  r.speed_mps = d.speed;
  r.height_m = d.height;
  r.pitch_rad = d.pitch;
  r.resize(n);

  // The force dither (off: nothing below changes what is recorded or applied).
  const ForceDitherConfig& fdc = c.excitation.force_dither;
  std::optional<ForceDither> dither;
  std::vector<std::uint8_t> dithered_ticks;  // (n × 4) ticks of each interval with the dither applied per leg
  if (fdc.enabled()) {
    dither.emplace(fdc, dt);
    dither->reset(stream(c.seed, d.index, d.attempt, kDitherStream)());
    out.u_dither.assign(12 * n, 0.0);
    dithered_ticks.assign(kNumLegs * n, 0);
  }
  Input d_W = Input::Zero();

  controller->reset(simulator.measure());
  truth.reset(simulator.measure());
  const long wait_ticks = std::lround(c.start_timeout / dt);
  const long record_ticks = static_cast<long>(n) * decim;
  long j0 = -1;  // tick of sample 0
  for (long j = 0;; ++j) {
    const RobotMeasurement& m = simulator.measure();
    truth.update(m);
    const State& x = truth.state();
    const long rel = j0 >= 0 ? j - j0 : -1;
    if (rel >= 1) {
      // What acted over the step that just ended belongs to the interval of its start tick.
      const std::size_t k = static_cast<std::size_t>((rel - 1) / decim);
      for (int l = 0; l < kNumLegs; ++l)
        for (int a = 0; a < 3; ++a) r.F_meas[12 * k + 3 * l + a] += m.F_contact_W[l][a] / decim;
      for (int i = 0; i < 12; ++i) r.tau[12 * k + i] += m.tau[i] / decim;
    }
    if (rel == record_ticks) break;
    if (fallen(simulator, x, d.height, c)) {
      out.fell = true;
      out.fell_time_s = m.t;
      out.fell_phase = "locomotion";
      return finish();
    }
    controller->step(m, tau);
    const control::ControllerTelemetry& tel = controller->telemetry();
    if (j0 < 0 && tel.tracking) {
      j0 = j;
      r.record_start_s = m.t;
      for (pinn::PushRecord p : d.pushes) {
        p.time_s += m.t;
        r.pushes.push_back(p);
      }
      std::vector<sim::PushEvent> events;
      for (const pinn::PushRecord& p : r.pushes) events.push_back({p.time_s, p.duration_s, p.force_W});
      simulator.set_events(std::move(events), {});
    }
    if (j0 < 0 && j >= wait_ticks)
      throw InputError(c.file, "controller", "expected '" + c.controller.name + "' to start tracking within " +
                                                 short_num(c.start_timeout) + " s (start_timeout), it did not");
    if (j0 >= 0) {
      const long q = j - j0;
      const auto k = static_cast<std::size_t>(q / decim);
      if (q % decim == 0) {
        r.t[k] = m.t;
        const Vec3 rpy = x.segment<3>(sx::theta);
        for (int i = 0; i < 12; ++i) {
          r.x[12 * k + i] = x[i];
          r.x_ref[12 * k + i] = tel.x_ref[i];
          r.q[12 * k + i] = m.q[i];
          r.qd[12 * k + i] = m.qd[i];
        }
        for (int l = 0; l < kNumLegs; ++l) {
          Vec3 foot = m.p_WF[l];
          foot.z() -= robot.foot_radius;  // contact point under the sphere centre
          const Vec3 rc = foot - m.p_WB;
          for (int a = 0; a < 3; ++a) r.r_c[12 * k + 3 * l + a] = rc[a];
          r.contact[4 * k + l] = m.contact[l] ? 1 : 0;
          r.stance[4 * k + l] = tel.stance[l] ? 1 : 0;
        }
        const dynamics::Payload w_est = srb.payload_params(rpy, std::max(0.0, mass_est), offset_est - robot.com_B);
        const dynamics::Payload w_true =
            srb.payload_params(rpy, d.payload.mass_kg, d.payload.com_offset_B - robot.com_B);
        for (int i = 0; i < 4; ++i) {
          r.w_est[4 * k + i] = w_est[i];
          r.w_true[4 * k + i] = w_true[i];
        }
        if (k % 100 == 0) report(simulator.time());
      }
      if (dither) {
        // d acts on the legs the controller has in stance and that touch the ground, through
        // the leg controller's stance law τ = −J_Fᵀ F (F on the robot), then the same effort
        // limits. The other legs get none (their d is recorded as 0).
        dither->step(d_W);
        for (int l = 0; l < kNumLegs; ++l) {
          if (!(tel.stance[l] && m.contact[l])) {
            d_W.segment<3>(3 * l).setZero();
            continue;
          }
          const Vec3 lim = robot.effort_limit.segment<3>(kJointsPerLeg * l);
          const Vec3 want = tau.segment<3>(kJointsPerLeg * l) - m.J_F[l].transpose() * d_W.segment<3>(3 * l);
          const Vec3 applied = want.cwiseMax(-lim).cwiseMin(lim);
          if (applied != want) ++out.dither.saturated_ticks;
          ++out.dither.ticks;
          tau.segment<3>(kJointsPerLeg * l) = applied;
          ++dithered_ticks[kNumLegs * k + l];
        }
        for (int i = 0; i < 12; ++i) {
          r.u_cmd[12 * k + i] += (tel.u_cmd[i] + d_W[i]) / decim;
          out.u_dither[12 * k + i] += d_W[i] / decim;
        }
      } else {
        for (int i = 0; i < 12; ++i) r.u_cmd[12 * k + i] += tel.u_cmd[i] / decim;
      }
    }
    simulator.step(tau);
  }
  if (dither) {
    // The dither's share of the command, over the intervals dithered throughout.
    DitherStats& ds = out.dither;
    const auto full = [&](std::size_t k, int l) { return dithered_ticks[kNumLegs * k + l] == decim; };
    const auto dither_of = [&](std::size_t k, int l) { return Vec3(Eigen::Map<const Vec3>(&out.u_dither[12 * k + 3 * l])); };
    const auto own_of = [&](std::size_t k, int l) {
      return Vec3(Eigen::Map<const Vec3>(&r.u_cmd[12 * k + 3 * l]) - dither_of(k, l));
    };
    for (int l = 0; l < kNumLegs; ++l) {
      // Deviations from this leg's means over the instance (the payload and the leg's share of
      // the weight set the mean force; the variation is what the data show about ∂x/∂u).
      std::int64_t count = 0;
      Vec3 mean_d = Vec3::Zero(), mean_c = Vec3::Zero();
      for (std::size_t k = 0; k < n; ++k)
        if (full(k, l)) {
          ++count;
          mean_d += dither_of(k, l);
          mean_c += own_of(k, l);
        }
      if (count == 0) continue;
      mean_d /= static_cast<double>(count);
      mean_c /= static_cast<double>(count);
      for (std::size_t k = 0; k < n; ++k) {
        if (!full(k, l)) continue;
        const Vec3 dk = dither_of(k, l), ck = own_of(k, l);
        ++ds.intervals;
        ds.m2_d += (dk - mean_d).cwiseAbs2();
        ds.m2_c += (ck - mean_c).cwiseAbs2();
        ds.m2_cd += (ck - mean_c).cwiseProduct(dk - mean_d);
        if (k > 0 && full(k - 1, l)) {
          ++ds.changes;
          ds.sum_dd2 += (dk - dither_of(k - 1, l)).cwiseAbs2();
          ds.sum_dc2 += (ck - own_of(k - 1, l)).cwiseAbs2();
        }
      }
    }
  }
  return finish();
}

void DitherStats::add(const DitherStats& o) {
  intervals += o.intervals;
  m2_d += o.m2_d;
  m2_c += o.m2_c;
  m2_cd += o.m2_cd;
  changes += o.changes;
  sum_dd2 += o.sum_dd2;
  sum_dc2 += o.sum_dc2;
  ticks += o.ticks;
  saturated_ticks += o.saturated_ticks;
}

nlohmann::json DitherStats::to_json() const {
  const auto arr = [](const Vec3& v) { return nlohmann::json{v.x(), v.y(), v.z()}; };
  const double n = std::max<double>(1.0, static_cast<double>(intervals));
  const double nc = std::max<double>(1.0, static_cast<double>(changes));
  const Vec3 var_d = m2_d / n, var_c = m2_c / n, cov = m2_cd / n;
  const Vec3 var_u = (var_c + var_d + 2.0 * cov).cwiseMax(0.0);
  Vec3 share = Vec3::Zero(), corr = Vec3::Zero();
  for (int a = 0; a < 3; ++a) {
    if (var_u[a] > 0.0) share[a] = var_d[a] / var_u[a];
    if (var_c[a] > 0.0 && var_d[a] > 0.0) corr[a] = cov[a] / std::sqrt(var_c[a] * var_d[a]);
  }
  return {{"intervals", intervals},
          {"sigma_dither_N", arr(var_d.cwiseSqrt())},
          {"sigma_controller_N", arr(var_c.cwiseSqrt())},
          {"sigma_command_N", arr(var_u.cwiseSqrt())},
          {"correlation", arr(corr)},
          {"variance_share", arr(share)},
          {"rms_change_dither_N", arr((sum_dd2 / nc).cwiseSqrt())},
          {"rms_change_controller_N", arr((sum_dc2 / nc).cwiseSqrt())},
          {"saturated_fraction", ticks > 0 ? static_cast<double>(saturated_ticks) / static_cast<double>(ticks) : 0.0}};
}

// ---------------------------------------------------------------------------------------------
// Parallel generation

Shard parse_shard(const std::string& text) {
  const auto bad = [&] {
    throw InputError("", "--shard", "expected i/n with 0 <= i < n, got '" + text + "'");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) bad();
  Shard s;
  try {
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) bad();
    const std::string rest = text.substr(slash + 1);
    s.count = std::stoi(rest, &used);
    if (used != rest.size()) bad();
  } catch (const std::logic_error&) {
    bad();
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) bad();
  return s;
}

std::string metrics_path(const std::string& out, const std::string& metrics_out) {
  if (!metrics_out.empty()) return metrics_out;
  fs::path p(out);
  if (p.extension() == ".h5") p.replace_extension();
  p += ".metrics.json";
  return p.string();
}

namespace {

// An attempt that fell, for the log and the metrics.
struct FallRecord {
  std::int64_t index = 0, attempt = 0, seed = 0;
  double mass_kg = 0.0, time_s = 0.0;
  std::string phase;
};

struct InstanceStats {
  std::int64_t index = 0, attempts = 0;
  double sim_time_s = 0.0, wall_time_s = 0.0;  // of the kept attempt
  double mass_error_kg = 0.0, offset_error_m = 0.0;
  DitherStats dither;  // of the kept attempt
};

pinn::DatasetHeader make_header(const DatagenConfig& c, const Shard& shard) {
  pinn::DatasetHeader h;
  h.config_yaml = c.to_yaml();
  h.config_file = c.file;
  h.seed = c.seed;
  h.instances_total = c.instances;
  h.shard_index = shard.index;
  h.shard_count = shard.count;
  h.sample_rate_hz = c.sample_rate;
  h.robot = c.robot;
  h.controller = c.controller.name;
  h.identification = c.identification.method;
  return h;
}

}  // namespace

DatagenResult generate_dataset(const DatagenConfig& c, const DatagenOptions& o) {
  c.validate();
  if (o.out.empty()) throw InputError("", "--out", "expected an output file, got nothing");
  if (o.threads < 0) throw InputError("", "--threads", "expected a count >= 0, got " + std::to_string(o.threads));
  if (o.shard.count < 1 || o.shard.index < 0 || o.shard.index >= o.shard.count)
    throw InputError("", "--shard", "expected i/n with 0 <= i < n");
  const std::string metrics_file = metrics_path(o.out, o.metrics_out);

  std::vector<std::int64_t> todo;
  for (std::int64_t i = o.shard.index; i < c.instances; i += o.shard.count) todo.push_back(i);
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const int threads =
      std::max(1, std::min(o.threads > 0 ? o.threads : hw, static_cast<int>(std::max<std::size_t>(1, todo.size()))));

  // Fail early (before any thread or file) on a controller this build does not provide.
  {
    sim::Simulator probe(c.robot_path);
    Scenario sc;
    sc.file = c.file;
    sc.controller.name = c.controller.name;
    make_controller(sc, probe.description(), sim::PayloadSpec{});
  }

  std::mutex mutex;
  std::condition_variable ready_cv;
  std::map<std::int64_t, pinn::InstanceRecord> ready;  // finished, not yet written
  std::vector<InstanceStats> stats;
  std::vector<FallRecord> falls;
  std::exception_ptr error;
  std::atomic<bool> abort{false};
  std::atomic<std::size_t> next{0};
  std::vector<double> fraction(static_cast<std::size_t>(threads), 0.0);  // of each worker's instance

  ProgressSettings ps;
  ps.label = "datagen";
  ps.unit = "instances";
  std::unique_ptr<Progress> bar;
  if (o.progress) bar = std::make_unique<Progress>(ps, static_cast<double>(todo.size()));
  const bool on_terminal = bar && bar->terminal();

  const auto worker = [&](int w) {
    try {
      sim::Simulator simulator(c.robot_path);
      for (std::size_t t = next++; t < todo.size() && !abort; t = next++) {
        const std::int64_t index = todo[t];
        InstanceOutcome result;
        std::int64_t attempt = 0;
        for (; attempt < c.max_attempts && !abort; ++attempt) {
          const InstanceDraw draw = draw_instance(c, index, attempt);
          result = simulate_instance(c, draw, simulator, [&](double f) {
            std::lock_guard<std::mutex> lock(mutex);
            fraction[w] = f;
          });
          if (!result.fell) break;
          FallRecord fr{index, attempt, draw.seed, draw.payload.mass_kg, result.fell_time_s, result.fell_phase};
          std::lock_guard<std::mutex> lock(mutex);
          falls.push_back(fr);
          if (o.log_falls)
            std::fprintf(stderr, "%sdatagen: instance %lld attempt %lld (payload %.2f kg) fell at t = %.3f s during %s; replaced\n",
                         on_terminal ? "\r\033[K" : "", static_cast<long long>(index),
                         static_cast<long long>(attempt), fr.mass_kg, fr.time_s,
                         fr.phase.c_str());
        }
        if (abort) return;
        if (result.fell)
          throw std::runtime_error("datagen: instance " + std::to_string(index) + " fell in all " +
                                   std::to_string(c.max_attempts) + " attempts (replacement.max_attempts)");
        InstanceStats st;
        st.index = index;
        st.attempts = attempt + 1;
        st.sim_time_s = result.sim_time_s;
        st.wall_time_s = result.wall_time_s;
        st.mass_error_kg = result.record.mass_est_kg - result.record.payload_mass_kg;
        st.offset_error_m = (result.record.offset_est_m - result.record.payload_com_offset_m).head<2>().norm();
        st.dither = result.dither;
        std::lock_guard<std::mutex> lock(mutex);
        fraction[w] = 0.0;
        stats.push_back(st);
        ready.emplace(index, std::move(result.record));
        ready_cv.notify_all();
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      abort = true;
      ready_cv.notify_all();
    }
  };

  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  // Joins the workers on every exit path (an exception in the writer stops them first).
  struct Joiner {
    std::vector<std::thread>& pool;
    std::atomic<bool>& abort;
    ~Joiner() {
      abort = true;
      for (auto& t : pool)
        if (t.joinable()) t.join();
    }
  } joiner{pool, abort};
  for (int w = 0; w < threads; ++w) pool.emplace_back(worker, w);

  const pinn::DatasetHeader header = make_header(c, o.shard);
  std::int64_t replaced = 0;
  write_atomic_with(o.out, [&](const fs::path& tmp) {
    pinn::DatasetWriter writer(tmp.string(), header);
    std::size_t written = 0;
    while (written < todo.size()) {
      pinn::InstanceRecord rec;
      {
        std::unique_lock<std::mutex> lock(mutex);
        ready_cv.wait_for(lock, std::chrono::milliseconds(200),
                          [&] { return error || ready.count(todo[written]) > 0; });
        if (error) std::rethrow_exception(error);
        if (bar) {
          double done = static_cast<double>(stats.size());
          for (double f : fraction) done += f;
          bar->update(done);
        }
        const auto it = ready.find(todo[written]);
        if (it == ready.end()) continue;
        rec = std::move(it->second);
        ready.erase(it);
      }
      writer.append(rec);
      replaced += rec.attempt;
      ++written;
    }
    writer.close();
  });
  for (auto& t : pool) t.join();
  if (bar) bar->finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::sort(stats.begin(), stats.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
  std::sort(falls.begin(), falls.end(),
            [](const auto& a, const auto& b) { return std::tie(a.index, a.attempt) < std::tie(b.index, b.attempt); });
  nlohmann::json j;
  j["file"] = o.out;
  j["config"] = c.file;
  j["instances"] = todo.size();
  j["instances_total"] = c.instances;
  j["samples_per_instance"] = std::lround(c.duration * c.sample_rate);
  j["shard"] = {o.shard.index, o.shard.count};
  j["threads"] = threads;
  j["replaced"] = replaced;
  j["wall_time_s"] = wall;
  double sim_total = 0.0, wall_total = 0.0, max_mass_err = 0.0, max_offset_err = 0.0;
  std::vector<double> speed;
  nlohmann::json per = nlohmann::json::array();
  for (const InstanceStats& s : stats) {
    sim_total += s.sim_time_s;
    wall_total += s.wall_time_s;
    speed.push_back(s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0);
    max_mass_err = std::max(max_mass_err, std::abs(s.mass_error_kg));
    max_offset_err = std::max(max_offset_err, s.offset_error_m);
    per.push_back({{"index", s.index},
                   {"attempts", s.attempts},
                   {"sim_time_s", s.sim_time_s},
                   {"wall_time_s", s.wall_time_s},
                   {"realtime_factor", speed.back()},
                   {"mass_error_kg", s.mass_error_kg},
                   {"offset_error_xy_m", s.offset_error_m}});
  }
  j["sim_time_s"] = sim_total;
  j["instance_realtime_factor"] = to_json(timing_stats(speed));
  j["aggregate_realtime_factor"] = wall > 0.0 ? sim_total / wall : 0.0;
  j["max_abs_mass_error_kg"] = max_mass_err;
  j["max_offset_error_xy_m"] = max_offset_err;
  nlohmann::json fell = nlohmann::json::array();
  for (const FallRecord& f : falls)
    fell.push_back({{"index", f.index},
                    {"attempt", f.attempt},
                    {"seed", f.seed},
                    {"payload_mass_kg", f.mass_kg},
                    {"fell_time_s", f.time_s},
                    {"phase", f.phase}});
  j["fallen_attempts"] = fell;
  if (c.excitation.force_dither.enabled()) {
    DitherStats pooled;
    for (const InstanceStats& s : stats) pooled.add(s.dither);
    j["force_dither"] = pooled.to_json();
  }
  j["per_instance"] = per;
  write_file_atomic(metrics_file, j.dump(2) + "\n");

  DatagenResult res;
  res.metrics = j;
  res.instances = static_cast<std::int64_t>(todo.size());
  res.replaced = replaced;
  res.wall_time_s = wall;
  return res;
}

// ---------------------------------------------------------------------------------------------
// Merge

nlohmann::json merge_datasets(const std::vector<std::string>& inputs, const std::string& out,
                              const std::string& metrics_out) {
  if (inputs.empty()) throw InputError("", "merge", "expected at least one input file, got none");
  if (out.empty()) throw InputError("", "--out", "expected an output file, got nothing");
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<pinn::DatasetReader>> readers;
  for (const std::string& f : inputs) readers.push_back(std::make_unique<pinn::DatasetReader>(f));
  const pinn::DatasetHeader& h0 = readers[0]->header();
  std::map<std::int64_t, std::pair<const pinn::DatasetReader*, std::size_t>> where;  // index → file, position
  std::vector<bool> shard_seen(static_cast<std::size_t>(h0.shard_count), false);
  for (const auto& r : readers) {
    const pinn::DatasetHeader& h = r->header();
    const auto differs = [&](const std::string& field) {
      throw InputError(r->path(), field, "expected the same " + field + " as " + readers[0]->path() +
                                             " (shards of one datagen run), got a different one");
    };
    if (h.config_yaml != h0.config_yaml) differs("config");
    if (h.seed != h0.seed) differs("seed");
    if (h.instances_total != h0.instances_total) differs("instances_total");
    if (h.shard_count != h0.shard_count) differs("shard_count");
    if (h.sample_rate_hz != h0.sample_rate_hz) differs("sample_rate_hz");
    if (h.generator != h0.generator || h.robot != h0.robot || h.controller != h0.controller ||
        h.identification != h0.identification || h.config_file != h0.config_file)
      differs("header");
    if (shard_seen[static_cast<std::size_t>(h.shard_index)])
      throw InputError(r->path(), "shard_index", "expected each shard once, got shard " +
                                                     std::to_string(h.shard_index) + " twice");
    shard_seen[static_cast<std::size_t>(h.shard_index)] = true;
    for (std::size_t i = 0; i < r->size(); ++i) {
      const std::int64_t idx = r->summaries()[i].index;
      if (where.count(idx))
        throw InputError(r->path(), pinn::instance_group_name(idx),
                         "expected each instance once, got it also in " + where[idx].first->path());
      where[idx] = {r.get(), i};
    }
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t i = 0; i < h0.instances_total; ++i)
    if (!where.count(i)) missing.push_back(i);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 8; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 8) list += ", …";
    throw InputError(inputs[0], "instances", "expected all " + std::to_string(h0.instances_total) +
                                                 " instances of the run, missing " + std::to_string(missing.size()) +
                                                 " (" + list + ")");
  }
  pinn::DatasetHeader header = h0;
  header.shard_index = 0;
  header.shard_count = 1;
  std::int64_t replaced = 0;
  write_atomic_with(out, [&](const fs::path& tmp) {
    pinn::DatasetWriter writer(tmp.string(), header);
    for (const auto& [idx, src] : where) {
      const pinn::InstanceRecord rec = src.first->read(src.second);
      replaced += rec.attempt;
      writer.append(rec);
    }
    writer.close();
  });
  nlohmann::json j;
  j["file"] = out;
  j["inputs"] = inputs;
  j["instances"] = where.size();
  j["replaced"] = replaced;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  write_file_atomic(metrics_path(out, metrics_out), j.dump(2) + "\n");
  return j;
}

// ---------------------------------------------------------------------------------------------
// Checks

PairResidual pair_model_residual(const pinn::TrainingPairs& p, const dynamics::SrbModel& model,
                                 const dynamics::PayloadPhysics& payload) {
  PairResidual r;
  r.pairs = p.size();
  const bool composite = payload.model == dynamics::PayloadModel::composite;
  if (composite && p.r_p.size() != 3 * p.size())
    throw InputError("pairs", "r_p", "expected the payload CoM of every pair for the composite model, got " +
                                         std::to_string(p.r_p.size()) + " values");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const State x0 = Eigen::Map<const State>(&p.x0[12 * i]);
    const State xT = Eigen::Map<const State>(&p.xT[12 * i]);
    const Input u = Eigen::Map<const Input>(&p.u[12 * i]);
    const FootVecs r_c = Eigen::Map<const FootVecs>(&p.r_c[12 * i]);
    State xp;
    if (composite) {
      const double m_p = std::max(0.0, p.w[4 * i]);
      const dynamics::SrbModel body(dynamics::composite_srb_params(model.params(), m_p, Eigen::Map<const Vec3>(&p.r_p[3 * i]),
                                                                   m_p * payload.inertia_per_kg));
      xp = dynamics::rk4_step(body, x0, u, r_c, dynamics::Payload::Zero(), p.T[i]);
    } else {
      xp = dynamics::rk4_step(model, x0, u, r_c, Eigen::Map<const Vec4>(&p.w[4 * i]), p.T[i]);
    }
    for (int b = 0; b < 4; ++b) {
      r.rms_error[b] += (xp - xT).segment<3>(3 * b).squaredNorm();
      r.rms_change[b] += (xT - x0).segment<3>(3 * b).squaredNorm();
    }
  }
  if (r.pairs > 0) {
    r.rms_error = (r.rms_error / static_cast<double>(r.pairs)).cwiseSqrt();
    r.rms_change = (r.rms_change / static_cast<double>(r.pairs)).cwiseSqrt();
  }
  return r;
}

nlohmann::json check_dataset(const std::string& dataset, const std::string& out_dir, const std::vector<int>& windows,
                             bool gyroscopic, const std::string& robot_mjcf, const dynamics::PayloadPhysics& payload) {
  payload.validate("payload");
  if (out_dir.empty()) throw InputError("", "--out", "expected an output directory, got nothing");
  const pinn::DatasetReader rd(dataset);
  const std::string robot = robot_mjcf.empty() ? rd.header().robot : robot_mjcf;
  if (!fs::exists(robot))
    throw InputError(dataset, "robot", "expected the robot model '" + robot + "' to exist (run from the repo root or pass --robot)");
  const sim::Simulator simulator(robot);
  dynamics::SrbParams params = dynamics::srb_params_from_robot(simulator.description());
  params.gyroscopic = gyroscopic;
  const dynamics::SrbModel model(params, robot);
  std::vector<std::int64_t> all;
  for (const pinn::InstanceSummary& s : rd.summaries()) all.push_back(s.index);
  const auto blocks = [](const Vec4& v) {
    return nlohmann::json{{"p_m", v[0]}, {"theta_rad", v[1]}, {"v_mps", v[2]}, {"omega_radps", v[3]}};
  };
  nlohmann::json results = nlohmann::json::array();
  for (int k : windows) {
    for (const pinn::PairInput input : {pinn::PairInput::commanded, pinn::PairInput::measured}) {
      for (const pinn::PairHold hold : {pinn::PairHold::mean, pinn::PairHold::start}) {
        pinn::PairSettings ps;
        ps.window_samples = {k};
        ps.input = input;
        ps.hold = hold;
        ps.validate();
        const PairResidual r = pair_model_residual(pinn::read_pairs(rd, all, ps), model, payload);
        results.push_back({{"T_s", k / rd.header().sample_rate_hz},
                           {"input", pinn::to_string(input)},
                           {"hold", pinn::to_string(hold)},
                           {"pairs", r.pairs},
                           {"rms_error", blocks(r.rms_error)},
                           {"rms_change", blocks(r.rms_change)}});
      }
    }
  }
  nlohmann::json j;
  j["dataset"] = dataset;
  j["instances"] = rd.size();
  j["model"] = gyroscopic ? "srb_rk4_gyroscopic" : "srb_rk4";
  j["payload_model"] = dynamics::to_string(payload.model);
  j["exclude_pushes"] = pinn::PairSettings{}.exclude_pushes;
  j["results"] = results;
  ensure_dir(out_dir);
  write_file_atomic(fs::path(out_dir) / "metrics.json", j.dump(2) + "\n");
  return j;
}

}  // namespace pinnpc::experiments
