#include "sim/simulator_impl.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace pinnpc::sim {

void SensorNoise::validate() const {
  const std::array<std::pair<const char*, double>, 9> sigmas = {{{"joint_torque", joint_torque},
                                                                {"joint_velocity", joint_velocity},
                                                                {"imu_gyro", imu_gyro},
                                                                {"imu_acc", imu_acc},
                                                                {"imu_orientation", imu_orientation},
                                                                {"imu_gyro_bias", imu_gyro_bias},
                                                                {"imu_acc_bias", imu_acc_bias},
                                                                {"imu_gyro_bias_walk", imu_gyro_bias_walk},
                                                                {"imu_acc_bias_walk", imu_acc_bias_walk}}};
  for (const auto& [field, v] : sigmas)
    if (!std::isfinite(v) || v < 0.0)
      throw InputError("", std::string("noise.") + field, "expected a finite standard deviation ≥ 0, got " + format_value(v));
}

// Re-arms the generator; then the IMU's constant biases are drawn (only for a σ > 0, so that a
// noise without biases draws the sequence it always did).
void Simulator::Impl::reseed() noexcept {
  rng.seed(noise.seed);
  normal.reset();
  gyro_bias.setZero();
  acc_bias.setZero();
  yaw_drift = 0.0;
  noise_time = -1.0;
  if (noise.imu_gyro_bias > 0.0)
    for (int a = 0; a < 3; ++a) gyro_bias(a) = noise.imu_gyro_bias * normal(rng);
  if (noise.imu_acc_bias > 0.0)
    for (int a = 0; a < 3; ++a) acc_bias(a) = noise.imu_acc_bias * normal(rng);
}


// The measurement of the state in d. Sensors and truth come from the simulated model; the
// kinematics and model terms from the nominal one (m_nom, when there is a mismatch), evaluated
// at the same joints and base: what a robot computes from its URDF.
void Simulator::Impl::fill_measurement() noexcept {
  RobotMeasurement& r = meas;
  const mjtNum* s = d->sensordata;
  r.t = d->time;
  for (int k = 0; k < kNumJoints; ++k) {
    r.q(k) = d->qpos[qpos_adr[k]];
    r.qd(k) = d->qvel[dof_adr[k]];
    r.tau(k) = d->actuator_force[act_id[k]] * gear_nom(k);
  }
  r.imu_quat = Quat(s[sens_quat], s[sens_quat + 1], s[sens_quat + 2], s[sens_quat + 3]).normalized();
  r.imu_gyro = Vec3(s + sens_gyro);
  r.imu_acc = Vec3(s + sens_acc);
  r.p_WB = Vec3(d->qpos);
  r.quat_WB = Quat(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
  r.v_WB = Vec3(d->qvel);
  r.omega_B = Vec3(d->qvel + 3);
  r.omega_W = r.quat_WB * r.omega_B;
  const mjModel* mk = m;
  mjData* dk = d;
  if (m_nom) {
    mju_copy(d_nom->qpos, d->qpos, m->nq);
    mju_copy(d_nom->qvel, d->qvel, m->nv);
    mj_kinematics(m_nom, d_nom);
    mj_comPos(m_nom, d_nom);
    mk = m_nom;
    dk = d_nom;
  }
  const int nv = mk->nv;
  for (int l = 0; l < kNumLegs; ++l) {
    const mjtNum* p = dk->geom_xpos + 3 * foot_geom[l];
    r.p_WF[l] = Vec3(p);
    mj_jac(mk, dk, jacp.data(), nullptr, p, shank_body[l]);
    for (int row = 0; row < 3; ++row) {
      const mjtNum* jr = jacp.data() + static_cast<std::size_t>(row) * nv;
      double v = 0.0;
      for (int c = 0; c < nv; ++c) v += jr[c] * dk->qvel[c];
      r.v_WF[l](row) = v;
      for (int j = 0; j < kJointsPerLeg; ++j) r.J_F[l](row, j) = jr[dof_adr[l * kJointsPerLeg + j]];
    }
    r.contact[l] = false;
    r.F_contact_W[l] = F_contact_W[l];
  }
  // Model terms: the legs' gravity efforts from the link CoM Jacobians, the robot's CoM.
  const Vec3 g_W(mk->opt.gravity);
  r.tau_gravity.setZero();
  Vec3 mc = Vec3::Zero();
  double mass = 0.0;
  for (int b = 1; b < mk->nbody; ++b) {
    if (is_payload_body(b)) continue;
    mass += mk->body_mass[b];
    mc += mk->body_mass[b] * Vec3(dk->xipos + 3 * b);
  }
  for (int l = 0; l < kNumLegs; ++l) {
    for (const int b : leg_bodies[l]) {
      mj_jacBodyCom(mk, dk, jacp.data(), nullptr, b);
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int k = l * kJointsPerLeg + j;
        const int c = dof_adr[k];
        double gj = 0.0;
        for (int row = 0; row < 3; ++row) gj += jacp[static_cast<std::size_t>(row) * nv + c] * g_W(row);
        r.tau_gravity(k) -= mk->body_mass[b] * gj;
      }
    }
  }
  const Mat3 R_WB = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(dk->xmat + 9 * torso_body);
  const Vec3 p_torso(dk->xpos + 3 * torso_body);
  r.com_robot_B = R_WB.transpose() * (mc / mass - p_torso);
  // Leg kinematics in the torso frame: functions of q alone (the torso pose cancels).
  for (int l = 0; l < kNumLegs; ++l) {
    r.r_BF_B[l] = R_WB.transpose() * (r.p_WF[l] - p_torso);
    r.J_BF_B[l] = R_WB.transpose() * r.J_F[l];
  }
  for (int i = 0; i < d->ncon; ++i) {
    bool foot_first = false;
    const int l = foot_of_contact(d->contact[i], foot_first);
    if (l >= 0) r.contact[l] = true;
  }
}


