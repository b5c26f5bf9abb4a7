#pragma once
// What the robot's hardware layer gives a controller each 1 kHz tick. Controllers see only
// this struct (never MuJoCo). Fields marked "truth" are the simulator's ground truth: the
// ground-truth state estimator may read the base pose/twist; contact forces are for
// evaluation only and no controller or estimator may use them.
#include "common/types.hpp"

namespace pinnpc {

struct RobotMeasurement {
  double t = 0.0;  // s, simulation time

  // Joints, order LF(HAA,HFE,KFE), RF, LH, RH. Hinges in rad, slides in m.
  Vec12 q = Vec12::Zero();    // rad | m
  Vec12 qd = Vec12::Zero();   // rad/s | m/s
  Vec12 tau = Vec12::Zero();  // N·m | N, measured actuator effort (what was applied, read with the nominal torque constant: docs/robustness.md)

  // IMU on the torso (body frame of the IMU site = torso frame).
  Quat imu_quat = Quat::Identity();  // orientation R_WB
  Vec3 imu_gyro = Vec3::Zero();      // rad/s, body frame
  Vec3 imu_acc = Vec3::Zero();       // m/s², body frame, specific force (a − g)

  // Base (torso frame origin), truth.
  Vec3 p_WB = Vec3::Zero();          // m, world
  Quat quat_WB = Quat::Identity();   // R_WB
  Vec3 v_WB = Vec3::Zero();          // m/s, world
  Vec3 omega_W = Vec3::Zero();       // rad/s, world
  Vec3 omega_B = Vec3::Zero();       // rad/s, body

  // Feet (kinematics: what a robot computes from q and the IMU).
  std::array<Vec3, kNumLegs> p_WF = zero_per_leg<Vec3>();  // m, foot sphere centre, world
  std::array<Vec3, kNumLegs> v_WF = zero_per_leg<Vec3>();  // m/s, foot velocity, world
  // 3×3 Jacobian of the foot position (world frame) w.r.t. the leg's own three joints,
  // at fixed base: v_WF = J · q̇_leg + (base motion terms).
  std::array<Mat3, kNumLegs> J_F = zero_per_leg<Mat3>();
  // Leg kinematics alone (joint encoders, no base state): foot sphere centre minus the torso
  // origin, torso frame, r_BF = f(q_leg), m; and its Jacobian w.r.t. the leg's own three joints,
  // torso frame, so that the foot velocity relative to the torso, torso frame, is J_BF · q̇_leg.
  std::array<Vec3, kNumLegs> r_BF_B = zero_per_leg<Vec3>();
  std::array<Mat3, kNumLegs> J_BF_B = zero_per_leg<Mat3>();

  // Robot model terms (what a robot computes from its URDF, q and the IMU attitude).
  // Joint efforts that hold the legs' own weight at the current q and attitude, each leg as
  // if its foot were free: g_leg = −Σ_b m_b J_bᵀ g_W over the leg's links b (J_b: Jacobian of
  // the link CoM w.r.t. the leg's joints, world; g_W = (0, 0, −g)). N·m | N, joint order of q.
  Vec12 tau_gravity = Vec12::Zero();
  // m, CoM of the whole robot (payload excluded) at the current q, minus the torso origin,
  // torso frame.
  Vec3 com_robot_B = Vec3::Zero();

  // Contact (a foot switch on a real robot).
  std::array<bool, kNumLegs> contact{};
  // Truth, evaluation only: contact force of the ground on each foot, world frame, N.
  std::array<Vec3, kNumLegs> F_contact_W = zero_per_leg<Vec3>();
};

}  // namespace pinnpc
