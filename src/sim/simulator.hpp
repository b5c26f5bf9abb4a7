#pragma once
// The simulator layer: the Kirin-like robot (models/kirin/kirin.xml) in MuJoCo 2.2.2 at
// 1 kHz, with a payload fixed on the torso whose mass, CoM offset and inertia can be changed at
// run time (optionally with a sliding or sloshing part), scenario events (pushes, payload
// changes) and a RobotMeasurement per tick; and what separates it from a real robot when asked
// (SimSettings: model mismatch, motors and delays, ground friction; SensorNoise: noise and IMU
// biases — docs/robustness.md). This is the only module that includes MuJoCo; this header does
// not (pimpl).
//
// Loop protocol (one control tick):
//   const RobotMeasurement& m = sim.measure();   // state at time t
//   controller.step(m, tau);
//   sim.step(tau);                                // t → t + dt
// measure() runs MuJoCo's position/velocity stages (mj_step1) so that q, q̇ and the
// kinematics are those of time t; step() applies the efforts and integrates (mj_step2).
// Quantities of MuJoCo's acceleration stage (accelerometer, measured actuator effort,
// contact forces) are those of the last integration step, i.e. what acted over [t − dt, t]
// (after reset / set_payload / set_state: those of a static evaluation at t).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "sim/robot_map.hpp"
#include "sim/terrain.hpp"

