// Robots other than Kirin: the shipped models, a robot whose names are mapped by its
// .robot.yaml, and the one-line errors of models that break the conventions
// (sim/robot_map.hpp, docs/robots.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <tuple>

#include "common/error.hpp"
#include "control/robot_scale.hpp"
#include "sim/robot_map.hpp"
#include "sim/simulator.hpp"

using namespace pinnpc;
using pinnpc::sim::Simulator;

namespace {

const std::string kModels = std::string(PINNPC_SOURCE_DIR) + "/models/";

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// A scratch directory for edited models, removed with the fixture.
struct Scratch {
  std::filesystem::path dir;
  Scratch() {
    dir = std::filesystem::temp_directory_path() /
          ("pinnpc_robot_map_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
  }
  ~Scratch() { std::filesystem::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    const std::string p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  }
};

// The InputError message of loading `path` ("" if it loads).
std::string load_error(const std::string& path) {
  try {
    Simulator s(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size())) s.replace(at, from.size(), to);
  return s;
}

}  // namespace

TEST(RobotMap, RevoluteRobotLoadsWithItsKneesMassAndPayloadSettings) {
  Simulator s(kModels + "revolute/revolute.xml");
  const RobotDescription& d = s.description();
  EXPECT_EQ(d.knee, KneeType::revolute);
  EXPECT_GT(d.mass_total, 12.0);
  EXPECT_LT(d.mass_total, 15.0);
  EXPECT_DOUBLE_EQ(d.payload_mass_max, 25.0);
  EXPECT_GE(d.payload_mass_max, 2.0 * d.mass_total);  // the map's bound: 2× its mass
  EXPECT_EQ(d.payload_box, Vec3(0.2, 0.15, 0.1));
  EXPECT_DOUBLE_EQ(d.stand_height, 0.3);
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_NEAR(d.effort_limit(3 * l + 2), 33.5, 1e-12);
    // Standing: each foot under its HFE axis, on the floor.
    EXPECT_NEAR(d.foot_B[l].x(), d.hip_B[l].x(), 1e-5);
    EXPECT_NEAR(d.foot_B[l].z() + d.stand_height, d.foot_radius, 1e-5);
  }
  // The simulator's knee measurement: a hinge in rad within its range.
  const RobotMeasurement& m = s.measure();
  for (int l = 0; l < kNumLegs; ++l) EXPECT_NEAR(m.q(3 * l + 2), -1.590798, 1e-12);
  // Robot scale: its mass, legs and height against Kirin's.
  const control::RobotScale k = control::RobotScale::of(d);
  EXPECT_NEAR(k.mass, d.mass_total / 50.0, 1e-12);
  EXPECT_NEAR(k.length, 0.3 / 0.38, 1e-12);
  EXPECT_NEAR(k.lateral_offset, 0.0851, 1e-12);
  EXPECT_NEAR(k.leg_mass, d.mass_leg[0] / 3.0, 1e-12);
  // Each default by the factor of its units (control/robot_scale.hpp).
  mpc::MpcSettings kirin_mpc, mpc;
  control::fit_to_robot(mpc, k);
  EXPECT_NEAR(mpc.fz_max, kirin_mpc.fz_max * k.mass, 1e-9);
  EXPECT_NEAR(mpc.r_weights.x(), kirin_mpc.r_weights.x() / (k.mass * k.mass), 1e-15);
  EXPECT_NEAR(mpc.q_weights(0), kirin_mpc.q_weights(0) / (k.length * k.length), 1e-6);
  EXPECT_EQ(mpc.q_weights(3), kirin_mpc.q_weights(3));  // angles stay
  control::StandSettings kirin_stand, stand;
  control::fit_to_robot(stand, k);
  const double hinge = k.mass * k.length * k.length;
  EXPECT_NEAR(stand.kp(1), kirin_stand.kp(1) * hinge, 1e-9);
  EXPECT_NEAR(stand.kp(2), kirin_stand.kp(1) * hinge, 1e-9);  // the revolute knee: the HFE's hinge gain
  control::LocomotionAssemblySettings kirin_loco, loco;
  control::fit_to_robot(loco, k);
  EXPECT_NEAR(loco.foothold.lateral_offset, 0.0851, 1e-12);
  EXPECT_NEAR(loco.swing.apex_height, kirin_loco.swing.apex_height * k.length, 1e-12);
  EXPECT_NEAR(loco.legs.kp_swing.x(), kirin_loco.legs.kp_swing.x() * k.leg_mass, 1e-9);
}

