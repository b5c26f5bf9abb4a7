#pragma once
// Ground reaction forces from the joint efforts — the "Forward dynamics(τ_joint)" step of
// the paper's Algorithm 1 (docs/ident.md). Quasi-static balance of a standing leg:
//   τ_leg + J_Fᵀ F − g_leg(q) = 0   ⇒   F = J_F⁻ᵀ (g_leg − τ_leg)
// F: force of the ground on the robot at the foot (N, world frame; the project's sign:
// stance τ = −J_Fᵀ F); J_F: the measured 3×3 world-frame Jacobian of the foot-sphere centre
// w.r.t. the leg's HAA, HFE, KFE (RobotMeasurement::J_F); τ_leg: measured efforts (N·m | N);
// g_leg: the efforts that hold the leg's own weight (RobotMeasurement::tau_gravity).
// The leg's inertial, Coriolis, armature and joint-damping terms are neglected (a standing
// leg barely moves; docs/ident.md quantifies the error).
#include <array>

#include "common/robot_measurement.hpp"
#include "common/types.hpp"

namespace pinnpc::ident {

struct FootForceSettings {
  bool gravity_compensation = true;  // subtract the legs' own weight g_leg (false: F = −J_F⁻ᵀ τ)
  bool use_contact = true;           // a leg whose contact flag is clear carries no force
  double min_abs_det = 1e-4;         // m², a leg with |det J_F| below this (a singular
                                     // posture) is reported as not carrying force, ≥ 0
  // Throws InputError("", "identification.<field>", "expected …, got …").
  void validate() const;
};

// Per-leg estimated ground reaction forces (world, N) of measurement m and which legs were
// counted (in contact if settings.use_contact, and non-singular). Legs not counted get
// F = 0. Allocation-free, never throws.
struct FootForces {
  std::array<Vec3, kNumLegs> F_W = zero_per_leg<Vec3>();  // N, world, ground on robot
  std::array<bool, kNumLegs> counted{};
  Vec3 sum() const noexcept;  // N, world, Σ F_W
};
void estimate_foot_forces(const RobotMeasurement& m, const FootForceSettings& settings, FootForces& out) noexcept;

}  // namespace pinnpc::ident