namespace pinnpc::sim {

struct MujocoView;  // src/sim/mujoco_view.hpp, internal to the module (the renderer's access)

// The payload truth. It is a rigid body welded to the torso; its frame is the torso frame.
struct PayloadSpec {
  double mass_kg = 0.0;              // kg, ≥ 0 (0: no payload; represented exactly)
  Vec3 com_offset_B = Vec3::Zero();  // m, payload CoM in the torso frame (from the torso origin)
  // kg·m², about the payload CoM, torso-frame axes; symmetric positive semi-definite with
  // principal moments satisfying the triangle inequality. Unset: a solid box of the robot's
  // payload box (RobotDescription::payload_box; Kirin's default_payload_box_size()) with mass_kg.
  std::optional<Mat3> inertia;
  // Throws InputError("", "payload.<field>", "expected …, got …").
  void validate() const;
  // `inertia` if set, else the inertia of a default_payload_box_size() box (the simulator uses
  // its robot's payload box instead: RobotDescription::payload_box).
  Mat3 effective_inertia() const;
};

// m: size (x, y, z) of the solid box whose inertia a payload gets by default (0.4 × 0.3 × 0.2).
Vec3 default_payload_box_size();
// kg·m², about the CoM in the box axes: diag(m/12 (y²+z²), m/12 (x²+z²), m/12 (x²+y²)).
Mat3 solid_box_inertia(double mass_kg, const Vec3& size_m);

// A horizontal/vertical push on the torso: force_W applied at the torso body's CoM (the torso
// origin) for t ∈ [time, time + duration).
struct PushEvent {
  double time = 0.0;            // s
  double duration = 0.0;        // s, > 0
  Vec3 force_W = Vec3::Zero();  // N, world frame
};

// The payload becomes `payload` at `time` (state is kept; mass, CoM and inertia change).
struct PayloadEvent {
  double time = 0.0;  // s
  PayloadSpec payload;
};

// The simulated robot differs from the robot the controllers are told of (docs/robustness.md
// "Model mismatch"): description() stays the MJCF's nominal robot, and the measurement's
// kinematics and model terms (feet, Jacobians, tau_gravity, com_robot_B) are computed with the
// nominal model from the measured joints and base — as a real robot computes them from its URDF.
// The simulator integrates the edited model. All zero: the MJCF as it is.
struct ModelMismatch {
  double torso_mass = 0.0;          // relative: the torso body's mass × (1 + this), in [−0.5, 1]
  double leg_mass = 0.0;            // relative: every leg link's mass × (1 + this), in [−0.5, 1]
  double inertia = 0.0;             // relative: every robot body's rotational inertia × (1 + this), in [−0.5, 1]
  Vec3 com_shift_B = Vec3::Zero();  // m: the torso body's CoM moved by this (torso frame), each within ±0.1
  // m per leg (LF, RF, LH, RH): the foot sphere this much further from its shank body's origin,
  // along the line from that origin to the foot (the shank longer), each within ±0.05
  std::array<double, kNumLegs> leg_length_m{};
  // relative per joint: the effort delivered for a command (and the motor's limit) × (1 + this),
  // in [−0.5, 0.5]; the measured effort reads the command (the current with the nominal torque
  // constant), as a real drive's does
  Vec12 motor_strength = Vec12::Zero();
  bool any() const;
  // Throws InputError("", "mismatch.<field>", "expected …, got …").
  void validate() const;
};

// The motors and the control path (docs/robustness.md "Actuators and latency"). All zero: each
// motor delivers the command (clipped to its limit) at once, the measurement is current.
struct ActuatorSpec {
  double lag_s = 0.0;  // s, first-order time constant of the delivered effort, in [0, 0.1]
  // rad/s (hinges) | m/s (slides): the motor's no-load speed — its limit falls linearly from the
  // effort limit at rest to 0 at this speed when speed and effort have the same sign (a motor
  // braking keeps its full limit); 0: no speed limit; else in [0.1, 1000]
  double no_load_speed_hinge = 0.0;
  double no_load_speed_slide = 0.0;
  // Coulomb friction in every joint, as a fraction of that joint's effort limit (MuJoCo's
  // frictionloss, added to the model's), in [0, 0.2]
  double friction = 0.0;
  double damping_scale = 0.0;  // relative: every joint's viscous damping × (1 + this), in [−1, 10]
  int command_delay_ticks = 0;      // the effort commanded at tick k reaches the motor at tick k + this, [0, 50]
  // measure() at tick k gives the sensors and kinematics of tick k − this ([0, 50]); its time t,
  // the truth fields (base pose and twist, contact forces) and the fall check stay current
  int measurement_delay_ticks = 0;
  bool any() const;
  // Throws InputError("", "actuators.<field>", "expected …, got …").
  void validate() const;
};

// A payload part that moves on the torso (docs/robustness.md "Moving payloads"): `fraction` of
// the payload's mass is a point mass on two slide joints (torso x and y) about the payload's CoM,
// within ±range_m (its container's walls, MuJoCo joint limits). slide: it slides on its floor
// with Coulomb friction μ m g; slosh: a liquid-like mass on a spring and damper (natural
// frequency, damping ratio). The payload truth (payload(), identification errors) is the
// static one: its CoM with the moving mass at rest in the middle.
struct PayloadMotion {
  enum class Type { none, slide, slosh } type = Type::none;
  double fraction = 0.5;       // of the payload's mass, in (0, 1]
  double range_m = 0.05;       // m, travel each way in x and y, in (0, 0.3]
  double frequency_hz = 1.5;   // slosh: natural frequency, in [0.2, 20]
  double damping_ratio = 0.1;  // slosh: in [0, 2]
  double friction = 0.1;       // slide: Coulomb coefficient of the mass on its floor, in [0, 1]
  bool moving() const { return type != Type::none; }
  // Throws InputError("", "payload.motion.<field>", "expected …, got …").
  void validate() const;
};

const char* to_string(PayloadMotion::Type type);

struct SimSettings {
  // s, physics step; the model's 0.001 by default. ≤ 0.0025 so that the foot contact time
  // constant (solref 0.005 s) spans at least two steps.
  double timestep = 0.001;
  // true: efforts are clamped to the actuator limits (the model's ctrlrange) before they are
  // applied; false: applied as commanded (for model-ablation runs only).
  bool clamp_torques = true;
  // The ground (sim/terrain.hpp): flat keeps the model's `floor` plane; rough and slope replace
  // it with a height field of the same name and contact settings, built at load.
  TerrainSpec terrain;
  // The foot–ground sliding friction coefficient (set on the floor and every foot geom, MuJoCo
  // taking the larger of a pair's); 0: the model's. Else in [0.05, 3]. RobotDescription::friction
  // (the controllers' friction cone) stays the model's.
  double ground_friction = 0.0;
  ModelMismatch mismatch;
  ActuatorSpec actuators;
  PayloadMotion payload_motion;  // built into the model at load (two slide joints after the legs' in qpos)
  // What the robot map's loader does with a `pinn:` file that is not there (sim/robot_map.hpp):
  // refuse (InputError naming the map), or drop it (`pinnpc adopt`, which replaces the PINN).
  MissingPinn missing_pinn = MissingPinn::refuse;
  // Throws InputError("", "sim.<field>" | "terrain.<field>", "expected …, got …").
  void validate() const;
};

// Sensor noise of the measurement: white Gaussian noise, independent per channel, axis and
// tick, from a generator seeded with `seed` (the same seed gives the same noise sequence).
// A σ of 0 leaves that channel exact. Only the sensor channels below are noisy; the kinematic
// quantities (q, feet, Jacobians, model terms) and the truth fields are never.
// Typical MEMS IMU and QDD drive values are listed in docs/ident.md.
struct SensorNoise {
  unsigned long long seed = 1;    // seed of the noise generator (re-armed by reset_standing)
  double joint_torque = 0.0;      // relative σ of the measured efforts: τ (1 + σ n), ≥ 0
  double joint_velocity = 0.0;    // σ of q̇, rad/s (hinges) | m/s (slides), ≥ 0
  double imu_gyro = 0.0;          // σ of the gyro per axis, rad/s, ≥ 0
  double imu_acc = 0.0;           // σ of the accelerometer per axis, m/s², ≥ 0
  double imu_orientation = 0.0;   // σ per axis of the body-frame rotation vector δθ applied
                                  // to imu_quat (q ⊗ exp(δθ/2)), rad, ≥ 0
  // IMU biases (docs/robustness.md "IMU bias"): a constant per axis drawn N(0, σ²) when the
  // generator is seeded, plus a random walk (σ per √s); the attitude's yaw integrates the gyro's z
  // bias (roll and pitch are held by gravity in an attitude filter, the heading is not).
  double imu_gyro_bias = 0.0;       // σ of the gyro's constant bias per axis, rad/s, ≥ 0
  double imu_acc_bias = 0.0;        // σ of the accelerometer's constant bias per axis, m/s², ≥ 0
  double imu_gyro_bias_walk = 0.0;  // σ of the gyro bias' random walk, rad/s/√s, ≥ 0
  double imu_acc_bias_walk = 0.0;   // σ of the accelerometer bias' random walk, m/s²/√s, ≥ 0
  // Throws InputError("", "noise.<field>", "expected …, got …").
  void validate() const;
};

// Linear and angular momentum of the whole robot (payload included), world frame.
struct Momentum {
  Vec3 linear_W = Vec3::Zero();   // kg·m/s, = total mass × CoM velocity
  Vec3 angular_W = Vec3::Zero();  // kg·m²/s, about the whole-robot CoM
};

// m: a standing keyframe whose lowest foot sphere is further than this above or below the floor
// (plane z = 0) is corrected at load: the base height is shifted to put that foot on the floor
// (RobotDescription::keyframe_height_shift; one line on stderr per model and process). 100× the
// feet's error from keyframe joint angles rounded to 6 digits; Kirin's keyframe is 4e-8 m off.
inline constexpr double kKeyframeClearanceTolerance = 1e-4;

// The floor's contact with one foot, from the simulator (truth, not a sensor: a survey of the
// robot's contact model reads it; controllers never do).
struct FootContactTruth {
  bool touching = false;        // the foot sphere has at least one contact with the floor
  double penetration_m = 0.0;   // m, ≥ 0: depth of the foot's deepest contact (MuJoCo's −dist), 0 if none
  double normal_force_N = 0.0;  // N, ≥ 0: the floor's force on the foot along the contact normal(s)
};

class Simulator {
 public:
  // Loads the MJCF (each Simulator owns its own mjModel/mjData: payload edits change the
  // model). Throws InputError(path, "", "file not found") for a missing file and
  // InputError(path, "", <MuJoCo's message>) if it does not load or lacks the named bodies,
  // joints, actuators, sensors, foot geoms or the "stand" keyframe. The robot is left in the
  // standing pose (reset_standing(0)) with no payload.
  explicit Simulator(const std::string& mjcf_path, const SimSettings& settings = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;
  Simulator(Simulator&&) noexcept;
  Simulator& operator=(Simulator&&) noexcept;

  // Nominal robot parameters computed from the loaded model at the standing pose (payload
  // excluded): masses, whole-robot inertia and CoM, hip positions, limits, q_stand.
  const RobotDescription& description() const;
  const SimSettings& settings() const;

  // Sets the payload truth (validated; throws InputError). Keeps qpos, qvel and time; the
  // total mass, CoM and inertia change immediately (mj_setConst with the state preserved).
  void set_payload(const PayloadSpec& payload);
  const PayloadSpec& payload() const;  // the truth currently in the simulation

  // Standing pose of the "stand" keyframe: base at (xy, stand height), level, heading `yaw`
  // (rad), joints at q_stand, feet touching the floor (a keyframe off by more than
  // kKeyframeClearanceTolerance is shifted: RobotDescription::keyframe_height_shift), zero velocity, t = 0, no applied
  // forces. Keeps the current payload; re-arms all events and re-seeds the sensor noise.
  void reset_standing(double yaw, const Eigen::Vector2d& xy = Eigen::Vector2d::Zero());

  // Scenario events (validated; throws InputError "events[i].<field>"). Replaces earlier ones.
  void set_events(std::vector<PushEvent> pushes, std::vector<PayloadEvent> payload_events);

  // Sensor noise of measure() (validated; throws InputError). Re-seeds the generator.
  void set_sensor_noise(const SensorNoise& noise);
  const SensorNoise& sensor_noise() const;

  // The measurement at the current time (allocation-free; see the loop protocol above).
  // Repeated calls without a step() in between return the same values (noise included).
  const RobotMeasurement& measure();
  // Applies `tau` (N·m | N, joint order of RobotMeasurement; clamped to the limits if
  // settings().clamp_torques), due payload events and active pushes, then integrates one step.
  // A non-finite effort is applied as 0 (MuJoCo would otherwise reset its state).
  // Allocation-free and non-throwing (payload events are validated in set_events).
  void step(const Vec12& tau) noexcept;

  double time() const;        // s
  double timestep() const;    // s
  double total_mass() const;  // kg, robot + payload
  // m, whole-robot CoM (payload included), world, at the last position evaluation
  // (measure(), reset, set_state, set_payload).
  Vec3 com_W() const;
  Momentum momentum();        // at the current state (runs the velocity stage if needed)
  // m, max over the current foot–floor contacts of the penetration depth (0 if none), at the
  // last position evaluation (measure(), reset, set_state, set_payload).
  double max_foot_penetration() const;
  // Per leg (LF, RF, LH, RH): the contacts of the last position evaluation (penetration; after
  // step(): those the step's constraint solve used) and the normal force of the last constraint
  // solve (after step(); after reset / set_state / set_payload: a static evaluation). Read right
  // after step() both belong to the same solve.
  std::array<FootContactTruth, kNumLegs> foot_contacts() const;
  // The ground the simulator was built with, and its height (m) at world (x, y): 0 on flat
  // ground; the terrain's height map otherwise (Terrain::height, allocation-free). The fall
  // check measures the base height above it.
  const Terrain& terrain() const;
  double ground_height(double x, double y) const noexcept;
  // m, the height of the physics' own floor surface at (x, y), by a vertical ray cast onto the
  // floor geom (MuJoCo's plane or its triangulated height field): for tests of the terrain;
  // NaN where the ray misses the floor (beyond the terrain's extent).
  double ray_ground_height(double x, double y) const;
  // Whether the torso box touches the floor (a fall).
  bool torso_contact() const;
  // Whether MuJoCo met a non-finite or diverging state since the last reset (it then resets
  // its data to the model's qpos0, so a run that diverged is invalid).
  bool diverged() const;

  // Raw state (MuJoCo layout: qpos 19 = base position, quaternion w x y z, 12 joints;
  // qvel 18 = base linear velocity (world), angular velocity (body), 12 joints; with a moving
  // payload part (SimSettings::payload_motion) its x and y slide joints follow: 21 and 20) for
  // tests and checkpointing. set_state re-evaluates the model at the new state (mj_forward).
  VecX qpos() const;
  VecX qvel() const;
  void set_state(const VecX& qpos, const VecX& qvel);

 private:
  friend MujocoView mujoco_view(const Simulator& sim);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pinnpc::sim