TEST(RobotMap, KirinAndItsLightLegVariantKeepKirinsSettingsAndAUnitScale) {
  for (const char* model : {"kirin/kirin.xml", "kirin-light/kirin-light.xml"}) {
    Simulator s(kModels + model);
    const RobotDescription& d = s.description();
    EXPECT_EQ(d.knee, KneeType::prismatic) << model;
    EXPECT_NEAR(d.mass_total, 50.0, 1e-9) << model;
    EXPECT_DOUBLE_EQ(d.payload_mass_max, 225.0) << model;
    EXPECT_EQ(d.payload_box, sim::default_payload_box_size()) << model;
    const control::RobotScale k = control::RobotScale::of(d);
    EXPECT_EQ(k.length, 1.0) << model;
    EXPECT_EQ(k.lateral_offset, 0.08) << model;
  }
  const control::RobotScale kirin = control::RobotScale::of(Simulator(kModels + "kirin/kirin.xml").description());
  EXPECT_EQ(kirin.mass, 1.0);
  EXPECT_EQ(kirin.leg_mass, 1.0);
  EXPECT_TRUE(Simulator(kModels + "kirin/kirin.xml").description().map_file.empty());
  const RobotDescription light = Simulator(kModels + "kirin-light/kirin-light.xml").description();
  EXPECT_FALSE(light.tuned_gains.empty());  // its map holds only its tuned multipliers
  for (double ml : light.mass_leg) EXPECT_NEAR(ml, 1.0, 1e-12);
  // Every default is left bit for bit on Kirin.
  control::LocomotionAssemblySettings a, b;
  control::fit_to_robot(b, kirin);
  EXPECT_EQ(a.legs.kp_swing, b.legs.kp_swing);
  EXPECT_EQ(a.foothold.lateral_offset, b.foothold.lateral_offset);
  EXPECT_EQ(a.touchdown_depth, b.touchdown_depth);
  mpc::MpcSettings ma, mb;
  control::fit_to_robot(mb, kirin);
  EXPECT_EQ(ma.q_weights, mb.q_weights);
  EXPECT_EQ(ma.r_weights, mb.r_weights);
  EXPECT_EQ(ma.fz_max, mb.fz_max);
  control::StandSettings sa, sb;
  control::fit_to_robot(sb, kirin);
  EXPECT_EQ(sa.kp, sb.kp);
  EXPECT_EQ(sa.integral_limit, sb.integral_limit);
}

// Kirin with every name changed and the names given by a map: the same robot, the same
// measurement.
TEST(RobotMap, MappedNamesLoadTheSameRobot) {
  Scratch tmp;
  std::string xml = read(kModels + "kirin/kirin.xml");
  const std::array<const char*, 4> other = {"FL", "FR", "HL", "HR"};
  std::ostringstream map;
  map << "torso: trunk\npayload: load\nimu: imu_site\nfloor: ground\nkeyframe: home\npayload_mass_max: 150\nlegs:\n";
  for (int l = 0; l < kNumLegs; ++l) {
    const std::string L = kLegNames[l], O = other[l];
    for (const char* j : {"HAA", "HFE", "KFE"}) xml = replace_all(xml, "\"" + L + "_" + j + "\"", "\"" + O + "_" + j + "_joint\"");
    xml = replace_all(xml, "\"" + L + "_foot\"", "\"" + O + "_toe\"");
    xml = replace_all(xml, "\"" + L + "_", "\"" + O + "_");  // bodies and sensors
    map << "  " << L << ": {joints: [" << O << "_HAA_joint, " << O << "_HFE_joint, " << O << "_KFE_joint], foot: " << O
        << "_toe}\n";
  }
  xml = replace_all(xml, "name=\"torso\"", "name=\"trunk\"");
  xml = replace_all(xml, "name=\"payload\"", "name=\"load\"");
  xml = replace_all(xml, "name=\"imu\"", "name=\"imu_site\"");
  xml = replace_all(xml, "objname=\"imu\"", "objname=\"imu_site\"");
  xml = replace_all(xml, "site=\"imu\"", "site=\"imu_site\"");
  xml = replace_all(xml, "name=\"floor\"", "name=\"ground\"");
  xml = replace_all(xml, "name=\"stand\"", "name=\"home\"");
  ASSERT_EQ(xml.find("LF_"), std::string::npos);
  const std::string path = tmp.write("renamed.xml", xml);
  tmp.write("renamed.robot.yaml", map.str() + "tuned_gains: {acql: {kd: 4, ki: 2}, opi-pinnpc: {r: 0.5}}\n");
  Simulator mapped(path), kirin(kModels + "kirin/kirin.xml");
  EXPECT_DOUBLE_EQ(mapped.description().tuned_gains.at("acql").at("kd"), 4.0);
  EXPECT_DOUBLE_EQ(mapped.description().tuned_gains.at("opi-pinnpc").at("r"), 0.5);
  EXPECT_TRUE(kirin.description().tuned_gains.empty());
  EXPECT_EQ(mapped.description().map_file, sim::robot_map_path(path));
  EXPECT_DOUBLE_EQ(mapped.description().payload_mass_max, 150.0);
  EXPECT_DOUBLE_EQ(mapped.description().mass_total, kirin.description().mass_total);
  const RobotMeasurement a = mapped.measure(), b = kirin.measure();
  EXPECT_EQ(a.q, b.q);
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_EQ(a.r_BF_B[l], b.r_BF_B[l]);
    EXPECT_EQ(a.J_BF_B[l], b.J_BF_B[l]);
  }
  EXPECT_EQ(a.tau_gravity, b.tau_gravity);
}

