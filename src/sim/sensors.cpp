#include "sim/simulator_impl.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace pinnpc::sim {

void SensorNoise::validate() const {
  const std::array<std::pair<const char*, double>, 5> sigmas = {{{"joint_torque", joint_torque},
                                                                {"joint_velocity", joint_velocity},
                                                                {"imu_gyro", imu_gyro},
                                                                {"imu_acc", imu_acc},
                                                                {"imu_orientation", imu_orientation}}};
  for (const auto& [field, v] : sigmas)
    if (!std::isfinite(v) || v < 0.0)
      throw InputError("", std::string("noise.") + field, "expected a finite standard deviation ≥ 0, got " + format_value(v));
}

void Simulator::Impl::reseed() noexcept {
  rng.seed(noise.seed);
  normal.reset();
}


void Simulator::Impl::fill_measurement() noexcept {
  RobotMeasurement& r = meas;
  const mjtNum* s = d->sensordata;
  r.t = d->time;
  for (int k = 0; k < kNumJoints; ++k) {
    r.q(k) = d->qpos[qpos_adr[k]];
    r.qd(k) = d->qvel[dof_adr[k]];
    r.tau(k) = d->actuator_force[act_id[k]] * m->actuator_gear[6 * act_id[k]];
  }
  r.imu_quat = Quat(s[sens_quat], s[sens_quat + 1], s[sens_quat + 2], s[sens_quat + 3]).normalized();
  r.imu_gyro = Vec3(s + sens_gyro);
  r.imu_acc = Vec3(s + sens_acc);
  r.p_WB = Vec3(d->qpos);
  r.quat_WB = Quat(d->qpos[3], d->qpos[4], d->qpos[5], d->qpos[6]).normalized();
  r.v_WB = Vec3(d->qvel);
  r.omega_B = Vec3(d->qvel + 3);
  r.omega_W = r.quat_WB * r.omega_B;
  const int nv = m->nv;
  for (int l = 0; l < kNumLegs; ++l) {
    const mjtNum* p = d->geom_xpos + 3 * foot_geom[l];
    r.p_WF[l] = Vec3(p);
    mj_jac(m, d, jacp.data(), nullptr, p, shank_body[l]);
    for (int row = 0; row < 3; ++row) {
      const mjtNum* jr = jacp.data() + static_cast<std::size_t>(row) * nv;
      double v = 0.0;
      for (int c = 0; c < nv; ++c) v += jr[c] * d->qvel[c];
      r.v_WF[l](row) = v;
      for (int j = 0; j < kJointsPerLeg; ++j) r.J_F[l](row, j) = jr[dof_adr[l * kJointsPerLeg + j]];
    }
    r.contact[l] = false;
    r.F_contact_W[l] = F_contact_W[l];
  }
  // Model terms: the legs' gravity efforts from the link CoM Jacobians, the robot's CoM.
  const Vec3 g_W(m->opt.gravity);
  r.tau_gravity.setZero();
  Vec3 mc = Vec3::Zero();
  double mass = 0.0;
  for (int b = 1; b < m->nbody; ++b) {
    if (b == payload_body) continue;
    mass += m->body_mass[b];
    mc += m->body_mass[b] * Vec3(d->xipos + 3 * b);
  }
  for (int l = 0; l < kNumLegs; ++l) {
    for (const int b : leg_bodies[l]) {
      mj_jacBodyCom(m, d, jacp.data(), nullptr, b);
      for (int j = 0; j < kJointsPerLeg; ++j) {
        const int k = l * kJointsPerLeg + j;
        const int c = dof_adr[k];
        double gj = 0.0;
        for (int row = 0; row < 3; ++row) gj += jacp[static_cast<std::size_t>(row) * nv + c] * g_W(row);
        r.tau_gravity(k) -= m->body_mass[b] * gj;
      }
    }
  }
  const Mat3 R_WB = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * torso_body);
  const Vec3 p_torso(d->xpos + 3 * torso_body);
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
  if (!s.meas_current) {
    s.fill_measurement();
    s.apply_noise();
    s.meas_current = true;
  }
  return s.meas;
}

}  // namespace pinnpc::sim
