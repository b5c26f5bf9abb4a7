// The scenario's keys of the gap to a real robot (docs/robustness.md): `profile`, `mismatch`,
// `actuators`, `payload.motion`. The simulator checks the values again (sim::*::validate).
#include <stdexcept>

#include "experiments/scenario/scenario.hpp"

namespace pinnpc::experiments {

namespace {

// A number (every element) or a list of `n` numbers, each in [lo, hi].
template <typename Out>
void numbers_in(const ConfigNode& n, const std::string& key, std::size_t count, double lo, double hi, Out& out) {
  const ConfigNode v = n.node(key);
  std::vector<double> values;
  if (v.is_sequence()) {
    values = n.get_doubles(key, count);
  } else {
    values.assign(count, n.get_double(key));
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!(values[i] >= lo && values[i] <= hi))
      n.fail(key, "expected values in [" + format_value(lo) + ", " + format_value(hi) + "], got " + format_value(values[i]));
    out[static_cast<decltype(out.size())>(i)] = values[i];
  }
}

}  // namespace

RealismProfile realism_profile(const std::string& name) {
  RealismProfile p;
  if (name == "ideal") return p;
  if (name != "realistic") throw std::invalid_argument("realism_profile: unknown profile " + name);
  sim::ActuatorSpec& a = p.actuators;
  a.lag_s = 0.003;               // ≈ 50 Hz torque bandwidth of the drive and its bus
  a.no_load_speed_hinge = 30.0;  // rad/s at the joint (a quadruped's QDD knee/hip class)
  a.no_load_speed_slide = 1.5;   // m/s (a ball-screw knee)
  a.friction = 0.01;             // Coulomb, 1 % of each joint's effort limit
  a.command_delay_ticks = 1;     // 1 ms each way: a 1 kHz bus
  a.measurement_delay_ticks = 1;
  NoiseConfig& n = p.noise;      // docs/ident.md's "noise on", plus MEMS IMU biases
  n.joint_torque = 0.02;
  n.joint_velocity = 0.02;
  n.imu_gyro = 0.0055;
  n.imu_acc = 0.04;
  n.imu_orientation = 0.001;
  n.imu_gyro_bias = 5e-4;        // rad/s (≈ 0.03 °/s left after a start-up calibration)
  n.imu_acc_bias = 0.05;         // m/s² (≈ 5 mg)
  n.imu_gyro_bias_walk = 2e-5;   // rad/s/√s
  n.imu_acc_bias_walk = 5e-4;    // m/s²/√s
  return p;
}

sim::ModelMismatch parse_mismatch(const ConfigNode& n) {
  if (!n.is_map()) n.fail("", "expected a mapping {torso_mass, leg_mass, inertia, com_shift, leg_length, motor_strength}");
  sim::ModelMismatch x;
  x.torso_mass = n.get_double_in("torso_mass", -0.5, 1.0, 0.0);
  x.leg_mass = n.get_double_in("leg_mass", -0.5, 1.0, 0.0);
  x.inertia = n.get_double_in("inertia", -0.5, 1.0, 0.0);
  x.com_shift_B = n.get_vec3("com_shift", Vec3::Zero());
  for (int i = 0; i < 3; ++i)
    if (!(std::abs(x.com_shift_B(i)) <= 0.1)) n.fail("com_shift", "expected shifts within ±0.1 m, got " + format_value(x.com_shift_B(i)));
  if (n.has("leg_length")) numbers_in(n, "leg_length", kNumLegs, -0.05, 0.05, x.leg_length_m);
  if (n.has("motor_strength")) numbers_in(n, "motor_strength", kNumJoints, -0.5, 0.5, x.motor_strength);
  n.node_opt("leg_length");
  n.node_opt("motor_strength");
  n.finish();
  return x;
}

sim::ActuatorSpec parse_actuators(const ConfigNode& n, const sim::ActuatorSpec& base) {
  if (!n.is_map()) n.fail("", "expected a mapping {lag, no_load_speed_hinge, no_load_speed_slide, friction, damping_scale, command_delay, measurement_delay}");
  sim::ActuatorSpec a = base;
  a.lag_s = n.get_double_in("lag", 0.0, 0.1, a.lag_s);
  for (auto [key, field] : {std::pair{"no_load_speed_hinge", &a.no_load_speed_hinge}, std::pair{"no_load_speed_slide", &a.no_load_speed_slide}}) {
    *field = n.get_double_in(key, 0.0, 1000.0, *field);
    if (*field != 0.0 && *field < 0.1) n.fail(key, "expected 0 (no speed limit) or a speed in [0.1, 1000], got " + format_value(*field));
  }
  a.friction = n.get_double_in("friction", 0.0, 0.2, a.friction);
  a.damping_scale = n.get_double_in("damping_scale", -1.0, 10.0, a.damping_scale);
  for (auto [key, field] : {std::pair{"command_delay", &a.command_delay_ticks}, std::pair{"measurement_delay", &a.measurement_delay_ticks}}) {
    *field = n.get_int(key, *field);
    if (*field < 0 || *field > 50) n.fail(key, "expected a number of 1 kHz ticks in [0, 50], got " + std::to_string(*field));
  }
  n.finish();
  return a;
}

sim::PayloadMotion parse_payload_motion(const ConfigNode& n) {
  if (!n.is_map()) n.fail("", "expected a mapping {type: none | slide | slosh, fraction, range, frequency, damping_ratio, friction}");
  sim::PayloadMotion m;
  const std::string type = n.get_string("type");
  if (type == "slide") m.type = sim::PayloadMotion::Type::slide;
  else if (type == "slosh") m.type = sim::PayloadMotion::Type::slosh;
  else if (type != "none") n.fail("type", "expected none, slide or slosh, got '" + type + "'");
  m.fraction = n.get_double_in("fraction", 1e-6, 1.0, m.fraction);
  m.range_m = n.get_double_in("range", 1e-6, 0.3, m.range_m);
  const bool slosh = m.type == sim::PayloadMotion::Type::slosh;
  if (slosh) {
    m.frequency_hz = n.get_double_in("frequency", 0.2, 20.0, m.frequency_hz);
    m.damping_ratio = n.get_double_in("damping_ratio", 0.0, 2.0, m.damping_ratio);
  } else {
    m.friction = n.get_double_in("friction", 0.0, 1.0, m.friction);
  }
  for (const char* key : {"frequency", "damping_ratio", "friction"})
    if (n.has(key) && (std::string(key) == "friction") == slosh)
      n.fail(key, "expected no '" + std::string(key) + "' for motion type " + type);
  n.finish();
  return m;
}

}  // namespace pinnpc::experiments