// Models that break the conventions: one line naming the file and what is wrong.
TEST(RobotMap, BrokenRobotsGetAnErrorNamingTheFileAndThePart) {
  Scratch tmp;
  const std::string kirin = read(kModels + "kirin/kirin.xml");
  struct Case {
    const char* name;
    std::string xml;
    const char* want;
  };
  // Three legs: RH's bodies, motors and sensors removed.
  std::string three = std::regex_replace(kirin, std::regex(R"(<body name="RH_hip"[\s\S]*?</body>\s*</body>\s*</body>)"), "");
  three = std::regex_replace(three, std::regex(R"(\s*<[a-z]+ name="RH_[^>]*/>)"), "");
  three = std::regex_replace(three, std::regex(R"(<key name="stand" qpos="[^"]*"/>)"),
                             "<key name=\"stand\" qpos=\"0 0 0.38 1 0 0 0 0 0.271469 0 0 0.271469 0 0 0.271469 0\"/>");
  const std::vector<Case> cases = {
      {"missing_foot", replace_all(kirin, "<geom name=\"RH_foot\" class=\"foot\" pos=\"0 0 -0.166214\"/>", ""),
       "expected foot geom of leg RH 'RH_foot' in the model, not found"},
      {"three_legs", three, "expected four legs of 3 joints (12 joints) besides the free joint, got 9 joint DoF"},
      {"no_imu_site",
       std::regex_replace(replace_all(kirin, "<site name=\"imu\" pos=\"0 0 0\"/>", ""), std::regex(R"(<[a-z]+ name="imu_[^>]*/>)"), ""),
       "expected IMU site 'imu' in the model, not found"},
      {"no_accelerometer", replace_all(kirin, "<accelerometer name=\"imu_acc\" site=\"imu\"/>", ""),
       "expected a framequat, a gyro and an accelerometer sensor on the IMU site 'imu', missing accelerometer"},
      {"foot_not_sphere", replace_all(kirin, "<geom name=\"LF_foot\" class=\"foot\"", "<geom name=\"LF_foot\" class=\"foot\" type=\"box\" size=\"0.03 0.03 0.03\""),
       "expected geom 'LF_foot' (foot of leg LF) to be a sphere on the body of joint 'LF_KFE' or below it"},
      {"ball_knee", replace_all(kirin, "<joint name=\"LF_KFE\" class=\"slide\" axis=\"0 0 -1\" range=\"-0.1 0.1\"/>",
                                "<joint name=\"LF_KFE\" class=\"slide\" axis=\"0 0 -1\" range=\"-0.1 0.1\" type=\"ball\"/>"),
       "LF_KFE"},
  };
  for (const Case& c : cases) {
    const std::string path = tmp.write(std::string(c.name) + ".xml", c.xml);
    const std::string err = load_error(path);
    EXPECT_NE(err.find(path), std::string::npos) << c.name << ": " << err;
    EXPECT_NE(err.find(c.want), std::string::npos) << c.name << ": " << err;
    EXPECT_EQ(err.find('\n'), std::string::npos) << c.name;
  }
  // A bad map: the map file and the key.
  const std::string model = tmp.write("mapped.xml", kirin);
  const std::vector<std::pair<std::string, std::string>> maps = {
      {"legs: {LF: {joints: [a, b]}}", "legs.LF.joints: expected a list of the leg's 3 joints [HAA, HFE, KFE], got 2 entries"},
      {"legs: {XX: {foot: f}}", "legs.XX: expected one of the legs LF, RF, LH, RH, got 'XX'"},
      {"payload_mass_max: -3", "payload_mass_max: expected a number in"},
      {"payload_box: [0.1, 0, 0.1]", "payload_box: expected three sizes > 0 m"},
      {"colour: red", "colour: unknown key"},
      {"tuned_gains: {acql: {gain: 2}}", "tuned_gains.acql.gain: expected a gain multiplier"},
      {"tuned_gains: {acql: {kp: 0}}", "tuned_gains.acql.kp: expected a number in"},
      {"legs: {LF: {foot: nope}}", "expected foot geom of leg LF 'nope' in the model, not found"},
      {"estimator: {foot_stiffness: -1}", "estimator.foot_stiffness: expected a number in [100, 10000000000], got -1"},
      {"estimator: {rolling_compression_fraction: 1.5}", "estimator.rolling_compression_fraction: expected a number in [0, 1]"},
      {"estimator: {meas_foot_velocity: 0}", "estimator.meas_foot_velocity: expected a number in"},
      {"estimator: {stiffness: 4e5}", "estimator.stiffness: expected an estimator calibration key (foot_stiffness, "},
      {"estimator: 4e5", "estimator: expected a mapping"},
  };
  for (const auto& [text, want] : maps) {
    tmp.write("mapped.robot.yaml", text + "\n");
    const std::string err = load_error(model);
    EXPECT_NE(err.find(want), std::string::npos) << text << ": " << err;
  }
}

// The `estimator:` section: read, carried into the description, absent on the shipped robots
// that have none (Kirin: the filter's code defaults).
TEST(RobotMap, EstimatorSectionIsCarriedIntoTheDescription) {
  Scratch tmp;
  const std::string model = tmp.write("soft.xml", read(kModels + "kirin/kirin.xml"));
  tmp.write("soft.robot.yaml", "estimator: {foot_stiffness: 8.5e4, rolling_compression_fraction: 0.4, meas_foot_height: 0.004}\n");
  const Simulator sim(model);
  const EstimatorCalibration& c = sim.description().estimator;
  EXPECT_EQ(c.foot_stiffness, 8.5e4);
  EXPECT_EQ(c.rolling_compression_fraction, 0.4);
  EXPECT_EQ(c.meas_foot_height, 0.004);
  EXPECT_FALSE(c.process_velocity.has_value());
  EXPECT_FALSE(c.empty());
  EXPECT_TRUE(Simulator(kModels + "kirin/kirin.xml").description().estimator.empty());
}

// save_robot_map writes every key so that load_robot_map reads the same map back, replaces an
// older file atomically (no temporary left), and refuses a map the loader would refuse with
// the old file intact.
TEST(RobotMap, SavedMapReadsBackEqual) {
  Scratch tmp;
  sim::RobotMap map;
  map.torso = "trunk";
  map.imu = "imu site";
  map.keyframe = "home";
  map.legs[1] = {{"FR_hip_joint", "FR_thigh_joint", "FR_calf_joint"}, "FR_foot"};
  map.payload_mass_max = 1.0 / 3.0 * 77.0;
  map.payload_box = Vec3(0.2, 0.15, 0.1);
  map.tuned_gains["acql"] = {{"kp", 2.0}, {"kd", 4.0}};
  map.tuned_gains["opi-pinnpc"] = {{"q_pose", 0.1}, {"omega_c", 1e-5}};
  map.estimator.foot_stiffness = 1.2345678901234567e5;
  map.estimator.rolling_compression_fraction = 0.5;
  map.estimator.process_velocity = 0.005;
  map.estimator.meas_foot_height = 0.0;
  const std::string mjcf = (tmp.dir / "robot.xml").string(), path = sim::robot_map_path(mjcf);
  std::ofstream(path) << "# an older map\npayload_mass_max: 3\n";
  sim::save_robot_map(map, path);
  const sim::RobotMap back = sim::load_robot_map(mjcf);
  EXPECT_TRUE(back == map) << read(path);
  EXPECT_EQ(back.file, path);
  EXPECT_EQ(back.estimator.foot_stiffness, map.estimator.foot_stiffness);  // exact, not rounded
  EXPECT_EQ(back.payload_mass_max, map.payload_mass_max);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(tmp.dir), {}), 1);  // only the map
  // Each difference is seen by the comparison.
  sim::RobotMap other = back;
  other.estimator.meas_foot_height.reset();
  EXPECT_FALSE(other == map);
  other = back;
  other.legs[3].foot = "x";
  EXPECT_FALSE(other == map);
  // The defaults round-trip too (every name written).
  sim::save_robot_map(sim::RobotMap{}, path);
  EXPECT_TRUE(sim::load_robot_map(mjcf) == sim::RobotMap{});
  // Refused: the old file stays.
  const std::string before = read(path);
  sim::RobotMap bad = map;
  bad.estimator.rolling_compression_fraction = 2.0;
  try {
    sim::save_robot_map(bad, path);
    ADD_FAILURE() << "saved a map with a fraction of 2";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ": estimator.rolling_compression_fraction: expected a number in [0, 1]"),
              std::string::npos) << e.what();
  }
  EXPECT_EQ(read(path), before);
}

