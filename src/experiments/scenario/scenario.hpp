#pragma once
// Scenario files (YAML), docs/design.md "Contracts": every key shown there parses and is
// validated; unknown keys are an error naming the file and the key.
#include <optional>
#include <string>

#include <vector>

#include "common/robot_description.hpp"
#include "common/types.hpp"
#include "common/yaml_util.hpp"
#include "control/gain_multipliers.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "ident/payload_identifier.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "mpc/online_residual.hpp"
#include "mpc/settings.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

// Payload truth placed on the torso (the simulator's; controllers must estimate it).
struct PayloadConfig {
  double mass_kg = 0.0;                  // [0, 225] kg
  Vec3 com_offset_B = Vec3::Zero();      // m, torso frame
  std::optional<Vec3> box_size;          // m, solid box whose inertia the payload gets (default in sim)
  // A part that moves on the torso (`motion:`, the scenario's payload only: it is built into the
  // model at the start; docs/robustness.md "Moving payloads").
  sim::PayloadMotion motion;
};

// Controller choice and its options. `name` is a controller of the registry
// (experiments/scenario/controller_registry.hpp: `pinnpc controllers` lists them with their options).
struct ControllerConfig {
  std::string name = controller_name(ControllerId::stand);
  // What the controller's model knows of the payload (control::PayloadKnowledge): nominal
  // (robot only; the payload is unknown), identified (the OPI phase, then ω̂) or true (the
  // simulator's payload, an oracle for comparisons). Each controller's options and default are
  // its registry entry's (ControllerEntry::mass_models, default_mass_model).
  using MassModel = experiments::MassModel;
  MassModel mass_model = MassModel::Nominal;
  // opi-pinnpc only: the NMPC's predictor (pinn | srb-rk4), the PINN model file (resolved
  // like `robot`; default the robot map's `pinn`, else models/pinn/kirin-default.h5) and the MPC's proximal step weight
  // (default: the tuned value of the predictor, control::default_opi_pinnpc_settings).
  std::string predictor = "pinn";
  // cmpc, opi-pinnpc, l1-mpc: the MPC's QP path (mpc::MpcSettings::qp_backend, `qp_backend:
  // sparse | condensed`); unset: the controllers' default (condensed, mpc::default_controller_mpc_settings).
  std::optional<mpc::QpBackend> qp_backend;
  // cmpc, opi-pinnpc, l1-mpc: the wall-time budget of one QP solve, ms (> 0;
  // mpc::MpcSettings::qp.time_limit, `mpc_time_limit_ms:`); a solve that runs out falls back to the
  // last plan shifted (metrics.json mpc_solves.time_limit). Unset: no limit.
  std::optional<double> mpc_time_limit_ms;
  // cmpc, opi-pinnpc, l1-mpc: the QP's stopping tolerance (mpc::MpcSettings::qp.eps_abs and eps_rel
  // both, `mpc_tolerance:`, in [1e-9, 0.1]; both QP paths). Unset: the MPC's 1e-3.
  std::optional<double> mpc_tolerance;
  // Every trotting controller: the friction coefficient its friction pyramid assumes (the MPC's
  // and the force QP's mu, each |f_x|, |f_y| ≤ μ f_z), in [0.05, 2]; unset: its default 0.6
  // (docs/robustness.md "Ground friction").
  std::optional<double> friction;
  std::string model = "models/pinn/kirin-default.h5";
  std::optional<double> step_weight;
  // opi-pinnpc with predictor pinn: the Jacobians of the NMPC's affine models (mpc::JacobianSource):
  // network | rigid_body. Default: rigid_body for a residual model, network for a direct one.
  std::optional<std::string> jacobians;
  // opi-pinnpc with predictor pinn and rigid_body Jacobians: the arithmetic of the network's
  // batched forward pass (pinn::Precision): float64 (default) | float32.
  std::string precision = "float64";
  // opi-pinnpc only: SQP iterations per MPC update (1: the real-time iteration), in [1, 10].
  int sqp_iterations = 1;
  // opi-pinnpc only: the composite's parts (control::Composite): nmpc | nmpc+qp | nmpc+pid+qp.
  std::string composite = "nmpc+pid+qp";
  // opi-pinnpc only: what the composite's PID tracks (control::PidTarget): reference | plan.
  std::string pid_target = "plan";
  // acql only: its update law (control::AcqlUpdateLaw): paper (ACQL's published recursive law,
  // concurrent with the stand and the trot; the default) | opi-phase (the OPI standing phase,
  // then ω̂).
  std::string update_law = "paper";
  // opi-pinnpc only: online adaptation of the NMPC's model (control::Adaptation): none | rls,
  // `adaptation: rls` or `adaptation: {type: rls, features, length_scale, forgetting, …}` with
  // mpc::OnlineResidualSettings' fields (docs/scenarios.md).
  std::string adaptation = "none";
  mpc::OnlineResidualSettings residual;
  // cmpc, acql, opi-pinnpc: how the rigid-body model carries the payload
  // (IdentifyThenTrotSettings::payload_model): paper | composite (robot + payload one rigid body,
  // the payload a box of the robot's payload_box, as the PINN's residual body) — the convex MPC's
  // and the srb-rk4 NMPC's model, and acql's and opi-pinnpc's desired wrench (with predictor pinn
  // the NMPC's model is the PINN file's). Unset: the controller's default.
  std::optional<std::string> payload_model;
  // Multipliers (> 0) of the controller's default gains, for tuning (docs/tuning.md): the MPC
  // weights of the pose (p, Θ) and twist (v, ω) rows of Q and of R (cmpc, opi-pinnpc, l1-mpc),
  // the pose PID's proportional, derivative and integral gains (acql, opi-pinnpc), and the L1
  // adaptation's filter cut-offs and predictor poles (l1-mpc), the stance-force QP's force and
  // moment weights and regularization (acql).
  control::GainMultipliers gains;
};

