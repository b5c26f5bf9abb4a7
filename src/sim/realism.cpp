// The gap to a real robot in the simulator (docs/robustness.md): the model mismatch (the
// simulated robot edited after the description was taken), the motors (lag, speed limit,
// friction, strength), the control path's delays and the ground's friction.
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/simulator_impl.hpp"

namespace pinnpc::sim {

namespace {

void check_in(double v, double lo, double hi, const std::string& field, const char* unit = "") {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw InputError("", field,
                     "expected a value in [" + format_value(lo) + ", " + format_value(hi) + "]" + unit + ", got " +
                         format_value(v));
}

}  // namespace

bool ModelMismatch::any() const {
  bool legs = false;
  for (const double v : leg_length_m) legs = legs || v != 0.0;
  return torso_mass != 0.0 || leg_mass != 0.0 || inertia != 0.0 || !com_shift_B.isZero(0.0) || legs ||
         !motor_strength.isZero(0.0);
}

void ModelMismatch::validate() const {
  check_in(torso_mass, -0.5, 1.0, "mismatch.torso_mass");
  check_in(leg_mass, -0.5, 1.0, "mismatch.leg_mass");
  check_in(inertia, -0.5, 1.0, "mismatch.inertia");
  for (int i = 0; i < 3; ++i) check_in(com_shift_B(i), -0.1, 0.1, "mismatch.com_shift", " m");
  for (const double v : leg_length_m) check_in(v, -0.05, 0.05, "mismatch.leg_length", " m");
  for (int k = 0; k < kNumJoints; ++k) check_in(motor_strength(k), -0.5, 0.5, "mismatch.motor_strength");
}

bool ActuatorSpec::any() const {
  return lag_s != 0.0 || no_load_speed_hinge != 0.0 || no_load_speed_slide != 0.0 || friction != 0.0 ||
         damping_scale != 0.0 || command_delay_ticks != 0 || measurement_delay_ticks != 0;
}

void ActuatorSpec::validate() const {
  check_in(lag_s, 0.0, 0.1, "actuators.lag", " s");
  if (no_load_speed_hinge != 0.0) check_in(no_load_speed_hinge, 0.1, 1000.0, "actuators.no_load_speed_hinge", " rad/s");
  if (no_load_speed_slide != 0.0) check_in(no_load_speed_slide, 0.1, 1000.0, "actuators.no_load_speed_slide", " m/s");
  check_in(friction, 0.0, 0.2, "actuators.friction");
  check_in(damping_scale, -1.0, 10.0, "actuators.damping_scale");
  check_in(command_delay_ticks, 0, 50, "actuators.command_delay");
  check_in(measurement_delay_ticks, 0, 50, "actuators.measurement_delay");
}

double Simulator::Impl::keyframe_clearance() {
  const mjtNum* key = m->key_qpos + static_cast<std::size_t>(key_stand) * m->nq;
  mju_copy(d->qpos, key, m->nq);
  mju_zero(d->qvel, m->nv);
  mj_forward(m, d);
  double lowest = std::numeric_limits<double>::infinity();
  for (int l = 0; l < kNumLegs; ++l)
    lowest = std::min(lowest, d->geom_xpos[3 * foot_geom[l] + 2] - m->geom_size[3 * foot_geom[l]]);
  return lowest;
}

// The simulated model edited by the mismatch; the nominal one kept for the measurement.
void Simulator::Impl::apply_mismatch() {
  const ModelMismatch& x = settings.mismatch;
  m_nom = mj_copyModel(nullptr, m);
  d_nom = mj_makeData(m_nom);
  if (!m_nom || !d_nom) fail("MuJoCo could not copy the model for the mismatch");
  m->body_mass[torso_body] *= 1.0 + x.torso_mass;
  for (int i = 0; i < 3; ++i) m->body_ipos[3 * torso_body + i] += x.com_shift_B(i);
  m->body_sameframe[torso_body] = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    for (const int b : leg_bodies[l]) m->body_mass[b] *= 1.0 + x.leg_mass;
    mjtNum* p = m->geom_pos + 3 * foot_geom[l];
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    if (len > 0.0)
      for (int i = 0; i < 3; ++i) p[i] *= (len + x.leg_length_m[static_cast<std::size_t>(l)]) / len;
    else
      p[2] -= x.leg_length_m[static_cast<std::size_t>(l)];  // a foot at the shank's origin: lengthen downwards
  }
  for (int b = 1; b < m->nbody; ++b) {
    if (is_payload_body(b)) continue;
    for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] *= 1.0 + x.inertia;
  }
  for (int k = 0; k < kNumJoints; ++k) m->actuator_gear[6 * act_id[k]] = gear_nom(k) * (1.0 + x.motor_strength(k));
}