// The standing keyframe: the shipped robots' feet are on the floor as written (nothing is
// corrected); a keyframe 17.8 mm too low or 12 mm too high is corrected at load, said on stderr
// once, and every reset stands the robot on its feet.
TEST(RobotMap, KeyframeOffTheFloorIsPutOnTheFeet) {
  for (const char* robot : {"kirin/kirin.xml", "kirin-light/kirin-light.xml", "revolute/revolute.xml", "go-class/go-class.xml"}) {
    const RobotDescription d = Simulator(kModels + robot).description();
    EXPECT_LT(std::abs(d.keyframe_foot_clearance), 1e-6) << robot;  // measured: |gap| ≤ 4e-8 m
    EXPECT_EQ(d.keyframe_height_shift, 0.0) << robot;
  }
  Scratch tmp;
  const std::string xml = read(kModels + "go-class/go-class.xml");
  const std::string height = "0 0 0.284806 1 0 0 0";
  ASSERT_NE(xml.find(height), std::string::npos);
  // the map without its PINN (a file beside the shipped model, not beside these copies)
  std::string map = read(kModels + "go-class/go-class.robot.yaml");
  if (const auto at = map.find("\npinn:"); at != std::string::npos) map.erase(at + 1, map.find('\n', at + 1) - at);
  tmp.write("low.robot.yaml", map);
  tmp.write("high.robot.yaml", map);
  for (const auto& [name, z, clearance] : {std::tuple{"low", "0.267006", -0.0178}, std::tuple{"high", "0.296806", 0.012}}) {
    const std::string path = tmp.write(std::string(name) + ".xml", replace_all(xml, height, std::string("0 0 ") + z + " 1 0 0 0"));
    testing::internal::CaptureStderr();
    Simulator sim(path);
    Simulator again(path);
    const std::string said = testing::internal::GetCapturedStderr();
    const RobotDescription& d = sim.description();
    EXPECT_NEAR(d.keyframe_foot_clearance, clearance, 2e-6) << name;
    EXPECT_NEAR(d.keyframe_height_shift, -clearance, 2e-6) << name;
    EXPECT_NEAR(d.stand_height, 0.284806, 2e-6) << name;
    EXPECT_NE(said.find(path + ": keyframe 'home' puts the lowest foot " + (clearance < 0 ? "17.8 mm below" : "12.0 mm above")),
              std::string::npos) << said;
    EXPECT_EQ(std::count(said.begin(), said.end(), '\n'), 1) << said;  // once per model and process
    sim.reset_standing(0.7, Eigen::Vector2d(1.0, -2.0));
    const RobotMeasurement& m = sim.measure();
    double lowest = 1.0;
    for (int l = 0; l < kNumLegs; ++l) lowest = std::min(lowest, m.p_WF[l].z() - d.foot_radius);
    EXPECT_NEAR(lowest, 0.0, 1e-9) << name;
    EXPECT_NEAR(m.p_WB.z(), d.stand_height, 1e-12) << name;
  }
}
