#pragma once
// The gait-and-legs layer a force-based locomotion controller sits on: per tick the gait
// phases, Raibert footholds and swing trajectories of the swing legs, then leg torques from
// the stance forces (stance τ = −J_Fᵀ F, swing Cartesian PD; locomotion::LegController).
// It is the per-tick gait and leg logic of the `cmpc` controller (which runs on it), with the
// cmpc defaults (default_cmpc_*_settings), so that `acql` trots with the same gait and leg
// control as `cmpc`.
//
// Use per control tick:
//   plan(m, x, x_ref)   gait phases at m.t, swing starts (lift-off) and re-targets
//   ... the controller computes the stance forces F (12, N, world) for stance(leg) ...
//   apply(m, F, tau)    leg commands and joint efforts
// Allocation-free and non-throwing after construction.
#include <array>

#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "locomotion/foothold_planner.hpp"
#include "locomotion/gait_scheduler.hpp"
#include "locomotion/leg_controller.hpp"
#include "locomotion/swing_trajectory.hpp"

namespace pinnpc::control {

// The locomotion defaults of the cmpc controller (tuned on the Kirin model, docs/cmpc.md).
locomotion::FootholdSettings default_cmpc_foothold_settings();
locomotion::SwingSettings default_cmpc_swing_settings();
locomotion::LegControllerSettings default_cmpc_leg_settings();

struct LocomotionAssemblySettings {
  locomotion::GaitSettings gait;  // gait type, period, duty (t_start is set by reset())
  locomotion::FootholdSettings foothold = default_cmpc_foothold_settings();  // Raibert footholds
  locomotion::SwingSettings swing = default_cmpc_swing_settings();           // swing apex
  locomotion::LegControllerSettings legs = default_cmpc_leg_settings();      // swing PD, touchdown
  // m, ≥ 0: the swing ends this far below the foothold (cmpc: so that the foot, lagging its
  // PD target, still makes contact by the planned touchdown instead of late).
  double touchdown_depth = 0.0;
  // Throws InputError(<the sub-settings' source>, field, "expected …, got …").
  void validate() const;
};

class LocomotionAssembly {
 public:
  // `robot` supplies the hips, the foot radius and the effort limits. Validates (throws).
  LocomotionAssembly(const RobotDescription& robot, const LocomotionAssemblySettings& settings);

  const LocomotionAssemblySettings& settings() const { return settings_; }
  // The gait (phases, start time, stance and swing durations).
  const locomotion::GaitScheduler& gait() const noexcept { return gait_; }
  // The gait starts at t_start (every leg stands before); legs back to stance.
  void reset(double t_start) noexcept;

  // Gait phases at m.t; for each swing leg the foothold (planned for its touchdown from the
  // state x and reference x_ref, lowered by touchdown_depth) and its swing trajectory (started at lift-off from the
  // measured foot, re-targeted after). Returns true if a leg's planned contact switched.
  bool plan(const RobotMeasurement& m, const State& x, const State& x_ref) noexcept;
  bool stance(int leg) const noexcept { return phase_[leg].stance; }
  // m, world: the touchdown point (foot-sphere centre) of `leg` for a touchdown t_td s ahead:
  // the Raibert foothold plus the foothold shift (below) rotated by the torso's yaw.
  Vec3 foothold(int leg, const State& x, const State& x_ref, double t_td) const noexcept;
  // m, torso frame (x, y used): a horizontal shift of every foothold, e.g. to centre the
  // support under a CoM that a payload moved. Allocation-free.
  void set_foothold_shift(const Vec3& shift_B) noexcept { shift_B_ = shift_B; }

  // Leg commands from the plan (stance legs get F's segment, N, world) and the joint efforts.
  void apply(const RobotMeasurement& m, const Input& F, Vec12& tau) noexcept;

 private:
  LocomotionAssemblySettings settings_;
  locomotion::GaitScheduler gait_;
  locomotion::FootholdPlanner footholds_;
  std::array<locomotion::SwingTrajectory, kNumLegs> swing_;
  locomotion::LegController legs_;
  std::array<locomotion::LegPhase, kNumLegs> phase_{};
  std::array<bool, kNumLegs> planned_stance_{};
  locomotion::LegCommands commands_{};
  Vec3 shift_B_ = Vec3::Zero();
};

}  // namespace pinnpc::control
