#pragma once
// IdentifyingController: the base of the trotting controllers that compose the payload phase
// (control::IdentifyThenTrot) with the shared locomotion parts — acql and opi-pinnpc. What they
// share is written once here: the Controller interface's payload part, the legs, reference,
// state estimate, stance-force QP and pose PID, their reset and the start of the trot
// (docs/design.md).
#include <memory>

#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/controller.hpp"
#include "control/identify_then_trot.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "control/stance_force_qp.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::control {

class IdentifyingController : public Controller {
 public:
  bool identifies_payload() const override { return true; }
  // One tick: the state estimate, the payload phase (its torques while it identifies), then —
  // once trotting — begin_trot() at the hand-over, payload_changed_in_trot() when the phase
  // reports a new estimate, and trot_step().
  void step(const RobotMeasurement& m, Vec12& tau) noexcept final;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }
  // The oracle's payload (used with PayloadKnowledge::oracle): mass (kg, ≥ 0) and CoM
  // (m, torso frame, from the torso origin). Throws InputError("", "payload.<field>", …).
  void set_payload(double mass_kg, const Vec3& com_offset_B) { phase_.set_oracle(mass_kg, com_offset_B); }
  bool trotting() const { return phase_.trotting(); }
  // The payload phase (its identifier: the running estimate, change detection).
  const IdentifyThenTrot& payload_phase() const { return phase_; }
  // s, the gait's start (stand_time after the hand-over); valid once trotting()
  double trot_start_time() const { return legs_.gait().start_time(); }

  // The rigid body the desired wrench is taken about: the robot's nominal CoM and inertia
  // (payload_model paper) or the composite of the robot and the payload in use (composite: the
  // payload a box of the robot's payload_box with the estimated mass, control/payload.hpp;
  // recomputed when the payload changes). CoM in m, torso frame, from the torso origin; inertia in
  // kg·m² about that CoM, torso axes.
  struct WrenchBody {
    Vec3 com_B = Vec3::Zero();
    Mat3 inertia_B = Mat3::Zero();
  };
  // The body of the last desired wrench (the robot's before any).
  const WrenchBody& wrench_body_used() const noexcept { return body_; }

 protected:
  IdentifyingController(const RobotDescription& robot, const IdentifyThenTrotSettings& payload,
                        const LocomotionAssemblySettings& locomotion, const locomotion::ReferenceSettings& reference,
                        const StanceForceQpSettings& qp, const PosePidSettings& pid);

  // The hooks of step() (above): at the hand-over (the payload estimate is final), when a
  // continuous estimate changes during the trot (default: nothing), and every trotting tick.
  virtual void begin_trot(const RobotMeasurement& m) noexcept = 0;
  virtual void payload_changed_in_trot() noexcept {}
  virtual void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept = 0;


  // wrench_body_used() for the payload in use now (computed when it changed).
  const WrenchBody& wrench_body() noexcept;

  // The shared part of reset(): estimator, initial yaw, payload phase, time, PID, telemetry.
  void reset_common(const RobotMeasurement& m);
  // The shared start of the trot: the legs begin (stand_time of standing first), the reference
  // starts there at the current position and the initial yaw, the PID resets, and F0 (N, world)
  // becomes the robot's and payload's weight split over the four feet, the force QP's start.
  void start_common(const RobotMeasurement& m, Input& F0) noexcept;

  RobotDescription robot_;
  IdentifyThenTrot phase_;
  LocomotionAssembly legs_;
  locomotion::ReferenceTrajectory ref_;
  std::unique_ptr<locomotion::StateEstimator> estimator_;  // settings.locomotion.estimator
  StanceForceQp qp_;
  PosePid pid_;
  dynamics::PayloadModel payload_model_;  // IdentifyThenTrotSettings::payload_model
  double yaw0_ = 0.0;    // rad, yaw at reset (the reference's heading)
  double t_prev_ = 0.0;  // s, time of the previous tick
  ControllerTelemetry telemetry_;

 private:
  dynamics::SrbParams robot_srb_;   // the robot's SRB (wrench_body()'s composite starts from it)
  WrenchBody body_;                 // wrench_body() for the payload below
  double body_m_p_ = -1.0;          // kg, the payload body_ was computed for (< 0: none yet)
  Vec3 body_r_p_B_ = Vec3::Zero();  // m, its CoM
};

}  // namespace pinnpc::control
