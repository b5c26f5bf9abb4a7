#pragma once
// The trot on the stance-force QP, the part `acql` and `opi-pinnpc` share (as ConvexMpcTrot is
// cmpc's and l1-mpc's): the gait and legs (LocomotionAssembly), the reference, the stance-force
// QP, the pose PID, the start of the trot and the rigid body the desired wrench is taken about.
// The owner estimates the state, runs the payload phase (control::IdentifyThenTrot) and forms
// its wrench with these parts. Allocation-free and non-throwing after construction.
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "control/stance_force_qp.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_params.hpp"
#include "locomotion/reference_trajectory.hpp"

namespace pinnpc::control {

class ForceQpTrot {
 public:
  // The rigid body the desired wrench is taken about: the robot's nominal CoM and inertia
  // (payload_model paper) or the composite of the robot and the payload in use (composite: the
  // payload a box of the robot's payload_box with the estimated mass, control/payload.hpp;
  // recomputed when the payload changes). CoM in m, torso frame, from the torso origin; inertia in
  // kg·m² about that CoM, torso axes.
  struct WrenchBody {
    Vec3 com_B = Vec3::Zero();
    Mat3 inertia_B = Mat3::Zero();
  };

  // The sub-settings' constructors validate (throw InputError).
  ForceQpTrot(const RobotDescription& robot, const LocomotionAssemblySettings& locomotion,
              const locomotion::ReferenceSettings& reference, const StanceForceQpSettings& qp,
              const PosePidSettings& pid, dynamics::PayloadModel payload_model);

  // The start of the trot at m.t with the state x: the legs begin (stand_time of standing
  // first), the reference starts there at x's position and the heading yaw0 (rad), the PID
  // resets, and F0 (N, world) becomes the robot's and the payload's weight split over the four
  // feet, the force QP's start.
  void begin(const RobotMeasurement& m, const State& x, double yaw0, const dynamics::PayloadEstimate& payload,
             Input& F0) noexcept;

  // wrench_body_used() for `payload` (computed when it changed).
  const WrenchBody& wrench_body(const dynamics::PayloadEstimate& payload) noexcept;
  // The body of the last desired wrench (the robot's before any).
  const WrenchBody& wrench_body_used() const noexcept { return body_; }

  LocomotionAssembly& legs() noexcept { return legs_; }
  const LocomotionAssembly& legs() const noexcept { return legs_; }
  locomotion::ReferenceTrajectory& reference() noexcept { return ref_; }
  StanceForceQp& qp() noexcept { return qp_; }
  const StanceForceQp& qp() const noexcept { return qp_; }
  PosePid& pid() noexcept { return pid_; }
  dynamics::PayloadModel payload_model() const noexcept { return payload_model_; }

 private:
  RobotDescription robot_;
  LocomotionAssembly legs_;
  locomotion::ReferenceTrajectory ref_;
  StanceForceQp qp_;
  PosePid pid_;
  dynamics::PayloadModel payload_model_;
  dynamics::SrbParams robot_srb_;   // the robot's SRB (wrench_body()'s composite starts from it)
  WrenchBody body_;                 // wrench_body() for the payload below
  dynamics::PayloadEstimate body_payload_{-1.0, Vec3::Zero()};  // the payload body_ is for (mass < 0: none yet)
};

}  // namespace pinnpc::control
