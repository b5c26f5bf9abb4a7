#pragma once
// The `cmpc` controller: the classical convex MPC of Di Carlo et al. (IROS 2018) on the
// locomotion layer (docs/cmpc.md).
//
//   1 kHz (every step()):  ground-truth state estimate; gait phases; Raibert footholds and
//                          swing trajectories of the swing legs; leg torques (stance
//                          τ = −Jᵀ F with the latest MPC force held, swing Cartesian PD);
//                          all on a LocomotionAssembly.
//   100 Hz (every mpc_decimation ticks, and at once when a leg's planned contact switches):
//                          the MPC (mpc::Mpc with the ConvexSrbPredictor, N = 10 × 0.03 s)
//                          over the reference, the contact schedule and the contact points.
//
// Phases: from reset() the robot stands for stand_time s, all feet in stance, the MPC holding
// the start pose (position of the reset, reference height, roll and pitch, yaw of the reset);
// then the gait and the reference start together (forward speed along the heading of the
// reset). telemetry().tracking is true from the trot start on (the RMSE window).
//
// Payload (control::IdentifyThenTrot): none (the robot's mass only, the payload unknown; the
// classical cMPC and the default), identified (OPI + cMPC: the OPI standing phase first, then
// the stand phase and the trot with ω̂) or oracle (the payload given with set_payload()). A
// known payload enters as its mass in the translational dynamics and its weight's torque
// through p = I_W⁻¹ (r_p × m_p g) (docs/design.md), and shifts the footholds under the loaded CoM.
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/identify_then_trot.hpp"
#include "control/locomotion_assembly.hpp"
#include "dynamics/srb_model.hpp"
#include "locomotion/foothold_planner.hpp"
#include "locomotion/gait_scheduler.hpp"
#include "locomotion/leg_controller.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"
#include "locomotion/swing_trajectory.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"

namespace pinnpc::control {

struct CmpcSettings {
  mpc::MpcSettings mpc;                     // the MPC problem (horizon, weights, bounds, QP)
  int mpc_decimation = 10;                  // control ticks between MPC updates (100 Hz at 1 kHz), ≥ 1
  // Gait, footholds, swing, legs, touchdown depth: the trotting defaults (t_start set by reset()).
  LocomotionAssemblySettings locomotion;
  locomotion::ReferenceSettings reference;  // forward speed, height, roll, pitch, speed ramp
  // What the MPC's model knows of the payload: none by default (the classical cMPC).
  IdentifyThenTrotSettings payload = {PayloadKnowledge::none};

  // Throws InputError("cmpc settings" or the sub-settings' source, field, "expected …, got …").
  void validate() const;
};

class CmpcController final : public Controller {
 public:
  // `robot` supplies the nominal mass, inertia and CoM (the SRB model), the hips, the foot
  // radius and the effort limits. Validates (throws InputError); allocates the MPC.
  explicit CmpcController(const RobotDescription& robot, const CmpcSettings& settings = {});

  std::string name() const override { return "cmpc"; }
  // Starts at m.t: the OPI phase (identified), then — or at once — the stand phase: gait and
  // reference start stand_time later from the measured base position and yaw. Resets the legs
  // and the held forces (weight / 4 per foot).
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }

  // The oracle's payload (used with PayloadKnowledge::oracle): mass (kg, ≥ 0) and CoM (m, torso
  // frame, from the torso origin). Throws InputError("", "payload.<field>", …). Takes effect at
  // the next reset().
  void set_payload(double mass_kg, const Vec3& com_offset_B) { phase_.set_oracle(mass_kg, com_offset_B); }
  bool identifies_payload() const override { return phase_.identifies(); }

  const CmpcSettings& settings() const { return settings_; }
  const mpc::Mpc& mpc() const { return *mpc_; }
  // s, time at which the trot (and the tracked phase) starts; valid after the OPI phase.
  double trot_start_time() const { return legs_.gait().start_time(); }
  // MPC updates whose status was not usable (the previous forces were held) since reset().
  int mpc_failures() const { return mpc_failures_; }
  int mpc_updates() const { return mpc_updates_; }

 private:
  void update_mpc(const RobotMeasurement& m, const State& x, double t) noexcept;
  void begin(const RobotMeasurement& m) noexcept;  // the stand phase, then the trot
  void update_payload(const State& x_at) noexcept;  // ω from the payload in use

  RobotDescription robot_;
  CmpcSettings settings_;
  IdentifyThenTrot phase_;

  std::shared_ptr<mpc::ConvexSrbPredictor> predictor_;
  std::unique_ptr<mpc::Mpc> mpc_;
  dynamics::SrbModel srb_;  // payload parameters p from (m_p, r_p)
  LocomotionAssembly legs_;  // gait, footholds, swing, leg torques (constructed validated)
  locomotion::ReferenceTrajectory ref_;
  std::unique_ptr<locomotion::StateEstimator> estimator_;  // settings.locomotion.estimator

  dynamics::Payload payload_w_ = dynamics::Payload::Zero();  // ω the MPC uses
  Input u_hold_ = Input::Zero();                   // N, world: the MPC force being applied
  int ticks_to_mpc_ = 0;
  int mpc_failures_ = 0, mpc_updates_ = 0;
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
