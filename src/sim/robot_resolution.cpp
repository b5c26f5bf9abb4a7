#include "sim/simulator_impl.hpp"

#include <string>

namespace pinnpc::sim {

// Leg l's joints, motors, bodies and foot by the map's names, checked against the conventions.
void Simulator::Impl::resolve_leg(int l) {
  const RobotMap& n = map;
  const LegNames& L = n.legs[l];
  const std::string leg = kLegNames[l];
  foot_geom[l] = id(mjOBJ_GEOM, L.foot, "foot geom of leg " + leg);
  for (int j = 0; j < kJointsPerLeg; ++j) {
    const int k = l * kJointsPerLeg + j;
    const std::string& jn = L.joints[j];
    jnt_id[k] = id(mjOBJ_JOINT, jn, std::string(kLegJointNames[j]) + " joint of leg " + leg);
    const int type = m->jnt_type[jnt_id[k]];
    if (j < 2 && type != mjJNT_HINGE) fail("expected joint '" + jn + "' (" + kLegJointNames[j] + ") to be a hinge");
    if (j == 2 && type != mjJNT_HINGE && type != mjJNT_SLIDE)
      fail("expected joint '" + jn + "' (KFE) to be a hinge or a slide");
    if (!m->jnt_limited[jnt_id[k]]) fail("expected joint '" + jn + "' to have a range");
    qpos_adr[k] = m->jnt_qposadr[jnt_id[k]];
    dof_adr[k] = m->jnt_dofadr[jnt_id[k]];
    act_id[k] = -1;
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == jnt_id[k]) {
        if (act_id[k] >= 0) fail("expected one actuator on joint '" + jn + "', got several");
        act_id[k] = a;
      }
    if (act_id[k] < 0) fail("expected an actuator on joint '" + jn + "', not found");
    if (!m->actuator_ctrllimited[act_id[k]] || m->actuator_gaintype[act_id[k]] != mjGAIN_FIXED ||
        m->actuator_biastype[act_id[k]] != mjBIAS_NONE)
      fail("expected the actuator on joint '" + jn + "' to be a ctrl-limited motor");
    const double* cr = m->actuator_ctrlrange + 2 * act_id[k];
    effort_limit(k) = std::min(-cr[0], cr[1]) * std::abs(m->actuator_gear[6 * act_id[k]]);
    if (!(effort_limit(k) > 0.0))
      fail("expected the motor on joint '" + jn + "' to give efforts of both signs (gear ≠ 0, ctrlrange around 0), got gear " +
           format_value(m->actuator_gear[6 * act_id[k]]) + ", ctrlrange [" + format_value(cr[0]) + ", " + format_value(cr[1]) + "]");
  }
  // The chain torso → HAA's body → HFE's body → KFE's body → the foot's body, each a
  // descendant of the one before (a leg's bodies: the subtree of its HAA body).
  const int hip = m->jnt_bodyid[jnt_id[l * kJointsPerLeg]];
  const int thigh = m->jnt_bodyid[jnt_id[l * kJointsPerLeg + 1]];
  const int shank = m->jnt_bodyid[jnt_id[l * kJointsPerLeg + 2]];
  auto below = [&](int b, int ancestor) {
    for (int p = m->body_parentid[b]; p > 0; p = m->body_parentid[p])
      if (p == ancestor) return true;
    return false;
  };
  if (m->body_parentid[hip] != torso_body)
    fail("expected joint '" + L.joints[0] + "' (HAA of leg " + leg + ") on a child body of the torso '" + n.torso + "'");
  if (!below(thigh, hip) || !below(shank, thigh))
    fail("expected leg " + leg + "'s joints HAA, HFE, KFE in that order down one chain of bodies");
  const int foot_body = m->geom_bodyid[foot_geom[l]];
  if (m->geom_type[foot_geom[l]] != mjGEOM_SPHERE || (foot_body != shank && !below(foot_body, shank)))
    fail("expected geom '" + L.foot + "' (foot of leg " + leg + ") to be a sphere on the body of joint '" +
         L.joints[2] + "' or below it");
  shank_body[l] = foot_body;
  leg_bodies[l].clear();
  for (int b = 1; b < m->nbody; ++b)
    if (b == hip || below(b, hip)) leg_bodies[l].push_back(b);
}