// Adds the sensor noise to the sensor channels of meas.
void Simulator::Impl::apply_noise() noexcept {
  RobotMeasurement& r = meas;
  if (noise.joint_torque > 0.0)
    for (int k = 0; k < kNumJoints; ++k) r.tau(k) *= 1.0 + noise.joint_torque * normal(rng);
  if (noise.joint_velocity > 0.0)
    for (int k = 0; k < kNumJoints; ++k) r.qd(k) += noise.joint_velocity * normal(rng);
  if (noise.imu_gyro > 0.0)
    for (int a = 0; a < 3; ++a) r.imu_gyro(a) += noise.imu_gyro * normal(rng);
  if (noise.imu_acc > 0.0)
    for (int a = 0; a < 3; ++a) r.imu_acc(a) += noise.imu_acc * normal(rng);
  if (noise.imu_orientation > 0.0) {
    Vec3 dtheta;
    for (int a = 0; a < 3; ++a) dtheta(a) = noise.imu_orientation * normal(rng);
    const double angle = dtheta.norm();
    if (angle > 0.0) r.imu_quat = (r.imu_quat * Quat(Eigen::AngleAxisd(angle, dtheta / angle))).normalized();
  }
  apply_imu_bias();
}

// The IMU's biases: walked once per tick (a measurement recomputed at the same time, after a
// payload edit, does not walk them again), added to the rates and specific force; the attitude's
// yaw error integrates the gyro's z bias.
void Simulator::Impl::apply_imu_bias() noexcept {
  const SensorNoise& n = noise;
  if (n.imu_gyro_bias == 0.0 && n.imu_acc_bias == 0.0 && n.imu_gyro_bias_walk == 0.0 && n.imu_acc_bias_walk == 0.0)
    return;
  const double dt = m->opt.timestep;
  if (d->time > noise_time + 0.5 * dt) {
    if (noise_time >= 0.0) {
      const double s = std::sqrt(dt);
      if (n.imu_gyro_bias_walk > 0.0)
        for (int a = 0; a < 3; ++a) gyro_bias(a) += n.imu_gyro_bias_walk * s * normal(rng);
      if (n.imu_acc_bias_walk > 0.0)
        for (int a = 0; a < 3; ++a) acc_bias(a) += n.imu_acc_bias_walk * s * normal(rng);
      yaw_drift += gyro_bias.z() * dt;
    }
    noise_time = d->time;
  }
  RobotMeasurement& r = meas;
  r.imu_gyro += gyro_bias;
  r.imu_acc += acc_bias;
  if (yaw_drift != 0.0) r.imu_quat = (Quat(Eigen::AngleAxisd(yaw_drift, Vec3::UnitZ())) * r.imu_quat).normalized();
}


void Simulator::set_sensor_noise(const SensorNoise& noise) {
  noise.validate();
  impl_->noise = noise;
  impl_->reseed();
  impl_->meas_current = false;
}

const SensorNoise& Simulator::sensor_noise() const { return impl_->noise; }

const RobotMeasurement& Simulator::measure() {
  Impl& s = *impl_;
  s.ensure_pv();
  const bool delay = s.settings.actuators.measurement_delay_ticks > 0;
  if (!s.meas_current) {
    s.fill_measurement();
    s.apply_noise();
    if (delay) s.delayed(s.meas);  // once per fresh measurement
    s.meas_current = true;
  }
  return delay ? s.meas_out : s.meas;
}

}  // namespace pinnpc::sim
