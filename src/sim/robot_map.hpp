#pragma once
// Which parts of an MJCF model are the torso, the IMU, the legs and the feet (docs/robots.md).
// A model that uses pinnpc's names needs no file; any other quadruped maps its names in
// `<model stem>.robot.yaml` beside the MJCF (e.g. models/revolute/revolute.robot.yaml), which
// also holds the robot's per-robot settings (the payload mass bound). Every key is optional:
//
//   torso: torso          # body with the free joint (first in qpos)
//   payload: payload      # body, child of the torso, no joint (the simulator sets its mass)
//   imu: imu              # site carrying a framequat, a gyro and an accelerometer sensor
//   floor: floor          # the ground geom (a plane at the origin)
//   keyframe: stand       # keyframe of the standing posture
//   legs:                 # each of LF, RF, LH, RH; a leg not listed keeps the default names
//     LF: {joints: [LF_HAA, LF_HFE, LF_KFE], foot: LF_foot}
//   payload_mass_max: 225 # kg, the largest payload a scenario may put on the robot
//   payload_box: [0.4, 0.3, 0.2]  # m, the solid box whose inertia a payload gets by default
//   tuned_gains:          # the controllers' gain multipliers tuned on this robot (scripts/tune.py
//     acql: {kd: 4}       # --robot), on top of its fitted defaults; per controller variant (the
//                         # controller registry's, `pinnpc controllers`; checked by the scenario
//                         # parser), per multiplier of control::GainMultipliers (q_pose, q_twist,
//                         # r, kp, kd, ki, omega_c, a_m, qp_force, qp_moment, qp_reg)
//   pinn: robot.pinn.h5   # the robot's PINN (relative to the map's folder, or absolute): the
//                         # model of opi-pinnpc when a scenario names none (`pinnpc adopt` writes it)
//   estimator:            # the Kalman filter's calibration on this robot (common/
//     foot_stiffness: 4.1e5   # estimator_calibration.hpp, docs/estimator.md); each key replaces
//     meas_foot_height: 0.003 # the filter's code default of the same name (N/m, m, m/s, m/√s …)
//                         # for this robot: foot_stiffness, foot_compression_offset,
//                         # rolling_compression_fraction,
//                         # process_position, process_velocity, process_foot_stance,
//                         # meas_foot_position, meas_foot_velocity, meas_foot_height,
//                         # trust_ramp_time, foot_creep_rate, process_attitude, meas_attitude
//
// Defaults: the names above, legs <L>_HAA, <L>_HFE, <L>_KFE and <L>_foot (L ∈ LF, RF, LH,
// RH), payload_mass_max = kDefaultPayloadRatio × the robot's mass, payload_box Kirin's
// 0.4 × 0.3 × 0.2 m (sim::default_payload_box_size()).
#include <array>
#include <map>
#include <optional>
#include <string>

#include "common/estimator_calibration.hpp"
#include "common/types.hpp"

namespace pinnpc::sim {

// Payload bound of a robot whose map does not set one, per kg of robot (Kirin: 225 kg / 50 kg).
inline constexpr double kDefaultPayloadRatio = 4.5;

struct LegNames {
  std::array<std::string, kJointsPerLeg> joints;  // HAA (hinge), HFE (hinge), KFE (hinge | slide)
  std::string foot;                               // sphere geom on the KFE joint's body or below it
};

struct RobotMap {
  std::string file;  // the map file read ("" when the model has none)
  std::string torso = "torso", payload = "payload", imu = "imu", floor = "floor", keyframe = "stand";
  std::array<LegNames, kNumLegs> legs;
  std::optional<double> payload_mass_max;  // kg, > 0
  std::optional<Vec3> payload_box;         // m, each > 0
  std::map<std::string, std::map<std::string, double>> tuned_gains;  // variant → multiplier → value > 0
  std::string pinn;  // the robot's PINN file as resolved (absolute); "" when the map names none
  EstimatorCalibration estimator;  // the filter's calibration (each set field within its key's range)

  RobotMap();
  // Every key compared (names, legs, payload settings, tuned_gains, estimator, pinn); `file` (where
  // the map was read from) is not.
  bool operator==(const RobotMap& other) const;
};

// `<dir>/<stem>.robot.yaml` for the MJCF `<dir>/<stem>.xml`.
std::string robot_map_path(const std::string& mjcf_path);
// What load_robot_map does with a `pinn:` file that does not exist: refuse it (InputError), or
// drop it (map.pinn empty: `pinnpc adopt` replaces the PINN of a copied robot folder anyway).
enum class MissingPinn { refuse, drop };
// The map of the MJCF at mjcf_path: its map file if there is one, else the defaults. A bad
// key or value throws InputError(map file, key, "expected …, got …"); unknown keys too.
RobotMap load_robot_map(const std::string& mjcf_path, MissingPinn missing = MissingPinn::refuse);
// Writes `map` as a robot map YAML file at `path` (normally robot_map_path(the MJCF)), replacing
// any file there atomically (a temporary file beside it, then a rename: a reader sees the old
// map or the new one, never a partial one). Every key is written, the names and legs included
// (defaults too), numbers with enough digits to read back exactly: load_robot_map of the MJCF
// beside `path` returns a map == `map`. Comments of an older file are not kept. map.file is
// ignored. Throws std::runtime_error if the file cannot be written; InputError(path, key, …) for
// a map that load_robot_map would refuse (an empty name, a value out of its key's range).
void save_robot_map(const RobotMap& map, const std::string& path);

}  // namespace pinnpc::sim
