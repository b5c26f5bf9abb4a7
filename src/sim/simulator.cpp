#include "sim/simulator.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <mutex>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <string_view>

#include "common/error.hpp"
#include "sim/mujoco_view.hpp"
#include "sim/robot_map.hpp"

namespace pinnpc::sim {

namespace {


std::string fmt(double v) { return format_value(v); }

// MuJoCo's default warning handler appends to MUJOCO_LOG.TXT in the working directory; the
// simulator reports the conditions that matter through diverged() instead.
void silent_warning(const char*) {}

void install_warning_handler() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = silent_warning; });
}

constexpr const char* kTerrainHfield = "pinnpc_terrain";
constexpr double kTerrainBase = 0.1;  // m, thickness of the height field's solid base below its lowest point

// The model text with its `floor` plane replaced by the terrain's height field (a geom of the
// same name and attributes but type, size and pos) and the hfield asset declared before
// <worldbody>. Throws InputError(path, "", …) for a model whose floor is not such a plane.
std::string terrain_model_text(const std::string& path, const std::string& floor, const Terrain& terrain) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  std::string text = buf.str();
  auto fail = [&](const std::string& what) { throw InputError(path, floor, what); };
  std::smatch match;
  std::string quoted;
  for (const char c : floor) {
    if (std::string_view(".[]{}()*+?^$|\\").find(c) != std::string_view::npos) quoted.push_back('\\');
    quoted.push_back(c);
  }
  if (!std::regex_search(text, match, std::regex(R"(<geom\b[^>]*\bname\s*=\s*")" + quoted + R"("[^>]*/>)")))
    fail("expected a self-closing <geom name=\"" + floor + "\" type=\"plane\" .../> to replace with the terrain, not found");
  std::string tag = match.str();
  const std::regex type_re(R"(\btype\s*=\s*"plane")"), size_re(R"(\s+size\s*=\s*"[^"]*")"),
      pos_re(R"(\s(pos|quat|euler|axisangle|xyaxes|zaxis)\s*=)");
  if (!std::regex_search(tag, type_re)) fail("expected the floor geom to be a plane (type=\"plane\"), got another type");
  if (std::regex_search(tag, pos_re)) fail("expected the floor plane at the origin (no pos or orientation) to build the terrain");
  tag = std::regex_replace(tag, type_re, std::string("type=\"hfield\" hfield=\"") + kTerrainHfield + "\"");
  tag = std::regex_replace(tag, size_re, "");
  std::ostringstream pos;
  pos.precision(17);
  pos << "<geom pos=\"0 0 " << terrain.min_height() << "\"";
  tag.replace(0, 5, pos.str());
  const std::size_t at = static_cast<std::size_t>(match.position(0));
  text.replace(at, static_cast<std::size_t>(match.length(0)), tag);
  const std::size_t world = text.find("<worldbody");
  if (world == std::string::npos) fail("expected a <worldbody>, not found");
  std::ostringstream asset;
  asset.precision(17);
  const double E = terrain.spec().half_extent_m;
  asset << "<asset><hfield name=\"" << kTerrainHfield << "\" nrow=\"" << terrain.nodes() << "\" ncol=\""
        << terrain.nodes() << "\" size=\"" << E << ' ' << E << ' '
        << std::max(terrain.max_height() - terrain.min_height(), 1e-6) << ' ' << kTerrainBase << "\"/></asset>\n  ";
  text.insert(world, asset.str());
  return text;
}

}  // namespace

Vec3 default_payload_box_size() { return {0.4, 0.3, 0.2}; }

Mat3 solid_box_inertia(double mass_kg, const Vec3& s) {
  const double k = mass_kg / 12.0;
  return Vec3(k * (s.y() * s.y() + s.z() * s.z()), k * (s.x() * s.x() + s.z() * s.z()),
              k * (s.x() * s.x() + s.y() * s.y()))
      .asDiagonal();
}

