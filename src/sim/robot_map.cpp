#include "sim/robot_map.hpp"

#include <algorithm>
#include <filesystem>

#include "common/error.hpp"
#include "common/yaml_util.hpp"

namespace pinnpc::sim {

namespace {


std::string name_at(const ConfigNode& n, const std::string& key, const std::string& fallback) {
  const std::string v = n.get_string(key, fallback);
  if (v.empty()) n.fail(key, "expected a non-empty name, got an empty one");
  return v;
}

}  // namespace

RobotMap::RobotMap() {
  for (int l = 0; l < kNumLegs; ++l) {
    for (int j = 0; j < kJointsPerLeg; ++j) legs[l].joints[j] = std::string(kLegNames[l]) + "_" + kLegJointNames[j];
    legs[l].foot = std::string(kLegNames[l]) + "_foot";
  }
}

std::string robot_map_path(const std::string& mjcf_path) {
  std::filesystem::path p(mjcf_path);
  p.replace_extension(".robot.yaml");
  return p.string();
}

RobotMap load_robot_map(const std::string& mjcf_path) {
  RobotMap map;
  const std::string file = robot_map_path(mjcf_path);
  if (!std::filesystem::exists(file)) return map;
  map.file = file;
  const ConfigNode root = ConfigNode::load_file(file);
  if (!root.is_map()) throw InputError(file, "", "expected a mapping of robot map keys, got another YAML kind");
  map.torso = name_at(root, "torso", map.torso);
  map.payload = name_at(root, "payload", map.payload);
  map.imu = name_at(root, "imu", map.imu);
  map.floor = name_at(root, "floor", map.floor);
  map.keyframe = name_at(root, "keyframe", map.keyframe);
  if (const auto legs = root.child_opt("legs")) {
    for (const std::string& key : legs->keys()) {
      int l = -1;
      for (int i = 0; i < kNumLegs; ++i)
        if (key == kLegNames[i]) l = i;
      if (l < 0) legs->fail(key, "expected one of the legs LF, RF, LH, RH, got '" + key + "'");
    }
    for (int l = 0; l < kNumLegs; ++l) {
      const auto leg = legs->child_opt(kLegNames[l]);
      if (!leg) continue;
      if (leg->has("joints")) {
        const ConfigNode j = leg->node("joints");
        if (!j.is_sequence() || j.size() != kJointsPerLeg)
          leg->fail("joints", "expected a list of the leg's 3 joints [HAA, HFE, KFE], got " +
                                  (j.is_sequence() ? std::to_string(j.size()) + " entries" : std::string("no list")));
        for (int i = 0; i < kJointsPerLeg; ++i) {
          const std::string s = j.element(static_cast<std::size_t>(i)).as_string();
          if (s.empty()) leg->fail("joints", "expected non-empty joint names, got an empty one");
          map.legs[l].joints[i] = s;
        }
      }
      map.legs[l].foot = name_at(*leg, "foot", map.legs[l].foot);
      leg->finish();
    }
    legs->finish();
  }
  if (root.has("payload_mass_max")) map.payload_mass_max = root.get_double_in("payload_mass_max", 1e-3, 1e4);
  if (root.has("payload_box")) {
    const Vec3 b = root.get_vec3("payload_box");
    if (!(b.array() > 0.0).all() || !b.allFinite())
      root.fail("payload_box", "expected three sizes > 0 m, got " + std::to_string(b.x()) + ", " + std::to_string(b.y()) +
                                   ", " + std::to_string(b.z()));
    map.payload_box = b;
  }
  if (const auto tuned = root.child_opt("tuned_gains")) {
    static const std::array<const char*, 7> variants = {"acql", "cmpc", "opi-cmpc", "cmpc-true", "opi-pinnpc", "opi-srb", "l1-mpc"};
    static const std::array<const char*, 8> gains = {"q_pose", "q_twist", "r", "kp", "kd", "ki", "omega_c", "a_m"};
    for (const std::string& v : tuned->keys()) {
      if (std::find(variants.begin(), variants.end(), v) == variants.end())
        tuned->fail(v, "expected a controller variant (acql, cmpc, opi-cmpc, cmpc-true, opi-pinnpc, opi-srb, l1-mpc), got '" + v + "'");
      const ConfigNode g = tuned->child(v);
      for (const std::string& k : g.keys()) {
        if (std::find(gains.begin(), gains.end(), k) == gains.end())
          g.fail(k, "expected a gain multiplier (q_pose, q_twist, r, kp, kd, ki, omega_c, a_m), got '" + k + "'");
        map.tuned_gains[v][k] = g.get_double_in(k, 1e-6, 1e6);
      }
      g.finish();
    }
    tuned->finish();
  }
  if (root.has("pinn")) {
    const std::string p = root.get_string("pinn");
    if (p.empty()) root.fail("pinn", "expected a PINN model file, got an empty name");
    std::filesystem::path abs(p);
    if (abs.is_relative()) abs = std::filesystem::absolute(std::filesystem::path(file).parent_path() / abs);
    if (!std::filesystem::is_regular_file(abs)) root.fail("pinn", "expected a PINN model file, got '" + p + "' (not found)");
    map.pinn = abs.lexically_normal().string();
  }
  root.finish();
  return map;
}

}  // namespace pinnpc::sim
