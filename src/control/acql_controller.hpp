#pragma once
// The `acql` controller: the paper's baseline ACQL (its ref. [jin2022unknown]; docs/acql.md)
// — online payload identification, then trotting with an inverse-dynamics QP, no prediction.
//
// Phases (from reset() at t₀; control::IdentifyThenTrot):
//   identification  the OPI phase (stand, hold the orientation, run the OPI laws) until the
//                   estimate settles or identification max_time; none when the payload is
//                   known to be ignored (none) or given (oracle).
//   trot            gait and reference start at the hand-over time t₁ (position and yaw of
//                   the robot then); telemetry().tracking from t₁ on.
// Trot, every tick (1 kHz; the QP every qp_decimation ticks):
//   desired accelerations (PID on pose, PD on twist; orientation error e_R = log(R_ref Rᵀ),
//   gains per torso axis):
//     a_des = Kp (p_ref − p) + Kd (v_ref − v) + Ki ∫(p_ref − p)
//     α_des = R (Kp_R e_R,B + Kd_R (ω_ref − ω)_B + Ki_R ∫ e_R,B)
//   desired wrench of the feet on the robot (about the nominal CoM c_W = R com_B, world):
//     f_des = (m + m̂_p) (a_des + g e_z),   τ_des = I_W α_des − I_W p̂ − I_W k
//   (m̂_p, p̂ the identified payload — frozen at t₁ unless identification continuous —,
//   k the legs' weight term of ident::PayloadIdentifier)
//   stance forces: the wrench QP (control::StanceForceQp), then the shared gait-and-legs layer
//   (LocomotionAssembly: stance τ = −J_Fᵀ F, swing PD).
// update_law paper (ACQL as published; docs/acql.md "The paper's update law"): no OPI phase;
//   ident::PayloadWrenchLaw runs every tick from the reset — through an identification stand of
//   identification max_time under the same QP, then through the trot — on the foot forces the
//   measured joint efforts give and the measured twist, and the desired wrench compensates its estimate (the paper's A₁ with the
//   nominal m and I_W):
//     f_des = m (a_des + g e_z) − f̂_p,   τ_des = I_W α_des − τ̂_p − I_W k
#include <memory>

#include "common/robot_description.hpp"
#include "control/controller.hpp"
#include "control/force_qp_trot.hpp"
#include "control/identify_then_trot.hpp"
#include "control/identifying_force_qp_controller.hpp"
#include "control/locomotion_assembly.hpp"
#include "control/pose_pid.hpp"
#include "control/stance_force_qp.hpp"
#include "ident/payload_wrench_law.hpp"
#include "locomotion/reference_trajectory.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::control {

// How acql learns the payload (docs/acql.md):
//   opi_phase  the OPI standing phase (IdentifyThenTrot), ω̂ frozen at the hand-over (or
//              continuous), entering the wrench as (m + m̂_p) and the weight's moment
//   paper      ACQL's published recursive update law of the payload's wrench, running
//              concurrently with the stand and the trot (ident::PayloadWrenchLaw)
enum class AcqlUpdateLaw { opi_phase, paper };

struct AcqlSettings {
  // What acql knows of the payload and its OPI phase (control/identify_then_trot.hpp):
  // identified by default — the paper's ACQL.
  IdentifyThenTrotSettings payload;
  // Gait, footholds (shifted under the loaded CoM), swing, legs: the trotting defaults.
  LocomotionAssemblySettings locomotion;
  locomotion::ReferenceSettings reference;     // forward speed, height, roll, pitch
  PosePidSettings pid;  // the pose PID (gains per axis, integral clamps; control/pose_pid.hpp)
  int qp_decimation = 1;       // control ticks between force-QP solves (1: 1 kHz), ≥ 1
  StanceForceQpSettings qp;    // the stance-force QP
  // paper applies with payload.knowledge identified (none, oracle: that knowledge, as opi_phase);
  // with payload.identify false the law does not run (no identification stand, the estimate 0).
  // In-class opi_phase (the recording settings); the tuned default is paper (tuned_defaults.hpp).
  AcqlUpdateLaw update_law = AcqlUpdateLaw::opi_phase;
  ident::PayloadWrenchLawSettings paper_law;            // update_law paper: the law's gains
  // Throws InputError("AcqlSettings" or the sub-settings' source, field, "expected …, got …").
  void validate() const;
};

class AcqlController final : public IdentifyingForceQpController {
 public:
  // Validates (throws InputError); sets the force QP up.
  explicit AcqlController(const RobotDescription& robot, const AcqlSettings& settings = {});

  void reset(const RobotMeasurement& m) override;

  const AcqlSettings& settings() const { return settings_; }
  const StanceForceQp& force_qp() const { return trot_.qp(); }
  int qp_failures() const { return qp_failures_; }
  int qp_solves() const { return qp_solves_; }
  // The payload terms in use: kg, and N·m (world) of the payload weight about the CoM (with
  // update_law paper: the law's mass and moment).
  double payload_mass() const { return paper() ? law_.estimate().mass_kg : phase_.payload().mass_kg; }
  // update_law paper: the update law (its estimate of the payload's force and moment).
  const ident::PayloadWrenchLaw& update_law() const noexcept { return law_; }
  const Vec3& payload_moment_W() const { return tau_p_W_; }

 private:
  void start_trot(const RobotMeasurement& m) noexcept;
  void update_payload_terms() noexcept;
  void begin_trot(const RobotMeasurement& m) noexcept override;
  void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept override;
  bool paper() const noexcept {  // the paper's law identifies (update_law paper, payload identified)
    return settings_.update_law == AcqlUpdateLaw::paper && settings_.payload.knowledge == PayloadKnowledge::identified;
  }

  AcqlSettings settings_;
  ident::PayloadWrenchLaw law_;  // update_law paper
  Vec3 tau_p_W_ = Vec3::Zero();    // N·m, world, payload weight moment about the CoM used
  int ticks_to_qp_ = 0, qp_failures_ = 0, qp_solves_ = 0;
};

}  // namespace pinnpc::control
