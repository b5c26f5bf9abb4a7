#include "sim/simulator_impl.hpp"

#include <cmath>

#include "sim/mujoco_view.hpp"

namespace pinnpc::sim {

void SimSettings::validate() const {
  if (!std::isfinite(timestep) || timestep <= 0.0 || timestep > 0.0025)
    throw InputError("", "sim.timestep", "expected a value in (0, 0.0025] s, got " + format_value(timestep));
  terrain.validate();
  if (ground_friction != 0.0 && (!std::isfinite(ground_friction) || ground_friction < 0.05 || ground_friction > 3.0))
    throw InputError("", "terrain.friction", "expected a friction coefficient in [0.05, 3], got " + format_value(ground_friction));
  mismatch.validate();
  actuators.validate();
  payload_motion.validate();
}

Simulator::Impl::~Impl() {
  if (d_nom) mj_deleteData(d_nom);
  if (m_nom) mj_deleteModel(m_nom);
  if (d) mj_deleteData(d);
  if (m) mj_deleteModel(m);
}

void Simulator::Impl::forward() {
  mj_forward(m, d);
  collect_contact_forces();
  pv_current = true;
  meas_current = false;
}

void Simulator::Impl::reset_standing(double yaw, const Eigen::Vector2d& xy) {
  mj_resetData(m, d);
  const mjtNum* key = m->key_qpos + static_cast<std::size_t>(key_stand) * m->nq;
  mju_copy(d->qpos, key, m->nq);
  d->qpos[0] = xy.x();
  d->qpos[1] = xy.y();
  d->qpos[2] += keyframe_shift;  // 0 unless the keyframe was off the floor (on the simulated robot's legs)
  d->qpos[3] = std::cos(0.5 * yaw);
  d->qpos[4] = 0.0;
  d->qpos[5] = 0.0;
  d->qpos[6] = std::sin(0.5 * yaw);
  next_payload_event = 0;
  reseed();
  reset_motors();
  forward();
}

Simulator::Simulator(const std::string& mjcf_path, const SimSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  settings.validate();
  impl_->path = mjcf_path;
  impl_->settings = settings;
  impl_->terrain.emplace(settings.terrain);
  impl_->load();
  impl_->describe();
  impl_->apply_realism();
  impl_->apply_payload(PayloadSpec{});
  impl_->reset_standing(0.0, Eigen::Vector2d::Zero());
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const RobotDescription& Simulator::description() const { return impl_->desc; }
const SimSettings& Simulator::settings() const { return impl_->settings; }

void Simulator::reset_standing(double yaw, const Eigen::Vector2d& xy) {
  if (!std::isfinite(yaw) || !xy.allFinite())
    throw InputError("", "reset", "expected a finite yaw and position, got non-finite");
  impl_->reset_standing(yaw, xy);
}

void Simulator::step(const Vec12& tau) noexcept {
  Impl& s = *impl_;
  s.ensure_pv();
  Vec12 u;
  for (int k = 0; k < kNumJoints; ++k) {
    u(k) = std::isfinite(tau(k)) ? tau(k) : 0.0;
    if (s.settings.clamp_torques) u(k) = std::clamp(u(k), -s.effort_limit(k), s.effort_limit(k));
  }
  if (s.motors_on) {
    if (!s.motor_primed) {  // the history before the first command: that command
      for (Vec12& c : s.command_ring) c = u;
      s.u_motor = u;
      s.motor_primed = true;
    }
    for (int k = 0; k < kNumJoints; ++k) u(k) = s.motor_effort(k, u(k));
    s.command_head = (s.command_head + 1) % s.command_ring.size();
  }
  // ctrl in the nominal gear's units: a motor-strength mismatch scales the model's gear, so the
  // same command delivers (1 + strength) × the effort (and saturates at that × the limit).
  for (int k = 0; k < kNumJoints; ++k) s.d->ctrl[s.act_id[k]] = u(k) / s.gear_nom(k);
  mjtNum* xf = s.d->xfrc_applied + 6 * s.torso_body;
  mju_zero(xf, 6);
  const double t = s.d->time, h = 0.5 * s.m->opt.timestep;
  for (const PushEvent& e : s.pushes) {
    if (t >= e.time - h && t < e.time + e.duration - h)
      for (int i = 0; i < 3; ++i) xf[i] += e.force_W(i);
  }
  mj_step2(s.m, s.d);
  s.collect_contact_forces();
  s.pv_current = false;
  s.meas_current = false;
}

double Simulator::time() const { return impl_->d->time; }
double Simulator::timestep() const { return impl_->m->opt.timestep; }

double Simulator::total_mass() const {
  double mass = 0.0;
  for (int b = 1; b < impl_->m->nbody; ++b) mass += impl_->m->body_mass[b];
  return mass;
}

Vec3 Simulator::com_W() const { return Vec3(impl_->d->subtree_com + 3 * impl_->torso_body); }

Momentum Simulator::momentum() {
  Impl& s = *impl_;
  s.ensure_pv();
  mj_subtreeVel(s.m, s.d);
  Momentum p;
  p.linear_W = s.m->body_subtreemass[s.torso_body] * Vec3(s.d->subtree_linvel + 3 * s.torso_body);
  p.angular_W = Vec3(s.d->subtree_angmom + 3 * s.torso_body);
  return p;
}





bool Simulator::diverged() const {
  const mjData* d = impl_->d;
  return d->warning[mjWARN_BADQPOS].number > 0 || d->warning[mjWARN_BADQVEL].number > 0 ||
         d->warning[mjWARN_BADQACC].number > 0;
}

VecX Simulator::qpos() const { return Eigen::Map<const VecX>(impl_->d->qpos, impl_->m->nq); }
VecX Simulator::qvel() const { return Eigen::Map<const VecX>(impl_->d->qvel, impl_->m->nv); }

void Simulator::set_state(const VecX& qpos, const VecX& qvel) {
  Impl& s = *impl_;
  if (qpos.size() != s.m->nq || !qpos.allFinite())
    throw InputError("", "qpos", "expected " + std::to_string(s.m->nq) + " finite values, got " +
                                     std::to_string(qpos.size()));
  if (qvel.size() != s.m->nv || !qvel.allFinite())
    throw InputError("", "qvel", "expected " + std::to_string(s.m->nv) + " finite values, got " +
                                     std::to_string(qvel.size()));
  mju_copy(s.d->qpos, qpos.data(), s.m->nq);
  mju_copy(s.d->qvel, qvel.data(), s.m->nv);
  s.forward();
}

MujocoView mujoco_view(const Simulator& sim) {
  const Simulator::Impl& s = *sim.impl_;
  return {s.m, s.d, s.torso_body, s.torso_geom, s.floor_geom, s.payload_body};
}

}  // namespace pinnpc::sim
