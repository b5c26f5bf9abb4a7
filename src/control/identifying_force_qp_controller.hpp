#pragma once
// What the two identifying controllers whose trot ends in the stance-force QP (acql,
// opi-pinnpc) share, written once: the state estimate, the payload phase (identify, then trot;
// control/identify_then_trot.hpp) that hands over to the derived controller's trot, the
// force-QP trot's legs (control/force_qp_trot.hpp), the reset of all three and their accessors.
// A derived controller implements IdentifyThenTrot::Trot (begin_trot, trot_step, optionally
// payload_changed_in_trot) and reset(): reset_phase(m), its own state, then start_trot if the
// phase hands over at once.
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/force_qp_trot.hpp"
#include "control/identify_then_trot.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::control {

class IdentifyingForceQpController : public Controller, protected IdentifyThenTrot::Trot {
 public:
  // One tick: the state estimate, then the payload phase with the derived controller's trot (its
  // torques while it identifies; its IdentifyThenTrot::Trot hooks from the hand-over on).
  void step(const RobotMeasurement& m, Vec12& tau) noexcept final;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }
  bool identifies_payload() const override { return true; }
  // The oracle's payload (used with PayloadKnowledge::oracle; mass ≥ 0). Throws
  // InputError("", "payload.<field>", …). Takes effect at the next reset().
  void set_payload(const dynamics::PayloadEstimate& payload) { phase_.set_oracle(payload); }
  bool trotting() const { return phase_.trotting(); }
  // The payload phase (its identifier: the running estimate, change detection).
  const IdentifyThenTrot& payload_phase() const { return phase_; }
  const ident::PayloadIdentifier& identifier() const { return phase_.identifier(); }
  // s, the gait's start (stand_time after the hand-over); valid once trotting()
  double trot_start_time() const { return trot_.legs().gait().start_time(); }
  // The body of the last desired wrench (ForceQpTrot::wrench_body_used).
  const ForceQpTrot::WrenchBody& wrench_body_used() const noexcept { return trot_.wrench_body_used(); }

 protected:
  // The sub-settings' constructors validate (throw InputError); the estimator from
  // locomotion.estimator, the trot from `trot_locomotion` (acql lengthens its stand).
  IdentifyingForceQpController(const RobotDescription& robot, const IdentifyThenTrotSettings& phase,
                               const LocomotionAssemblySettings& locomotion,
                               const LocomotionAssemblySettings& trot_locomotion,
                               const locomotion::ReferenceSettings& reference, const StanceForceQpSettings& qp,
                               const PosePidSettings& pid);

  // The shared part of reset(): the estimator, the reference's heading, the payload phase, the
  // PID, the phase's telemetry (not tracking).
  void reset_phase(const RobotMeasurement& m_in);

  RobotDescription robot_;
  IdentifyThenTrot phase_;
  ForceQpTrot trot_;
  std::unique_ptr<locomotion::StateEstimator> estimator_;  // locomotion.estimator
  double yaw0_ = 0.0;    // rad, yaw at reset (the reference's heading)
  double t_prev_ = 0.0;  // s, time of the previous tick
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
