#pragma once
// The robot's nominal parameters as a controller knows them (what a robot's URDF/spec sheet
// gives). Filled by the simulator layer from the loaded model; controllers receive it and
// never see MuJoCo. Payload excluded.
#include <map>
#include <string>

#include "common/estimator_calibration.hpp"
#include "common/types.hpp"

namespace pinnpc {

// The knee joints (KFE): hinges (rad, N·m) or slides along the shank (m, N).
enum class KneeType { prismatic, revolute };

struct RobotDescription {
  std::string model_file;               // the MJCF it was read from
  std::string map_file;                 // its robot map (sim/robot_map.hpp), "" for none
  double mass_total = 0.0;              // kg, whole robot without payload
  double mass_torso = 0.0;              // kg
  std::array<double, kNumLegs> mass_leg{};  // kg, each leg's links
  Mat3 inertia_B = Mat3::Identity();    // kg·m², whole robot about its CoM, standing, torso frame
  Vec3 com_B = Vec3::Zero();            // m, whole-robot CoM at standing, torso frame
  std::array<Vec3, kNumLegs> hip_B = zero_per_leg<Vec3>();   // m, HAA joint origin in torso frame
  std::array<Vec3, kNumLegs> foot_B = zero_per_leg<Vec3>();  // m, foot sphere centre at q_stand, torso frame
  double stand_height = 0.38;           // m, base (torso origin) height when standing (feet on the floor)
  // m, signed: the lowest foot sphere's bottom above the floor (the plane z = 0) in the MJCF's
  // standing keyframe as written (negative: below it). Beyond sim::kKeyframeClearanceTolerance
  // the simulator stands the robot on its feet instead (keyframe_height_shift) and says so.
  double keyframe_foot_clearance = 0.0;
  double keyframe_height_shift = 0.0;   // m, added to the keyframe's base height (0: the keyframe as written)
  double foot_radius = 0.0;             // m
  Vec12 q_stand = Vec12::Zero();        // standing joint posture (rad | m)
  Vec12 q_min = Vec12::Zero();          // joint range lower limits
  Vec12 q_max = Vec12::Zero();          // joint range upper limits
  Vec12 effort_limit = Vec12::Zero();   // |τ| limits, N·m | N
  double friction = 0.8;                // foot–floor friction coefficient in the model
  KneeType knee = KneeType::prismatic;  // every leg's KFE
  double payload_mass_max = 225.0;      // kg, the largest payload a scenario may load (robot map)
  Vec3 payload_box = Vec3(0.4, 0.3, 0.2);  // m, the solid box a payload's default inertia is of (robot map)
  // The controllers' gain multipliers tuned on this robot (robot map `tuned_gains`): controller
  // variant (a name of experiments' controller registry) → multiplier name → value.
  std::map<std::string, std::map<std::string, double>> tuned_gains;
  // The robot's PINN (robot map `pinn`, absolute path): opi-pinnpc's model when a scenario names
  // none; "" when the map names none (then models/pinn/kirin-default.h5).
  std::string pinn_model;
  // The filter's calibration for this robot (robot map `estimator:`; empty: the code defaults).
  EstimatorCalibration estimator;
};

// m: a run that does not fall but whose largest position error from its reference exceeds this
// has lost tracking (a run's metrics.json `lost_tracking`, the campaigns' counts, trials'
// `lost_tracking` default): 0.1 m at Kirin's 0.38 m standing height, scaled with the robot's —
// above the 77 mm worst of a run that tracked in session 22's trials, below the 133 mm least of
// the runs that lost it (docs/trials.md). The fall criteria look at the base's height and attitude
// only: a robot that wanders off upright is not a fall.
inline double default_lost_tracking_m(const RobotDescription& robot) { return 0.1 * (robot.stand_height / 0.38); }
// The rule itself: a run lost tracking when it did not fall and its largest position error (m)
// exceeds the threshold (m).
inline bool lost_tracking(bool fell, double max_position_error_m, double threshold_m) {
  return !fell && max_position_error_m > threshold_m;
}

}  // namespace pinnpc
