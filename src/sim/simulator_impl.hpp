#pragma once
// Internal to src/sim: the state behind Simulator's pimpl, shared by the files that implement
// it (one concern each). Not installed and not included outside src/sim; it includes MuJoCo.
//
//   model_load.cpp        load(): the MJCF (or its terrain edit) into m and d, the names resolved
//   robot_resolution.cpp  the legs, IMU and conventions checked against the robot map
//   terrain_model.cpp     the MJCF text with the floor replaced by the terrain, its height field
//   description.cpp       describe(): the RobotDescription at the standing keyframe
//   payload.cpp           the payload truth: its settings and the payload body's edit
//   events.cpp            pushes and payload events: validation, applying those due
//   sensors.cpp           the RobotMeasurement: kinematics, sensors, model terms and noise
//   contacts.cpp          foot and torso contacts with the floor, contact forces
//   simulator.cpp         construction, reset, stepping, state access
//   realism.cpp           model mismatch, the motors and latency, ground friction (docs/robustness.md)
//   payload_motion.cpp    the moving payload part: its bodies and joints in the model text
#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "sim/robot_map.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::sim {

// The model text of the MJCF at `path` with its `floor` plane replaced by the terrain's height
// field (a geom of the same name and attributes but type, size and pos) and the hfield asset
// declared before <worldbody>. Throws InputError(path, floor, …) for a model whose floor is not
// such a plane.
std::string terrain_model_text(const std::string& path, const std::string& floor, const Terrain& terrain);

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

  // ---- realism (realism.cpp; docs/robustness.md)
  // The nominal model (the MJCF as loaded, before the mismatch) and its data: the measurement's
  // kinematics and model terms; null without a mismatch (m itself is nominal then).
  mjModel* m_nom = nullptr;
  mjData* d_nom = nullptr;
  Vec12 gear_nom = Vec12::Ones();   // each actuator's gear before the motor-strength mismatch
  double keyframe_shift = 0.0;      // m, the standing base's height correction on the simulated model
  int mover_body = -1;              // the moving payload part's body (-1: none)
  std::array<int, 2> mover_dof{{-1, -1}};  // its x and y slide joints' dof (= qpos) addresses
  // The motor path: the command history (command_delay_ticks + 1 entries, a ring) and the lag's state.
  std::vector<Vec12> command_ring;
  std::size_t command_head = 0;
  Vec12 u_motor = Vec12::Zero();
  double lag_alpha = 1.0;           // the lag's step factor 1 − e^(−dt/T) (apply_realism)
  bool motors_on = false;           // settings.actuators.any(), once
  bool motor_primed = false;        // false until the first step after a reset fills the history
  // The measurement history (measurement_delay_ticks + 1 entries) and the delayed measurement.
  std::vector<RobotMeasurement> meas_ring;
  std::size_t meas_head = 0;
  long meas_ticks = -1;             // ticks stored since the reset (-1: none)
  double meas_ring_time = -1.0;     // s, the time of the newest entry
  RobotMeasurement meas_out;
  // IMU bias state (SensorNoise::imu_*_bias): drawn at reseed, walking per tick.
  Vec3 gyro_bias = Vec3::Zero(), acc_bias = Vec3::Zero();
  double yaw_drift = 0.0;           // rad, the attitude's yaw error from the integrated gyro z bias
  double noise_time = -1.0;         // s, the tick the bias last walked

  ~Impl();

  [[noreturn]] void fail(const std::string& what) const { throw InputError(path, "", what); }

  // The id of the model's object `name` of mjtObj `type`; fail()s naming `kind` if absent.
  int id(int type, const std::string& name, const std::string& kind) const {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) fail("expected " + kind + " '" + name + "' in the model, not found");
    return i;
  }

  // ---- model_load.cpp: m, d and every index from the file at `path` (throws InputError).
  void load();
  // ---- robot_resolution.cpp (called by load())
  void resolve_leg(int l);
  void check_conventions();
  void resolve_imu();
  // ---- terrain_model.cpp: the terrain's heights into the loaded height field.
  void fill_hfield();
  // ---- description.cpp: desc from the model at its standing keyframe.
  void describe();
  void report_keyframe_shift(double clearance, double key_height) const;
  // ---- contacts.cpp
  // The leg whose foot touches the floor in contact c (-1: none); foot_is_geom1 says its side.
  int foot_of_contact(const mjContact& c, bool& foot_is_geom1) const;
  void collect_contact_forces();
  // ---- payload.cpp: sets the payload body to p and re-derives the model's constants, state kept.
  void apply_payload(const PayloadSpec& p) noexcept;
  // ---- events.cpp
  bool due(double t_event) const;
  void ensure_pv() noexcept;
  // ---- sensors.cpp
  void reseed() noexcept;
  void fill_measurement() noexcept;
  void apply_noise() noexcept;
  void apply_imu_bias() noexcept;
  // ---- realism.cpp
  bool is_payload_body(int b) const { return b == payload_body || b == mover_body; }
  void apply_realism();             // after describe(): mismatch, joint friction, ground friction
  void apply_mismatch();
  double keyframe_clearance();      // m, the lowest foot above the floor at the stand keyframe (d evaluated there)
  double motor_effort(int k, double u) noexcept;   // the command history, lag and speed limit of joint k
  void reset_motors() noexcept;
  const RobotMeasurement& delayed(const RobotMeasurement& now) noexcept;
  // ---- payload_motion.cpp
  std::string payload_motion_text(std::string text) const;  // the model text with the moving part added
  void resolve_mover();
  void apply_mover(const PayloadSpec& p) noexcept;          // its mass, spring, damper, friction
  // ---- simulator.cpp
  void forward();
  void reset_standing(double yaw, const Eigen::Vector2d& xy);
};

}  // namespace pinnpc::sim