// The conventions the controllers rely on beyond the names (docs/robots.md): each leg its own
// joints and foot, its hip on its side of the torso (LF left front: x > 0, y > 0 in the torso
// frame); the payload body at the torso origin with the torso's axes and no mass of its own
// (the simulator sets it: the identification's truth is about the torso origin); the floor a
// plane at the world origin (a box or a raised floor is not the ground the controllers assume).
void Simulator::Impl::check_conventions() {
  const RobotMap& n = map;
  for (int a = 0; a < kNumJoints; ++a)
    for (int b = 0; b < a; ++b)
      if (jnt_id[a] == jnt_id[b])
        fail("expected each joint in one leg, got '" + n.legs[a / kJointsPerLeg].joints[a % kJointsPerLeg] +
             "' in legs " + kLegNames[b / kJointsPerLeg] + " and " + kLegNames[a / kJointsPerLeg]);
  for (int l = 0; l < kNumLegs; ++l) {
    for (int k = 0; k < l; ++k)
      if (foot_geom[k] == foot_geom[l])
        fail("expected each foot in one leg, got '" + n.legs[l].foot + "' in legs " + kLegNames[k] + " and " + kLegNames[l]);
    const int hip = m->jnt_bodyid[jnt_id[l * kJointsPerLeg]];
    const double x = m->body_pos[3 * hip], y = m->body_pos[3 * hip + 1];
    const bool front = l < 2, left = l % 2 == 0;
    if ((x > 0.0) != front || (y > 0.0) != left || y == 0.0)
      fail("expected leg " + std::string(kLegNames[l]) + "'s hip at the torso's " + (front ? "front" : "hind") + " " +
           (left ? "left" : "right") + " (x " + (front ? ">" : "<") + " 0, y " + (left ? ">" : "<") +
           " 0, torso frame), got x = " + format_value(x) + ", y = " + format_value(y) + " m (body of joint '" + n.legs[l].joints[0] + "')");
  }
  const double* pp = m->body_pos + 3 * payload_body;
  const double* pq = m->body_quat + 4 * payload_body;
  if (pp[0] != 0.0 || pp[1] != 0.0 || pp[2] != 0.0 || pq[0] != 1.0)
    fail("expected body '" + n.payload + "' at the torso origin with the torso's axes (pos 0 0 0, no rotation), got pos " +
         format_value(pp[0]) + " " + format_value(pp[1]) + " " + format_value(pp[2]));
  if (m->body_mass[payload_body] != 0.0 || m->body_geomnum[payload_body] != 0)
    fail("expected body '" + n.payload + "' without mass or geoms (the simulator sets the payload), got mass " +
         format_value(m->body_mass[payload_body]) + " kg and " + std::to_string(m->body_geomnum[payload_body]) + " geoms");
  if (terrain->spec().flat()) {
    const double* fp = m->geom_pos + 3 * floor_geom;
    const double* fq = m->geom_quat + 4 * floor_geom;
    if (m->geom_type[floor_geom] != mjGEOM_PLANE || m->geom_bodyid[floor_geom] != 0 || fp[0] != 0.0 || fp[1] != 0.0 ||
        fp[2] != 0.0 || fq[0] != 1.0)
      throw InputError(path, map.floor,
                       "expected the floor geom to be a plane of the world body at the origin (no pos or orientation), "
                       "got " + std::string(m->geom_type[floor_geom] == mjGEOM_PLANE ? "a plane" : "another type") +
                           " at z = " + format_value(fp[2]) + " m");
  }
}


// The IMU site (on the torso, at its origin, its axes) and its three sensors.
void Simulator::Impl::resolve_imu() {
  const RobotMap& n = map;
  const int imu = id(mjOBJ_SITE, n.imu, "IMU site");
  if (m->site_bodyid[imu] != torso_body) fail("expected the IMU site '" + n.imu + "' on the torso '" + n.torso + "'");
  for (int i = 0; i < m->nsensor; ++i) {
    const int type = m->sensor_type[i];
    const bool on_site = m->sensor_objid[i] == imu && m->sensor_objtype[i] == mjOBJ_SITE;
    if (!on_site) continue;
    if (type == mjSENS_FRAMEQUAT && sens_quat < 0) sens_quat = m->sensor_adr[i];
    if (type == mjSENS_GYRO && sens_gyro < 0) sens_gyro = m->sensor_adr[i];
    if (type == mjSENS_ACCELEROMETER && sens_acc < 0) sens_acc = m->sensor_adr[i];
  }
  if (sens_quat < 0 || sens_gyro < 0 || sens_acc < 0)
    fail("expected a framequat, a gyro and an accelerometer sensor on the IMU site '" + n.imu + "', missing " +
         std::string(sens_quat < 0 ? "framequat" : sens_gyro < 0 ? "gyro" : "accelerometer"));
  if (m->site_pos[3 * imu] != 0.0 || m->site_pos[3 * imu + 1] != 0.0 || m->site_pos[3 * imu + 2] != 0.0 ||
      m->site_quat[4 * imu] != 1.0)
    fail("expected the IMU site '" + n.imu + "' at the torso origin with the torso's axes (pos 0 0 0, no rotation)");
}

}  // namespace pinnpc::sim
