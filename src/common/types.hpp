#pragma once
// Eigen aliases and the fixed dimensions of the quadruped problem (docs/design.md conventions).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

namespace pinnpc {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

inline constexpr int kNumLegs = 4;         // LF, RF, LH, RH
inline constexpr int kJointsPerLeg = 3;    // HAA (hinge x), HFE (hinge y), KFE (slide)
inline constexpr int kNumJoints = 12;
inline constexpr int kStateDim = 12;       // [p, Θ(roll,pitch,yaw), v, ω_W]
inline constexpr int kInputDim = 12;       // ground reaction forces, world, per foot
inline constexpr int kPayloadDim = 4;      // ω = [m_p, p(3)]
inline constexpr double kGravity = 9.81;   // m/s²

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Vec12 = Eigen::Matrix<double, 12, 1>;
using Mat12 = Eigen::Matrix<double, 12, 12>;
using State = Vec12;   // [p_W (3) m, Θ (3) rad ZYX roll-pitch-yaw, v_W (3) m/s, ω_W (3) rad/s]
using Input = Vec12;   // [F_0 .. F_3] N, world frame, force of the ground on the robot
using FootVecs = Vec12;  // r_c: foot positions minus base origin, world frame, m

enum class Leg : int { LF = 0, RF = 1, LH = 2, RH = 3 };
inline constexpr std::array<const char*, 4> kLegNames = {"LF", "RF", "LH", "RH"};
// A leg's joints in order (pinnpc's default joint names are <leg>_<joint>, docs/robots.md).
inline constexpr std::array<const char*, kJointsPerLeg> kLegJointNames = {"HAA", "HFE", "KFE"};

// A per-leg array of zero-initialized Eigen values (std::array{} leaves Eigen types
// uninitialized).
template <class T>
std::array<T, kNumLegs> zero_per_leg() {
  std::array<T, kNumLegs> a;
  a.fill(T::Zero());
  return a;
}

// Index helpers into the 12-vectors above.
namespace sx {
inline constexpr int p = 0, theta = 3, v = 6, w = 9;
}  // namespace sx

}  // namespace pinnpc
