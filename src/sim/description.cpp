#include "sim/simulator_impl.hpp"

#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <mutex>
#include <set>
#include <sstream>

namespace pinnpc::sim {

// Nominal parameters at the standing pose, payload excluded (its mass is 0 after load).
void Simulator::Impl::describe() {
  const mjtNum* key = m->key_qpos + static_cast<std::size_t>(key_stand) * m->nq;
  const double lowest = keyframe_clearance();  // d evaluated at the keyframe
  desc = RobotDescription{};
  desc.model_file = path;
  const Vec3 p_WB(d->xpos + 3 * torso_body);
  const Mat3 R_WB = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * torso_body);
  double mass = 0.0;
  Vec3 mc = Vec3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    if (is_payload_body(b)) continue;
    mass += m->body_mass[b];
    mc += m->body_mass[b] * Vec3(d->xipos + 3 * b);
  }
  const Vec3 com_W = mc / mass;
  Mat3 I_W = Mat3::Zero();
  for (int b = 1; b < m->nbody; ++b) {
    if (is_payload_body(b)) continue;
    const Mat3 R = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->ximat + 9 * b);
    const Vec3 r = Vec3(d->xipos + 3 * b) - com_W;
    I_W += R * Vec3(m->body_inertia + 3 * b).asDiagonal() * R.transpose() +
           m->body_mass[b] * (r.squaredNorm() * Mat3::Identity() - r * r.transpose());
  }
  desc.mass_total = mass;
  desc.mass_torso = m->body_mass[torso_body];
  desc.inertia_B = R_WB.transpose() * I_W * R_WB;
  desc.com_B = R_WB.transpose() * (com_W - p_WB);
  for (int l = 0; l < kNumLegs; ++l) {
    desc.mass_leg[l] = 0.0;
    for (const int b : leg_bodies[l]) desc.mass_leg[l] += m->body_mass[b];
    desc.hip_B[l] = R_WB.transpose() * (Vec3(d->xanchor + 3 * jnt_id[l * kJointsPerLeg]) - p_WB);
    desc.foot_B[l] = R_WB.transpose() * (Vec3(d->geom_xpos + 3 * foot_geom[l]) - p_WB);
  }
  // The keyframe's lowest foot against the floor plane z = 0 (the base level at the keyframe's height).
  desc.keyframe_foot_clearance = lowest;
  desc.keyframe_height_shift = std::abs(lowest) > kKeyframeClearanceTolerance ? -lowest : 0.0;
  if (desc.keyframe_height_shift != 0.0) report_keyframe_shift(lowest, key[2]);
  desc.stand_height = key[2] + desc.keyframe_height_shift;
  desc.foot_radius = m->geom_size[3 * foot_geom[0]];
  for (int k = 0; k < kNumJoints; ++k) {
    desc.q_stand(k) = key[qpos_adr[k]];
    desc.q_min(k) = m->jnt_range[2 * jnt_id[k]];
    desc.q_max(k) = m->jnt_range[2 * jnt_id[k] + 1];
  }
  desc.effort_limit = effort_limit;
  desc.friction = std::max(m->geom_friction[3 * foot_geom[0]], m->geom_friction[3 * floor_geom]);
  desc.knee = knee;
  desc.payload_mass_max = map.payload_mass_max.value_or(kDefaultPayloadRatio * mass);
  desc.map_file = map.file;
  desc.payload_box = map.payload_box.value_or(default_payload_box_size());
  desc.tuned_gains = map.tuned_gains;
  desc.pinn_model = map.pinn;
  desc.estimator = map.estimator;
}


// One line on stderr per model file and process: the keyframe was off and is corrected.
void Simulator::Impl::report_keyframe_shift(double clearance, double key_height) const {
  static std::mutex mutex;
  static std::set<std::string> reported;
  const std::lock_guard<std::mutex> lock(mutex);
  if (!reported.insert(path).second) return;
  std::ostringstream line;
  line << std::fixed << std::setprecision(1) << "pinnpc: " << path << ": keyframe '" << map.keyframe
       << "' puts the lowest foot " << std::abs(clearance) * 1e3 << " mm " << (clearance < 0.0 ? "below" : "above")
       << " the floor; standing the robot on its feet: base height " << std::setprecision(4) << key_height << " → "
       << key_height - clearance << " m\n";
  std::cerr << line.str();
}

}  // namespace pinnpc::sim
