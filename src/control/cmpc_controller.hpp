#pragma once
// The `cmpc` controller: the classical convex MPC of Di Carlo et al. (IROS 2018) on the
// locomotion layer (docs/cmpc.md): the payload phase (IdentifyThenTrot) and the convex-MPC
// trot (ConvexMpcTrot, shared with l1-mpc), on the ground-truth state estimate.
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
#include "control/convex_mpc_trot.hpp"
#include "control/identify_then_trot.hpp"
#include "locomotion/kinematic_inertial_estimator.hpp"
#include "locomotion/state_estimator.hpp"
#include "mpc/mpc.hpp"

namespace pinnpc::control {

// The MPC problem and decimation, the trotting defaults and the reference (ConvexMpcTrotSettings),
// and the payload knowledge.
struct CmpcSettings : ConvexMpcTrotSettings {
  // What the MPC's model knows of the payload: none by default (the classical cMPC).
  IdentifyThenTrotSettings payload = {PayloadKnowledge::none};

  // Throws InputError("CmpcSettings" or the sub-settings' source, field, "expected …, got …").
  void validate() const;
};

class CmpcController final : public Controller, private IdentifyThenTrot::Trot {
 public:
  // `robot` supplies the nominal mass, inertia and CoM (the SRB model), the hips, the foot
  // radius and the effort limits. Validates (throws InputError); allocates the MPC.
  explicit CmpcController(const RobotDescription& robot, const CmpcSettings& settings = {});

  // Starts at m.t: the OPI phase (identified), then — or at once — the stand phase: gait and
  // reference start stand_time later from the measured base position and yaw. Resets the legs
  // and the held forces (weight / 4 per foot).
  void reset(const RobotMeasurement& m) override;
  // One tick: the state estimate, then the payload phase with this controller's trot (the
  // convex-MPC trot from the hand-over on).
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }

  // The oracle's payload (used with PayloadKnowledge::oracle; mass ≥ 0). Throws
  // InputError("", "payload.<field>", …). Takes effect at the next reset().
  void set_payload(const dynamics::PayloadEstimate& payload) { phase_.set_oracle(payload); }
  bool identifies_payload() const override { return phase_.identifies(); }

  const CmpcSettings& settings() const { return settings_; }
  const mpc::Mpc& mpc() const { return trot_.mpc(); }
  bool record_mpc_qps(mpc::QpLog* log) override {
    trot_.record_mpc_qps(log);
    return true;
  }
  // s, time at which the trot (and the tracked phase) starts; valid after the OPI phase.
  double trot_start_time() const { return trot_.trot_start_time(); }
  // MPC updates whose status was not usable (the previous forces were held), and all MPC
  // updates, since the stand phase began (at reset(), or at the end of the OPI phase).
  int mpc_failures() const { return trot_.mpc_failures(); }
  int mpc_updates() const { return trot_.mpc_updates(); }

 private:
  void begin(const RobotMeasurement& m) noexcept;  // the stand phase, then the trot
  void begin_trot(const RobotMeasurement& m) noexcept override;
  void payload_changed_in_trot() noexcept override;
  void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept override;

  CmpcSettings settings_;
  IdentifyThenTrot phase_;
  ConvexMpcTrot trot_;  // the MPC, legs and reference (constructed validated)
  std::unique_ptr<locomotion::StateEstimator> estimator_;  // settings.locomotion.estimator
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
