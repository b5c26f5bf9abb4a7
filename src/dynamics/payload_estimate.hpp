#pragma once
// The payload a controller knows — identified (ident::PayloadIdentifier::estimate()), the
// oracle's, or none — as one value from the identifier through the payload phase, the
// controllers and the MPC's predictors to the PINN's payload inputs (docs/ident.md "The payload
// estimate").
//
// Points: B the torso frame origin, C the robot's nominal CoM (RobotDescription::com_B =
// SrbParams::com_B, p_BC_B), P the payload's CoM. The estimate holds p_BP_B; the offset from the
// robot's CoM, p_CP_B = p_BP_B − p_BC_B, and the moment of the payload's weight about C,
//   τ_p,W = (R_WB p_CP_B) × (−m_p g e_z),
// are derived here, once (the SRB model's ω = [m_p, p], p = I_W⁻¹ τ_p,W:
// dynamics::SrbModel::payload_params).
#include "common/types.hpp"

namespace pinnpc::dynamics {

struct PayloadEstimate {
  double mass_kg = 0.0;        // kg, m_p (0: no payload)
  Vec3 p_BP_B = Vec3::Zero();  // m, the payload's CoM from the torso origin, torso frame

  // m, torso frame: the payload's CoM from the robot's CoM C at p_BC_B (m, torso frame).
  Vec3 p_CP_B(const Vec3& p_BC_B) const noexcept { return p_BP_B - p_BC_B; }
  // N·m, world: the moment of the payload's weight about the robot's CoM C (at p_BC_B, m, torso
  // frame) at the attitude R_WB, (R_WB p_CP_B) × (−m_p g e_z).
  Vec3 gravity_moment_W(const Mat3& R_WB, const Vec3& p_BC_B, double gravity = kGravity) const noexcept {
    return (R_WB * p_CP_B(p_BC_B)).cross(Vec3(0.0, 0.0, -mass_kg * gravity));
  }
  bool operator==(const PayloadEstimate& o) const noexcept { return mass_kg == o.mass_kg && p_BP_B == o.p_BP_B; }
  bool operator!=(const PayloadEstimate& o) const noexcept { return !(*this == o); }
};

}  // namespace pinnpc::dynamics
