#pragma once
// Payload helpers shared by the controllers that take a payload (cmpc's and acql's oracle
// mass model, opi-pinnpc).
#include "common/types.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_params.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::control {

// Throws InputError("", "payload.mass" | "payload.com_offset", "expected …, got …") unless
// the mass is finite and ≥ 0 and the CoM finite.
void validate_payload(const dynamics::PayloadEstimate& payload);

// m, torso frame: the horizontal displacement of the robot's CoM that `payload` causes,
// m_p (p_CP_B)_xy / (m + m_p) with p_CP_B its CoM from the robot's at robot_com_B — the foothold
// shift that puts the support under the loaded CoM (docs/acql.md). Zero for m_p ≤ 0.
// (robot_mass kg and robot_com_B m, torso frame: the robot without payload).
Vec3 payload_com_shift(double robot_mass, const Vec3& robot_com_B, const dynamics::PayloadEstimate& payload) noexcept;

// The payload as part of the rigid body the model-based controllers predict or plan with
// (IdentifyThenTrotSettings::payload_model; docs/scenarios.md `controller.payload_model`):
// composite: `payload` a solid box of `box_m` (the robot's payload_box: the same assumption as the
// PINN's residual body) welded to the torso at its CoM; paper: none (the paper's SRB terms in ω).
// m_p ≤ 0: no payload body either way.
mpc::HorizonData::PayloadBody payload_body(dynamics::PayloadModel model, const Vec3& box_m,
                                           const dynamics::PayloadEstimate& payload) noexcept;

}  // namespace pinnpc::control
