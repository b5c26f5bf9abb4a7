#pragma once
// Rotations with the ZYX Euler convention of docs/design.md: Θ = (roll φ, pitch θ, yaw ψ),
// R = Rz(ψ) Ry(θ) Rx(φ) maps body vectors to world.
#include "common/types.hpp"

namespace pinnpc {

// R_WB from Θ = (roll, pitch, yaw).
Mat3 rotation_from_rpy(const Vec3& rpy);
// Θ = (roll, pitch, yaw) from R_WB; pitch in [-π/2, π/2].
Vec3 rpy_from_rotation(const Mat3& R);
Vec3 rpy_from_quat(const Quat& q);
// E(Θ) with ω_W = E(Θ) Θ̇ (world angular velocity from Euler rates).
Mat3 euler_rate_to_omega_world(const Vec3& rpy);
// E(Θ)⁻¹: Θ̇ = E(Θ)⁻¹ ω_W. Singular at pitch = ±π/2.
Mat3 omega_world_to_euler_rate(const Vec3& rpy);
// Skew-symmetric matrix [a]× with [a]× b = a × b.
Mat3 skew(const Vec3& a);
// Wrap an angle to (-π, π].
double wrap_angle(double a);
Vec3 wrap_angles(const Vec3& a);

}  // namespace pinnpc
