#pragma once
// Payload helpers shared by the controllers that take a payload (cmpc's and acql's oracle
// mass model, opi-pinnpc).
#include "common/types.hpp"
#include "dynamics/srb_params.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::control {

// Throws InputError("", "payload.mass" | "payload.com_offset", "expected …, got …") unless
// mass_kg is finite and ≥ 0 and com_offset_B finite.
void validate_payload(double mass_kg, const Vec3& com_offset_B);

// m, torso frame: the horizontal displacement of the robot's CoM that a payload of m_p kg at
// r_p_B (torso frame, from the base origin) causes, m_p (r_p − com_B)_xy / (m + m_p) — the
// foothold shift that puts the support under the loaded CoM (docs/acql.md). Zero for m_p ≤ 0.
// (robot_mass kg and robot_com_B m, torso frame: the robot without payload).
Vec3 payload_com_shift(double robot_mass, const Vec3& robot_com_B, double m_p, const Vec3& r_p_B) noexcept;

// The payload as part of the rigid body the model-based controllers predict or plan with
// (IdentifyThenTrotSettings::payload_model; docs/scenarios.md `controller.payload_model`):
// composite: the payload of m_p kg at r_p_B (m, torso frame, from the torso origin) a solid box of
// `box_m` (the robot's payload_box: the same assumption as the PINN's residual body) welded to the
// torso; paper: none (the paper's SRB terms in ω). m_p ≤ 0: no payload body either way.
mpc::HorizonData::PayloadBody payload_body(dynamics::PayloadModel model, const Vec3& box_m, double m_p,
                                           const Vec3& r_p_B) noexcept;

}  // namespace pinnpc::control