// The scenario's `identification:` block; the defaults are the identifier's own
// (ident::IdentificationSettings).
struct IdentificationConfig {
  bool enabled = true;       // run the identification phase before the trot
  double max_time = ident::IdentificationSettings{}.max_time;  // s, longest identification phase
  bool continuous = false;   // keep estimating during the trot
  double e_threshold = ident::IdentificationSettings{}.e_threshold;  // N·m, settled when the residual moment error is below this
};

// `identification.max_time` of a scenario or a datagen config: s, in [0.1, 60] (the phase needs
// some of its 1 kHz estimates); `fallback` when absent. Throws InputError naming the file and key.
double parse_identification_max_time(const ConfigNode& identification, double fallback);

// Sensor noise of the simulated measurement (white Gaussian, per tick; docs/ident.md lists
// typical values). All σ default to 0 (no noise).
struct NoiseConfig {
  int seed = 1;                  // seed of the noise generator (default: the scenario's seed)
  double joint_torque = 0.0;     // relative σ of the measured joint efforts (0.02 = 2 %)
  double joint_velocity = 0.0;   // σ of q̇, rad/s (hinges) | m/s (knees)
  double imu_gyro = 0.0;         // σ of the gyro per axis, rad/s
  double imu_acc = 0.0;          // σ of the accelerometer per axis, m/s²
  double imu_orientation = 0.0;  // σ of the IMU attitude per axis, rad
  // IMU biases (sim::SensorNoise): σ of the constant per axis and of its random walk per √s
  double imu_gyro_bias = 0.0, imu_acc_bias = 0.0;            // rad/s, m/s²
  double imu_gyro_bias_walk = 0.0, imu_acc_bias_walk = 0.0;  // rad/s/√s, m/s²/√s
};

struct ReferenceConfig {
  double speed = 0.2;        // m/s, forward along the initial heading
  double height = 0.38;      // m, base height (parse_scenario: the robot's standing height unless given)
  double pitch = -0.05;      // rad
  double roll = 0.0;         // rad
  double yaw = 2.95;         // rad, initial heading (the robot starts with this yaw)
  double ramp_time = 0.0;    // s, the speed ramps linearly from 0 over this time at the trot start (0: a step, the paper)
  // New speed commands during the trot (s after its start, m/s; datagen's in-episode
  // excitation, not a scenario-file key). Empty: the one speed above.
  std::vector<locomotion::SpeedChange> speed_changes;
};

struct GaitConfig {
  std::string type = "trot";  // stand | trot | pace | bound | walk (locomotion::gait_type_from_string)
  double period = 0.4;        // s; default per gait (locomotion::default_gait_settings)
  double duty = 0.5;          // stance fraction; default per gait
};

struct PushEventConfig {
  double time = 0.0;          // s
  double duration = 0.0;      // s
  Vec3 force_W = Vec3::Zero();  // N, world, at the torso
};

struct PayloadEventConfig {
  double time = 0.0;          // s
  PayloadConfig payload;      // the new payload from `time` on
};

