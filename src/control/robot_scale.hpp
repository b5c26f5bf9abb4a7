#pragma once
// The controllers' defaults on another robot than the one they were tuned on (docs/robots.md).
// Every default in src/control and src/locomotion was tuned on Kirin (models/kirin/kirin.xml:
// 50 kg, legs 3 kg, base 0.38 m, feet 0.08 m outside the HAA axes). On a robot of mass m,
// leg mass m_leg and standing height h, each dimensional default is scaled by the ratio its
// units call for, so that the closed loop is Kirin's in units of that robot:
//
//   forces, force limits, kg thresholds     × m / 50 kg                (mass)
//   force weights (1/N²: R, the NMPC's step weight, the force QP's)  × (50 kg / m)²
//   lengths (apex, depths, step, clamps)     × h / 0.38 m               (length)
//   position and velocity weights (1/m²)     × (0.38 m / h)²
//   moments (N·m), hinge joint gains         × mass · length²  (moment weights: its inverse²)
//   slide joint gains (N/m)                  × mass
//   swing Cartesian gains, swing ff mass     × m_leg / 3 kg             (the leg's own mass)
//   lateral foothold offset                  the robot's standing feet (foot_B, hip_B), to 0.1 mm
//
// Gains in units of acceleration (the pose PID's 1/s², 1/s, 1/s³), times, angles and
// dimensionless gains stay. A revolute knee takes the hinge gains of the HFE where a stand
// gain is per joint type. On Kirin every factor is exactly 1 and every setting is unchanged
// bit for bit.
#include "common/robot_description.hpp"
#include "control/opi_stand_controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "control/stance_force_qp.hpp"
#include "control/stand_controller.hpp"
#include "mpc/settings.hpp"

namespace pinnpc::control {

// Kirin, the robot the defaults were tuned on.
inline constexpr double kTunedRobotMass = 50.0;      // kg
inline constexpr double kTunedRobotLegMass = 3.0;    // kg, each leg
inline constexpr double kTunedRobotHeight = 0.38;    // m, standing base height

struct RobotScale {
  double mass = 1.0;      // m / 50 kg
  double leg_mass = 1.0;  // mean leg mass / 3 kg
  double length = 1.0;    // h / 0.38 m
  KneeType knee = KneeType::prismatic;
  double lateral_offset = 0.08;  // m, mean |foot_B.y| − |hip_B.y| at standing, to 0.1 mm
  // The scale of `robot` (its mass, legs, standing height and feet).
  static RobotScale of(const RobotDescription& robot);
};

void fit_to_robot(LocomotionAssemblySettings& s, const RobotScale& k) noexcept;
void fit_to_robot(mpc::MpcSettings& s, const RobotScale& k) noexcept;
void fit_to_robot(StanceForceQpSettings& s, const RobotScale& k) noexcept;
void fit_to_robot(PosePidSettings& s, const RobotScale& k) noexcept;
void fit_to_robot(StandSettings& s, const RobotScale& k) noexcept;
// The OPI phase: its stand PID and the identifier's thresholds (N·m, kg).
void fit_to_robot(OpiStandSettings& s, const RobotScale& k) noexcept;

}  // namespace pinnpc::control
