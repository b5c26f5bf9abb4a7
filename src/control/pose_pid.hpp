#pragma once
// PID feedback on the base pose, shared by `acql` (its whole feedback law) and `opi-pinnpc`
// (the PID part of its composite controller) — docs/acql.md:
//   a   = Kp e_p + Kd e_v + Ki ∫ e_p                       world axes, e_p = p_ref − p, e_v = v_ref − v
//   α_B = Kp_R e_R + Kd_R e_ω + Ki_R ∫ e_R                 torso axes, e_R = log(R_ref Rᵀ) in the torso
//                                                           frame, e_ω = Rᵀ (ω_ref − ω)
// with the integrals clamped per axis. Allocation-free, non-throwing after construction.
#include <string>

#include "common/types.hpp"

namespace pinnpc::control {

struct PosePidSettings {
  Vec3 kp_position = Vec3(100.0, 100.0, 400.0);     // 1/s², per world axis, ≥ 0
  Vec3 kd_position = Vec3(20.0, 20.0, 40.0);        // 1/s, per world axis, ≥ 0
  Vec3 ki_position = Vec3(20.0, 20.0, 400.0);       // 1/s³, per world axis, ≥ 0
  Vec3 kp_orientation = Vec3(400.0, 400.0, 100.0);  // 1/s², per torso axis (roll, pitch, yaw), ≥ 0
  Vec3 kd_orientation = Vec3(40.0, 40.0, 20.0);     // 1/s, per torso axis, ≥ 0
  Vec3 ki_orientation = Vec3(200.0, 200.0, 0.0);    // 1/s³, per torso axis, ≥ 0
  Vec3 integral_limit_position = Vec3(0.05, 0.05, 0.05);     // m·s, |∫ e_p| clamp, ≥ 0
  Vec3 integral_limit_orientation = Vec3(0.05, 0.05, 0.05);  // rad·s, |∫ e_R| clamp, ≥ 0
  // Throws InputError(source, "<field>[i]", "expected a finite value ≥ 0, got …").
  void validate(const std::string& source) const;
};

class PosePid {
 public:
  explicit PosePid(const PosePidSettings& settings) : s_(settings) {}
  void reset() noexcept;
  // The desired linear acceleration a (world, m/s²) and angular acceleration α (torso frame,
  // rad/s²) for the state x and reference x_ref, integrating over dt (s, ≥ 0).
  void update(const State& x, const State& x_ref, double dt, Vec3& a_W, Vec3& alpha_B) noexcept;
  const PosePidSettings& settings() const noexcept { return s_; }

 private:
  PosePidSettings s_;
  Vec3 int_p_ = Vec3::Zero(), int_R_ = Vec3::Zero();
};

}  // namespace pinnpc::control
