#pragma once
// Touchdown positions by the Raibert heuristic with velocity feedback, world frame, flat
// ground at a configurable height.
//
// For a leg that touches down in t_td seconds and then stands for T_st seconds:
//   hip at touchdown   p_H = p_WB + v_xy t_td + Rz(ω_z t_td) R_WB (hip_B + lateral offset)
//   horizontal offset  d  = v_xy T_st / 2 + k (v − v_ref)_xy + [½ (h/g) (v × ω_ref)]_xy
//   foothold           p_F = (p_H + clamp(d, max_step))_xy,  z = ground_height + foot_radius
// with v, ω the estimated base twist, v_ref and ω_ref from the reference, h the base height
// above ground, and clamp() limiting the horizontal norm of d to max_step. The bracketed
// centrifugal term is optional. p_F is the foot sphere centre (as RobotMeasurement::p_WF).
#include <array>

#include "common/types.hpp"

namespace pinnpc::locomotion {

struct FootholdSettings {
  double k_velocity = 0.03;     // s, ≥ 0, gain k of the velocity-error feedback k (v − v_ref)
  bool centrifugal = true;      // add the centrifugal term ½ (h/g) (v × ω_ref)
  double max_step = 0.15;       // m, > 0, max horizontal distance of the foothold from p_H
  double ground_height = 0.0;   // m, world z of the flat ground
  double lateral_offset = 0.0;  // m, outward shift of the nominal foothold from the hip (+y_B for
                                // LF, LH; −y_B for RF, RH)

  // Throws InputError("FootholdSettings", field, "expected …, got …").
  void validate() const;
};

class FootholdPlanner {
 public:
  // hip_B: per leg, the point in the torso frame (m) the nominal foothold lies under
  // (RobotDescription::hip_B); foot_radius (m, ≥ 0). Validates (throws InputError).
  FootholdPlanner(const FootholdSettings& settings, const std::array<Vec3, kNumLegs>& hip_B,
                  double foot_radius);

  const FootholdSettings& settings() const { return settings_; }
  void set_ground_height(double z) noexcept { settings_.ground_height = z; }

  // m, world: the hip point of `leg` predicted t_td (s, ≥ 0) ahead from the estimated state
  // x, projected on the ground (z = ground_height + foot_radius).
  Vec3 hip_at_touchdown(int leg, const State& x, double t_td) const noexcept;

  // m, world: the foothold of `leg` for touchdown in t_td seconds and a following stance of
  // T_stance seconds, from the estimated state x and the reference x_ref (v_ref, ω_ref).
  // Allocation-free, never throws.
  Vec3 plan(int leg, const State& x, const State& x_ref, double t_td, double T_stance) const noexcept;

 private:
  FootholdSettings settings_;
  std::array<Vec3, kNumLegs> hip_B_{};
  double foot_radius_ = 0.0;
};

}  // namespace pinnpc::locomotion