void Simulator::Impl::apply_realism() {
  settings.mismatch.validate();
  settings.actuators.validate();
  for (int k = 0; k < kNumJoints; ++k) gear_nom(k) = m->actuator_gear[6 * act_id[k]];
  if (settings.mismatch.any()) apply_mismatch();
  const ActuatorSpec& a = settings.actuators;
  for (int k = 0; k < kNumJoints; ++k) {
    m->dof_frictionloss[dof_adr[k]] += a.friction * effort_limit(k);
    m->dof_damping[dof_adr[k]] *= 1.0 + a.damping_scale;
  }
  if (settings.ground_friction > 0.0) {
    m->geom_friction[3 * floor_geom] = settings.ground_friction;
    for (int l = 0; l < kNumLegs; ++l) m->geom_friction[3 * foot_geom[l]] = settings.ground_friction;
  }
  mj_setConst(m, d);
  // The standing pose on the simulated robot's feet (its legs may be longer than described).
  const double lowest = keyframe_clearance();
  keyframe_shift = std::abs(lowest) > kKeyframeClearanceTolerance ? -lowest : 0.0;
  lag_alpha = a.lag_s > 0.0 ? 1.0 - std::exp(-m->opt.timestep / a.lag_s) : 1.0;  // exact first-order step
  motors_on = a.any();
  command_ring.assign(static_cast<std::size_t>(a.command_delay_ticks) + 1, Vec12::Zero());
  meas_ring.assign(static_cast<std::size_t>(a.measurement_delay_ticks) + 1, RobotMeasurement{});
}

void Simulator::Impl::reset_motors() noexcept {
  motor_primed = false;
  command_head = 0;
  u_motor.setZero();
  meas_ticks = -1;
  meas_head = 0;
  meas_ring_time = -1.0;
}

// The effort the motor of joint k delivers (before its strength) for the command u (already
// clipped to its limit) at this tick: the command `command_delay_ticks` ago (the ring holds
// them; after a reset the first command fills it), through the first-order lag, within the
// speed-dependent limit.
double Simulator::Impl::motor_effort(int k, double u) noexcept {
  const ActuatorSpec& a = settings.actuators;
  if (!command_ring.empty() && a.command_delay_ticks > 0) {
    const std::size_t n = command_ring.size();
    command_ring[command_head](k) = u;                         // the newest
    u = command_ring[(command_head + 1) % n](k);               // n − 1 ticks old
  }
  if (a.lag_s > 0.0) {
    u_motor(k) += lag_alpha * (u - u_motor(k));
    u = u_motor(k);
  }
  const double w0 = m->jnt_type[jnt_id[k]] == mjJNT_SLIDE ? a.no_load_speed_slide : a.no_load_speed_hinge;
  if (w0 > 0.0) {
    const double qd = d->qvel[dof_adr[k]];
    const double along = u >= 0.0 ? qd : -qd;  // the speed in the effort's direction
    const double limit = effort_limit(k) * std::clamp(1.0 - along / w0, 0.0, 1.0);
    u = std::clamp(u, -limit, limit);
  }
  return u;
}

// The measurement `measurement_delay_ticks` old, with the current time and truth (for the
// metrics and the fall check). One entry per tick: a measurement recomputed at the same time
// replaces the newest.
const RobotMeasurement& Simulator::Impl::delayed(const RobotMeasurement& now) noexcept {
  const std::size_t n = meas_ring.size();
  if (meas_ticks < 0) {
    for (RobotMeasurement& e : meas_ring) e = now;  // before the first tick: the robot as it starts
    meas_ticks = 0;
    meas_head = 0;
  } else if (now.t > meas_ring_time + 0.5 * m->opt.timestep) {
    meas_head = (meas_head + 1) % n;
    ++meas_ticks;
  }
  meas_ring[meas_head] = now;
  meas_ring_time = now.t;
  meas_out = meas_ring[(meas_head + 1) % n];  // n − 1 ticks old
  meas_out.t = now.t;
  meas_out.p_WB = now.p_WB;
  meas_out.quat_WB = now.quat_WB;
  meas_out.v_WB = now.v_WB;
  meas_out.omega_W = now.omega_W;
  meas_out.omega_B = now.omega_B;
  meas_out.F_contact_W = now.F_contact_W;
  return meas_out;
}

}  // namespace pinnpc::sim
