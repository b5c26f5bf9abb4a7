#pragma once
// Joint efforts of the four legs from the planned contact state, the swing-foot references
// and the commanded ground reaction forces, through each leg's foot Jacobian J (3×3, world
// frame, w.r.t. the leg's HAA, HFE, KFE; RobotMeasurement::J_F).
//
//   stance:  τ = −Jᵀ F            F: force of the ground on the robot, world, N (binding sign)
//   swing:   τ = Jᵀ (Kp (p_des − p) + Kd (v_des − v) + m_ff (a_des + g e_z))
//   all:     τ −= D q̇ (optional joint damping), then |τ_j| ≤ effort_limit_j
// The stance law is affine in F, τ_leg = M F + τ_0 with M = −Jᵀ and τ_0 = −D q̇_leg
// (stance_effort_map): the controllers bound their stance forces with it (docs/mpc.md "Motor
// limits"), and effort_ratio() reports what the last step() asked of each motor before the clip.
//
// Touchdown logic (per leg, from the plan and the foot's contact flag):
//   stance  → swing            when the plan switches to swing (lift-off; the flag is ignored
//                              during planned stance, so a slip does not drop the leg).
//   swing   → early_touchdown  when the flag is set while the planned swing phase is ≥
//                              early_contact_phase (earlier flags are taken as lift-off
//                              scuffing and ignored). The leg stops tracking its swing path and
//                              applies the stance law −Jᵀ F with the commanded F (normally 0
//                              while the plan still says swing).
//   early_touchdown → stance   when the plan switches to stance.
//   swing   → stance           when the plan switches to stance and the flag is set.
//   swing   → late_touchdown   when the plan switches to stance without contact. The foot keeps
//                              descending from its last swing target at late_descent_speed,
//                              down to late_max_depth below it, under the swing PD law; the
//                              commanded stance force is not applied (held at zero).
//   late_touchdown → stance    as soon as the flag is set;  → swing if the plan swings again.
#include <array>

#include "common/robot_measurement.hpp"
#include "common/types.hpp"

namespace pinnpc::locomotion {

enum class LegMode { stance, swing, early_touchdown, late_touchdown };

// True for the modes that apply the stance law −Jᵀ F.
inline bool bears_load(LegMode m) { return m == LegMode::stance || m == LegMode::early_touchdown; }

// What the locomotion layer asks of one leg for one tick.
struct LegCommand {
  bool stance = true;         // planned contact state (gait schedule)
  double swing_phase = 0.0;   // [0, 1], progress through the planned swing (read when !stance)
  Vec3 p_des = Vec3::Zero();  // m, world, desired foot position (swing)
  Vec3 v_des = Vec3::Zero();  // m/s, world, desired foot velocity (swing)
  Vec3 a_des = Vec3::Zero();  // m/s², world, desired foot acceleration (swing feedforward)
  Vec3 F = Vec3::Zero();      // N, world, ground reaction force on the robot (stance)
};
using LegCommands = std::array<LegCommand, kNumLegs>;

struct LegControllerSettings {
  Vec3 kp_swing = Vec3::Constant(1000.0);  // N/m, > 0, swing Cartesian stiffness per world axis
  Vec3 kd_swing = Vec3::Constant(30.0);    // N·s/m, ≥ 0, swing Cartesian damping per world axis
  double ff_mass = 0.0;                    // kg, ≥ 0, effective foot mass m_ff of the swing
                                           // feedforward m_ff (a_des + g e_z); 0 disables it
  Vec3 joint_damping = Vec3::Zero();       // ≥ 0, per joint (HAA N·m·s/rad, HFE N·m·s/rad,
                                           // KFE N·s/m), every leg and mode
  double early_contact_phase = 0.5;        // swing phase in [0, 1] from which a contact flag
                                           // ends the swing (early touchdown)
  double late_descent_speed = 0.2;         // m/s, ≥ 0, descent of the foot target after a late
                                           // touchdown
  double late_max_depth = 0.1;             // m, ≥ 0, deepest point of that descent below the
                                           // last swing target

  // Throws InputError("LegControllerSettings", field, "expected …, got …").
  void validate() const;
};

class LegController {
 public:
  // effort_limit: |τ| limits per joint (12, N·m | N, > 0; RobotDescription::effort_limit).
  // Validates (throws InputError). All legs start in stance.
  LegController(const LegControllerSettings& settings, const Vec12& effort_limit);

  const LegControllerSettings& settings() const { return settings_; }
  // Every leg back to stance (e.g. at a controller reset). Allocation-free.
  void reset() noexcept;

  // Updates the legs' modes from cmd and m.contact, and writes the 12 joint efforts (order of
  // RobotMeasurement::q) into tau. Reads m.t, m.qd, m.p_WF, m.v_WF, m.J_F, m.contact.
  // Allocation-free, never throws.
  void step(const RobotMeasurement& m, const LegCommands& cmd, Vec12& tau) noexcept;

  // The stance law of `leg` at the measurement m as an affine map of its foot force F (N, world,
  // on the robot): τ_leg = M F + tau_0 before the effort clip, with M = −J_F,legᵀ (3×3; m for
  // the hinges' rows, dimensionless for a slide's) and tau_0 = −D q̇_leg (N·m | N). step() applies
  // exactly this to a load-bearing leg. Allocation-free, never throws.
  void stance_effort_map(const RobotMeasurement& m, int leg, Mat3& M, Vec3& tau_0) const noexcept;
  // |τ_j| limits (12, N·m | N) the efforts are clipped to.
  const Vec12& effort_limit() const noexcept { return effort_limit_; }
  // Per joint (12, order of q): |τ_j| of the last step() before the clip over effort_limit_j
  // (> 1: the command was clipped, by that factor). Zero before the first step().
  const Vec12& effort_ratio() const noexcept { return effort_ratio_; }

  LegMode mode(int leg) const noexcept { return mode_[leg]; }
  const std::array<LegMode, kNumLegs>& modes() const noexcept { return mode_; }
  // Per leg: applies the stance law this tick (stance or early touchdown).
  std::array<bool, kNumLegs> load_bearing() const noexcept;
  // m, world: the foot position tracked by the PD law this tick (swing and late touchdown;
  // for the other modes, the last one tracked).
  const Vec3& foot_target(int leg) const noexcept { return target_[leg]; }

 private:
  void update_mode(int leg, const RobotMeasurement& m, const LegCommand& c) noexcept;

  LegControllerSettings settings_;
  Vec12 effort_limit_ = Vec12::Zero();
  Vec12 effort_ratio_ = Vec12::Zero();        // |τ| demanded / effort_limit, last step()
  std::array<LegMode, kNumLegs> mode_{};
  std::array<Vec3, kNumLegs> target_{};       // PD target of this tick
  std::array<Vec3, kNumLegs> late_origin_{};  // last swing target before a late touchdown
  std::array<double, kNumLegs> late_t0_{};    // s, time the late touchdown began
};

}  // namespace pinnpc::locomotion