// The ground (docs/scenarios.md "Terrain", sim/terrain.hpp); the controllers are not told it.
struct TerrainConfig {
  std::string type = "flat";  // flat | rough | slope
  double height = 0.0;        // rough: m, peak-to-peak bound, in (0, 0.1]
  int seed = 1;               // rough: seed of the bumps (default: the scenario's seed)
  double angle = 0.0;         // slope: rad, in [−0.3, 0.3], rising along the initial heading
  double friction = 0.0;      // any type: the foot–ground friction coefficient (sim::SimSettings::ground_friction); 0: the model's
};

// s: the longest `duration` a scenario takes.
inline constexpr double kMaxScenarioDuration = 3600.0;

struct Scenario {
  std::string file;           // the YAML it was read from
  std::string robot;          // MJCF path as resolved (exists)
  ControllerConfig controller;
  double duration = 10.0;     // s, total, identification included
  int seed = 1;
  PayloadConfig payload;
  IdentificationConfig identification;
  // The trotting controllers' base state estimator: kf (the kinematic-inertial Kalman filter,
  // IMU + leg kinematics; docs/estimator.md; the default: within 1.3× the ground truth's tracking) |
  // ground_truth (the simulator's base truth).
  std::string estimator = "kf";
  NoiseConfig noise;
  ReferenceConfig reference;
  GaitConfig gait;
  std::vector<PushEventConfig> pushes;
  std::vector<PayloadEventConfig> payload_events;
  TerrainConfig terrain;
  // The gap to a real robot (docs/robustness.md): `profile: ideal | realistic` sets the defaults
  // of `actuators` and `noise` (realistic_profile()); `mismatch` and `actuators` as given.
  std::string profile = "ideal";
  sim::ModelMismatch mismatch;
  sim::ActuatorSpec actuators;
};

// The `realistic` profile's values (docs/robustness.md "The realistic profile"): the motors'
// lag, speed limit and friction, a one-tick delay each way, docs/ident.md's sensor noise and
// IMU biases. `ideal` is all zero (the paper's setting).
struct RealismProfile {
  sim::ActuatorSpec actuators;
  NoiseConfig noise;
};
RealismProfile realism_profile(const std::string& name);  // ideal | realistic (else std::invalid_argument)

// `mismatch:`, `actuators:` (starting from `base`) and `payload.motion:` mappings of a scenario
// (docs/robustness.md); throw InputError naming the file and the key.
sim::ModelMismatch parse_mismatch(const ConfigNode& n);
sim::ActuatorSpec parse_actuators(const ConfigNode& n, const sim::ActuatorSpec& base);
sim::PayloadMotion parse_payload_motion(const ConfigNode& n);

inline constexpr double kMaxPayloadKg = 225.0;  // Kirin's rated maximum (its robot's payload_mass_max)

// The robot's description as the simulator reads it from the MJCF at `robot` (and its robot
// map): the robot-dependent scenario defaults and bounds (reference height, payload bound)
// come from it. Loaded once per path and process. Throws InputError(robot, …).
const RobotDescription& robot_description(const std::string& robot);

// Reads and validates a scenario file; throws InputError("FILE", "key", "expected …, got …").
// A relative `robot` path is resolved against the working directory, then against the
// scenario file's directory and its parents (so scenarios work from the repo root and
// from their own folder).
Scenario load_scenario(const std::string& file);
Scenario parse_scenario(const ConfigNode& root);
// A `gait:` mapping {type, period, duty} (a scenario's, a datagen config's): each gait's own
// period and duty unless given (locomotion::default_gait_settings), the duty at least the gait's
// minimum. Throws InputError naming the file and key.
GaitConfig parse_gait_config(const ConfigNode& g);
// The parts of a scenario that other files embed (campaigns, docs/reproduce.md): a
// `controller:` value (a name or a mapping; errors name the node's path, e.g. "controller.name",
// and a relative model path is resolved like `robot`, against the node's file) and a `payload:`
// mapping. Both throw InputError as parse_scenario does. `robot_model`: the robot's PINN
// (RobotDescription::pinn_model, absolute), opi-pinnpc's model when the value names none; ""
// keeps models/pinn/kirin-default.h5.
ControllerConfig parse_controller(const ConfigNode& value, const std::string& robot_model = "");
PayloadConfig parse_payload(const ConfigNode& payload, double max_mass_kg = kMaxPayloadKg);
// A `terrain:` mapping (docs/scenarios.md "Terrain"); `default_seed` is the rough terrain's seed
// when it names none (the scenario's seed).
TerrainConfig parse_terrain(const ConfigNode& terrain, int default_seed);

const char* to_string(ControllerConfig::MassModel m);

}  // namespace pinnpc::experiments