Mat3 PayloadSpec::effective_inertia() const {
  return inertia ? *inertia : solid_box_inertia(mass_kg, default_payload_box_size());
}

void PayloadSpec::validate() const {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0)
    throw InputError("", "payload.mass", "expected a finite mass ≥ 0 kg, got " + fmt(mass_kg));
  if (!com_offset_B.allFinite())
    throw InputError("", "payload.com_offset", "expected finite values (m), got non-finite");
  if (!inertia) return;
  const Mat3& I = *inertia;
  if (!I.allFinite())
    throw InputError("", "payload.inertia", "expected finite values (kg·m²), got non-finite");
  const double scale = std::max(1.0, I.cwiseAbs().maxCoeff());
  if ((I - I.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    throw InputError("", "payload.inertia", "expected a symmetric matrix, got an asymmetric one");
  const Vec3 ev = Eigen::SelfAdjointEigenSolver<Mat3>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-9 * scale;
  if (ev.minCoeff() < -tol)
    throw InputError("", "payload.inertia",
                     "expected a positive semi-definite matrix, got eigenvalue " + fmt(ev.minCoeff()));
  // Principal moments of a rigid body: the largest is at most the sum of the other two.
  if (ev(2) > ev(0) + ev(1) + tol)
    throw InputError("", "payload.inertia",
                     "expected principal moments with I3 ≤ I1 + I2, got " + fmt(ev(0)) + ", " +
                         fmt(ev(1)) + ", " + fmt(ev(2)));
}

void SensorNoise::validate() const {
  const std::array<std::pair<const char*, double>, 5> sigmas = {{{"joint_torque", joint_torque},
                                                                {"joint_velocity", joint_velocity},
                                                                {"imu_gyro", imu_gyro},
                                                                {"imu_acc", imu_acc},
                                                                {"imu_orientation", imu_orientation}}};
  for (const auto& [field, v] : sigmas)
    if (!std::isfinite(v) || v < 0.0)
      throw InputError("", std::string("noise.") + field, "expected a finite standard deviation ≥ 0, got " + fmt(v));
}

void SimSettings::validate() const {
  if (!std::isfinite(timestep) || timestep <= 0.0 || timestep > 0.0025)
    throw InputError("", "sim.timestep", "expected a value in (0, 0.0025] s, got " + fmt(timestep));
  terrain.validate();
}

struct Simulator::Impl {
  std::string path;
  SimSettings settings;
  mjModel* m = nullptr;
  mjData* d = nullptr;

  // Model indices, resolved by name once.
  int torso_body = -1, payload_body = -1, floor_geom = -1, torso_geom = -1, key_stand = -1;
  RobotMap map;  // the model's names (its .robot.yaml or the defaults)
  // foot_geom's body (the KFE joint's body or one below it) per leg, and each leg's bodies
  // (the subtree of its HAA joint's body).
  std::array<int, kNumLegs> foot_geom{}, shank_body{};
  std::array<std::vector<int>, kNumLegs> leg_bodies;
  std::array<int, kNumJoints> jnt_id{}, qpos_adr{}, dof_adr{}, act_id{};
  int sens_quat = -1, sens_gyro = -1, sens_acc = -1;
  KneeType knee = KneeType::prismatic;
  Vec12 effort_limit = Vec12::Zero();

  RobotDescription desc;
  std::optional<Terrain> terrain;  // built from settings.terrain before load()
  int hfield = -1;                 // the terrain's height field (-1: flat, the model's plane)
  PayloadSpec payload;
  std::vector<PushEvent> pushes;
  std::vector<PayloadEvent> payload_events;  // sorted by time
  std::size_t next_payload_event = 0;

  // True when MuJoCo's position/velocity stages are current for the state in d.
  bool pv_current = false;
  // True when meas holds the measurement (noise drawn) of the state in d.
  bool meas_current = false;
  SensorNoise noise;
  std::mt19937_64 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  std::vector<mjtNum> jacp;                     // 3 × nv, row-major, for mj_jac
  std::array<Vec3, kNumLegs> F_contact_W = zero_per_leg<Vec3>();  // N, from the last constraint solve
  std::array<double, kNumLegs> Fn_contact{};                      // N, its normal components (≥ 0)
  RobotMeasurement meas;

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path, "", what); }

  int id(int type, const std::string& name, const std::string& kind) const {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) fail("expected " + kind + " '" + name + "' in the model, not found");
    return i;
  }

  // Leg l's joints, motors, bodies and foot by the map's names, checked against the conventions.
  void resolve_leg(int l) {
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
             fmt(m->actuator_gear[6 * act_id[k]]) + ", ctrlrange [" + fmt(cr[0]) + ", " + fmt(cr[1]) + "]");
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
  void check_conventions() {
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
             " 0, torso frame), got x = " + fmt(x) + ", y = " + fmt(y) + " m (body of joint '" + n.legs[l].joints[0] + "')");
    }
    const double* pp = m->body_pos + 3 * payload_body;
    const double* pq = m->body_quat + 4 * payload_body;
    if (pp[0] != 0.0 || pp[1] != 0.0 || pp[2] != 0.0 || pq[0] != 1.0)
      fail("expected body '" + n.payload + "' at the torso origin with the torso's axes (pos 0 0 0, no rotation), got pos " +
           fmt(pp[0]) + " " + fmt(pp[1]) + " " + fmt(pp[2]));
    if (m->body_mass[payload_body] != 0.0 || m->body_geomnum[payload_body] != 0)
      fail("expected body '" + n.payload + "' without mass or geoms (the simulator sets the payload), got mass " +
           fmt(m->body_mass[payload_body]) + " kg and " + std::to_string(m->body_geomnum[payload_body]) + " geoms");
    if (terrain->spec().flat()) {
      const double* fp = m->geom_pos + 3 * floor_geom;
      const double* fq = m->geom_quat + 4 * floor_geom;
      if (m->geom_type[floor_geom] != mjGEOM_PLANE || m->geom_bodyid[floor_geom] != 0 || fp[0] != 0.0 || fp[1] != 0.0 ||
          fp[2] != 0.0 || fq[0] != 1.0)
        throw InputError(path, map.floor,
                         "expected the floor geom to be a plane of the world body at the origin (no pos or orientation), "
                         "got " + std::string(m->geom_type[floor_geom] == mjGEOM_PLANE ? "a plane" : "another type") +
                             " at z = " + fmt(fp[2]) + " m");
    }
  }

  // The IMU site (on the torso, at its origin, its axes) and its three sensors.
  void resolve_imu() {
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

  void load() {
    if (!std::filesystem::exists(path)) fail("file not found");
    map = load_robot_map(path, settings.missing_pinn);
    install_warning_handler();
    char err[1000] = "";
    if (terrain->spec().flat()) {
      m = mj_loadXML(path.c_str(), nullptr, err, sizeof(err));
    } else {
      // The edited text is loaded from memory (MuJoCo's virtual file system), never written.
      const std::string text = terrain_model_text(path, map.floor, *terrain);
      auto vfs = std::make_unique<mjVFS>();
      mj_defaultVFS(vfs.get());
      const std::string name = "pinnpc_terrain_model.xml";
      if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text.size())) != 0)
        fail("MuJoCo's virtual file system refused the terrain model");
      const int file = mj_findFileVFS(vfs.get(), name.c_str());
      std::memcpy(vfs->filedata[file], text.data(), text.size());
      m = mj_loadXML(name.c_str(), vfs.get(), err, sizeof(err));
      mj_deleteVFS(vfs.get());
    }
    if (!m) fail(std::string("MuJoCo could not load the model") + (terrain->spec().flat() ? "" : " with the terrain") +
                 ": " + err);
    if (!terrain->spec().flat()) fill_hfield();
    // MuJoCo accepts any number in <option>: a NaN or an infinity there makes the first step diverge.
    const mjOption& o = m->opt;
    const double opts[] = {o.timestep, o.impratio, o.tolerance, o.gravity[0], o.gravity[1], o.gravity[2],
                           o.density, o.viscosity, o.wind[0], o.wind[1], o.wind[2], o.o_margin};
    for (const double v : opts)
      if (!std::isfinite(v)) throw InputError(path, "option", "expected finite simulation options, got " + fmt(v));
    d = mj_makeData(m);
    if (!settings.clamp_torques) m->opt.disableflags |= mjDSBL_CLAMPCTRL;

    const RobotMap& n = map;
    torso_body = id(mjOBJ_BODY, n.torso, "body");
    payload_body = id(mjOBJ_BODY, n.payload, "body");
    floor_geom = id(mjOBJ_GEOM, n.floor, "geom");
    key_stand = id(mjOBJ_KEY, n.keyframe, "keyframe");
    if (m->body_jntnum[torso_body] != 1 || m->jnt_type[m->body_jntadr[torso_body]] != mjJNT_FREE ||
        m->jnt_qposadr[m->body_jntadr[torso_body]] != 0)
      fail("expected the torso '" + n.torso + "' to have a single free joint first in qpos");
    if (m->body_geomnum[torso_body] < 1) fail("expected the torso '" + n.torso + "' to have a geom (its collision body)");
    torso_geom = m->body_geomadr[torso_body];
    if (m->body_parentid[payload_body] != torso_body || m->body_jntnum[payload_body] != 0)
      fail("expected body '" + n.payload + "' to be a child of '" + n.torso + "' without joints");
    if (m->nq != 7 + kNumJoints || m->nv != 6 + kNumJoints)
      fail("expected four legs of 3 joints (12 joints) besides the free joint, got " + std::to_string(m->nv - 6) +
           " joint DoF");

    for (int l = 0; l < kNumLegs; ++l) resolve_leg(l);
    knee = m->jnt_type[jnt_id[2]] == mjJNT_SLIDE ? KneeType::prismatic : KneeType::revolute;
    for (int l = 1; l < kNumLegs; ++l)
      if ((m->jnt_type[jnt_id[l * kJointsPerLeg + 2]] == mjJNT_SLIDE) != (knee == KneeType::prismatic))
        fail("expected every KFE joint of one kind (all hinges or all slides), got both");
    resolve_imu();
    check_conventions();
    // The MJCF's <option timestep> (checked once the model is the robot expected) must be the
    // step the simulation runs at (settings.timestep, the control rate): overriding it
    // silently would run a model tuned for one step at another.
    if (std::abs(m->opt.timestep - settings.timestep) > 1e-9 * settings.timestep)
      throw InputError(path, "option.timestep",
                       "expected " + fmt(settings.timestep) + " s (the simulation and control step), got " +
                           fmt(m->opt.timestep) + (std::abs(m->opt.timestep - 0.002) < 1e-15 ? " (MuJoCo's default)" : ""));
    jacp.assign(3 * static_cast<std::size_t>(m->nv), 0.0);
  }

  // The terrain's heights into the height field, normalized to [0, 1] of its elevation range
  // (MuJoCo: z = geom z + data · size[2]; the geom sits at the lowest height).
  void fill_hfield() {
    hfield = mj_name2id(m, mjOBJ_HFIELD, kTerrainHfield);
    const int n = terrain->nodes();
    if (hfield < 0 || m->hfield_nrow[hfield] != n || m->hfield_ncol[hfield] != n) fail("the terrain's height field did not load");
    float* data = m->hfield_data + m->hfield_adr[hfield];
    const double lo = terrain->min_height(), range = m->hfield_size[4 * hfield + 2];
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c)
        data[r * n + c] = static_cast<float>((terrain->node_height(r, c) - lo) / range);
  }

  // Nominal parameters at the standing pose, payload excluded (its mass is 0 after load).
  void describe() {
    const mjtNum* key = m->key_qpos + static_cast<std::size_t>(key_stand) * m->nq;
    mju_copy(d->qpos, key, m->nq);
    mju_zero(d->qvel, m->nv);
    mj_forward(m, d);
    desc = RobotDescription{};
    desc.model_file = path;
    const Vec3 p_WB(d->xpos + 3 * torso_body);
    const Mat3 R_WB = Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * torso_body);
    double mass = 0.0;
    Vec3 mc = Vec3::Zero();
    for (int b = 1; b < m->nbody; ++b) {
      if (b == payload_body) continue;
      mass += m->body_mass[b];
      mc += m->body_mass[b] * Vec3(d->xipos + 3 * b);
    }
    const Vec3 com_W = mc / mass;
    Mat3 I_W = Mat3::Zero();
    for (int b = 1; b < m->nbody; ++b) {
      if (b == payload_body) continue;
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
    double lowest = std::numeric_limits<double>::infinity();
    for (int l = 0; l < kNumLegs; ++l)
      lowest = std::min(lowest, d->geom_xpos[3 * foot_geom[l] + 2] - m->geom_size[3 * foot_geom[l]]);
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
  void report_keyframe_shift(double clearance, double key_height) const {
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

  int foot_of_contact(const mjContact& c, bool& foot_is_geom1) const {
    for (int l = 0; l < kNumLegs; ++l) {
      if (c.geom1 == foot_geom[l] && c.geom2 == floor_geom) {
        foot_is_geom1 = true;
        return l;
      }
      if (c.geom2 == foot_geom[l] && c.geom1 == floor_geom) {
        foot_is_geom1 = false;
        return l;
      }
    }
    return -1;
  }

  // Contact forces of the ground on each foot from the constraint solve in d (world, N).
  void collect_contact_forces() {
    for (auto& f : F_contact_W) f.setZero();
    Fn_contact.fill(0.0);
    for (int i = 0; i < d->ncon; ++i) {
      bool foot_first = false;
      const int l = foot_of_contact(d->contact[i], foot_first);
      if (l < 0) continue;
      mjtNum f6[6];
      mj_contactForce(m, d, i, f6);
      // frame rows: normal (from geom1 to geom2), tangents; the force acts on geom2 along +.
      const mjtNum* fr = d->contact[i].frame;
      const Vec3 f_W = f6[0] * Vec3(fr) + f6[1] * Vec3(fr + 3) + f6[2] * Vec3(fr + 6);
      F_contact_W[l] += foot_first ? Vec3(-f_W) : f_W;
      Fn_contact[l] += f6[0];
    }
  }

  void forward() {
    mj_forward(m, d);
    collect_contact_forces();
    pv_current = true;
    meas_current = false;
  }

  void reseed() noexcept {
    rng.seed(noise.seed);
    normal.reset();
  }

  void apply_payload(const PayloadSpec& p) noexcept {
    payload = p;
    const Mat3 I = p.inertia ? *p.inertia : solid_box_inertia(p.mass_kg, desc.payload_box);
    Eigen::SelfAdjointEigenSolver<Mat3> es(I);
    Mat3 V = es.eigenvectors();
    if (V.determinant() < 0) V.col(0) = -V.col(0);
    const Quat q(V);
    const int b = payload_body;
    m->body_mass[b] = p.mass_kg;
    m->body_sameframe[b] = 0;  // the inertial frame (offset, principal axes) differs from the body's
    for (int i = 0; i < 3; ++i) {
      m->body_ipos[3 * b + i] = p.com_offset_B(i);
      m->body_inertia[3 * b + i] = std::max(0.0, es.eigenvalues()(i));
    }
    m->body_iquat[4 * b + 0] = q.w();
    m->body_iquat[4 * b + 1] = q.x();
    m->body_iquat[4 * b + 2] = q.y();
    m->body_iquat[4 * b + 3] = q.z();
    // mj_setConst evaluates the model at qpos0 in d: keep the state around it.
    std::array<mjtNum, 7 + kNumJoints> qpos;
    std::array<mjtNum, 6 + kNumJoints> qvel, warm;
    std::array<mjtNum, kNumJoints> ctrl;
    const mjtNum t = d->time;
    mju_copy(qpos.data(), d->qpos, m->nq);
    mju_copy(qvel.data(), d->qvel, m->nv);
    mju_copy(warm.data(), d->qacc_warmstart, m->nv);
    mju_copy(ctrl.data(), d->ctrl, m->nu);
    mj_setConst(m, d);
    mju_copy(d->qpos, qpos.data(), m->nq);
    mju_copy(d->qvel, qvel.data(), m->nv);
    mju_copy(d->qacc_warmstart, warm.data(), m->nv);
    mju_copy(d->ctrl, ctrl.data(), m->nu);
    d->time = t;
    forward();
  }

  bool due(double t_event) const { return d->time >= t_event - 0.5 * m->opt.timestep; }

  // Position/velocity stages at the current time, after applying the payload events due.
  void ensure_pv() noexcept {
    while (next_payload_event < payload_events.size() && due(payload_events[next_payload_event].time))
      apply_payload(payload_events[next_payload_event++].payload);
    if (!pv_current) {
      mj_step1(m, d);
      pv_current = true;
    }
  }

  void fill_measurement() noexcept {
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
  void apply_noise() noexcept {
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

  void reset_standing(double yaw, const Eigen::Vector2d& xy) {
    mj_resetData(m, d);
    const mjtNum* key = m->key_qpos + static_cast<std::size_t>(key_stand) * m->nq;
    mju_copy(d->qpos, key, m->nq);
    d->qpos[0] = xy.x();
    d->qpos[1] = xy.y();
    d->qpos[2] += desc.keyframe_height_shift;  // 0 unless the keyframe was off the floor
    d->qpos[3] = std::cos(0.5 * yaw);
    d->qpos[4] = 0.0;
    d->qpos[5] = 0.0;
    d->qpos[6] = std::sin(0.5 * yaw);
    next_payload_event = 0;
    reseed();
    forward();
  }
};

Simulator::Simulator(const std::string& mjcf_path, const SimSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  settings.validate();
  impl_->path = mjcf_path;
  impl_->settings = settings;
  impl_->terrain.emplace(settings.terrain);
  impl_->load();
  impl_->describe();
  impl_->apply_payload(PayloadSpec{});
  impl_->reset_standing(0.0, Eigen::Vector2d::Zero());
}

Simulator::~Simulator() = default;
Simulator::Simulator(Simulator&&) noexcept = default;
Simulator& Simulator::operator=(Simulator&&) noexcept = default;

const RobotDescription& Simulator::description() const { return impl_->desc; }
const SimSettings& Simulator::settings() const { return impl_->settings; }

void Simulator::set_payload(const PayloadSpec& payload) {
  payload.validate();
  impl_->apply_payload(payload);
}

const PayloadSpec& Simulator::payload() const { return impl_->payload; }

void Simulator::reset_standing(double yaw, const Eigen::Vector2d& xy) {
  if (!std::isfinite(yaw) || !xy.allFinite())
    throw InputError("", "reset", "expected a finite yaw and position, got non-finite");
  impl_->reset_standing(yaw, xy);
}

void Simulator::set_events(std::vector<PushEvent> pushes, std::vector<PayloadEvent> payload_events) {
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const PushEvent& e = pushes[i];
    const std::string f = "pushes[" + std::to_string(i) + "].";
    if (!std::isfinite(e.time) || e.time < 0.0)
      throw InputError("", f + "time", "expected a finite time ≥ 0 s, got " + fmt(e.time));
    if (!std::isfinite(e.duration) || e.duration <= 0.0)
      throw InputError("", f + "duration", "expected a finite duration > 0 s, got " + fmt(e.duration));
    if (!e.force_W.allFinite()) throw InputError("", f + "force", "expected finite values (N), got non-finite");
  }
  for (std::size_t i = 0; i < payload_events.size(); ++i) {
    const PayloadEvent& e = payload_events[i];
    const std::string f = "payload_events[" + std::to_string(i) + "].";
    if (!std::isfinite(e.time) || e.time < 0.0)
      throw InputError("", f + "time", "expected a finite time ≥ 0 s, got " + fmt(e.time));
    try {
      e.payload.validate();
    } catch (const InputError& err) {
      throw InputError("", f + err.field(), err.what());
    }
  }
  std::stable_sort(payload_events.begin(), payload_events.end(),
                   [](const PayloadEvent& a, const PayloadEvent& b) { return a.time < b.time; });
  impl_->pushes = std::move(pushes);
  impl_->payload_events = std::move(payload_events);
  impl_->next_payload_event = 0;
  while (impl_->next_payload_event < impl_->payload_events.size() &&
         impl_->payload_events[impl_->next_payload_event].time < impl_->d->time -
                                                                     0.5 * impl_->m->opt.timestep)
    ++impl_->next_payload_event;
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

void Simulator::step(const Vec12& tau) noexcept {
  Impl& s = *impl_;
  s.ensure_pv();
  for (int k = 0; k < kNumJoints; ++k) {
    double u = std::isfinite(tau(k)) ? tau(k) : 0.0;
    if (s.settings.clamp_torques) u = std::clamp(u, -s.effort_limit(k), s.effort_limit(k));
    s.d->ctrl[s.act_id[k]] = u / s.m->actuator_gear[6 * s.act_id[k]];
  }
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

double Simulator::max_foot_penetration() const {
  const Impl& s = *impl_;
  double depth = 0.0;
  for (int i = 0; i < s.d->ncon; ++i) {
    bool foot_first = false;
    if (s.foot_of_contact(s.d->contact[i], foot_first) >= 0) depth = std::max(depth, -s.d->contact[i].dist);
  }
  return depth;
}

std::array<FootContactTruth, kNumLegs> Simulator::foot_contacts() const {
  const Impl& s = *impl_;
  std::array<FootContactTruth, kNumLegs> out{};
  for (int i = 0; i < s.d->ncon; ++i) {
    bool foot_first = false;
    const int l = s.foot_of_contact(s.d->contact[i], foot_first);
    if (l < 0) continue;
    out[l].touching = true;
    out[l].penetration_m = std::max(out[l].penetration_m, -s.d->contact[i].dist);
  }
  for (int l = 0; l < kNumLegs; ++l) out[l].normal_force_N = std::max(s.Fn_contact[l], 0.0);
  return out;
}

const Terrain& Simulator::terrain() const { return *impl_->terrain; }

double Simulator::ground_height(double x, double y) const noexcept { return impl_->terrain->height(x, y); }

double Simulator::ray_ground_height(double x, double y) const {
  const Impl& s = *impl_;
  const mjtNum top = s.terrain->max_height() + 1.0;
  const mjtNum pnt[3] = {x, y, top}, vec[3] = {0.0, 0.0, -1.0};
  const int g = s.floor_geom;
  const mjtNum dist = s.hfield >= 0 ? mj_rayHfield(s.m, s.d, g, pnt, vec)
                                    : mju_rayGeom(s.d->geom_xpos + 3 * g, s.d->geom_xmat + 9 * g, s.m->geom_size + 3 * g,
                                                  pnt, vec, s.m->geom_type[g]);
  return dist < 0.0 ? std::nan("") : top - dist;
}

bool Simulator::torso_contact() const {
  const Impl& s = *impl_;
  for (int i = 0; i < s.d->ncon; ++i) {
    const mjContact& c = s.d->contact[i];
    const int other = c.geom1 == s.floor_geom ? c.geom2 : c.geom2 == s.floor_geom ? c.geom1 : -1;
    if (other >= 0 && s.m->geom_bodyid[other] == s.torso_body) return true;
  }
  return false;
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
