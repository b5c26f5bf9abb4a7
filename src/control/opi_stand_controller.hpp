#pragma once
// The stand controller of the OPI identification phase (the paper's Algorithm 1, lines 2–10;
// docs/ident.md): the robot stands on all four feet holding its posture and orientation while
// the payload identifier (ident::PayloadIdentifier) runs, until the estimate settles or
// max_time. It only stands and identifies; control::IdentifyThenTrot composes it and sequences
// the hand-over to a trot (control::IdentifyOnlyController: the phase alone).
//
// Torques: the `stand` controller's joint PID around the standing posture (the stiffness
// that holds the torso level and at height — the paper's "constant orientation" condition),
// with its nominal-mass feed-forward replaced by foot forces F_i = f_i e_z that carry the
// estimated weight and the auxiliary control law (eq. (16)):
//   Σ f_i = (m + m̂_p) g,   Σ (r_Fi − c_W) × f_i e_z = I_W u_aux (x and y),
//   u_aux = −k − (p̂ + Ψ) − W x₂₂ + V r,  r = −(x₂₂ + W e₁)
// (least-norm f over the four feet; e₁: world rotation vector of R_WB R_refᵀ). The PID is
// needed because the paper's W = 0.6 and V = 0.8 s⁻¹ alone would let an unknown payload
// moment tilt the torso by radians before p̂ converges (docs/ident.md); the law's
// compensation −k − p̂ − Ψ moves the load off the PID as the estimate converges.
#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/stand_controller.hpp"
#include "ident/payload_identifier.hpp"

namespace pinnpc::control {

struct OpiStandSettings {
  StandSettings stand;                    // posture PID (mass_model is ignored: the estimate is used)
  ident::IdentificationSettings ident;    // the identifier (laws, thresholds, max_time, continuous)
  bool feedforward = true;                // feet carry (m + m̂_p) g and I_W u_aux (false: the
                                          // stand controller's nominal feed-forward only)
  // Throws InputError("", "controller.<field>" | "identification.<field>", "expected …, got …").
  void validate() const;
};

class OpiStandController final : public Controller {
 public:
  // Validates (throws InputError).
  explicit OpiStandController(const RobotDescription& robot, const OpiStandSettings& settings = {});

  // Starts the phase at m.t: posture reference of the stand controller (reset position,
  // stand height, level, yaw of the reset), identifier reset.
  void reset(const RobotMeasurement& m) override;
  void step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  const ControllerTelemetry& telemetry() const override { return telemetry_; }

  const ident::PayloadIdentifier& identifier() const { return identifier_; }
  // Feeds m to the identifier without controlling (another controller holds the robot; used
  // with identification continuous after the phase). Allocation-free, never throws.
  void observe(const RobotMeasurement& m) noexcept { identifier_.update(m); }
  bool done() const { return identifier_.done(); }
  const OpiStandSettings& settings() const { return settings_; }

 private:
  RobotDescription robot_;
  OpiStandSettings settings_;
  StandController stand_;
  ident::PayloadIdentifier identifier_;
  Mat3 R_ref_ = Mat3::Identity();  // reference attitude (level, yaw of the reset)
  ControllerTelemetry telemetry_;
};

}  // namespace pinnpc::control
