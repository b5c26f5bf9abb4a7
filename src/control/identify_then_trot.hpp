#pragma once
// The payload phase every payload-aware trotting controller composes (cmpc, acql, opi-pinnpc;
// docs/acql.md "Phases"): what the controller knows of the payload, the OPI standing phase
// that identifies it, and the hand-over to the trot.
//
//   PayloadKnowledge::none        the payload is unknown and ignored: ω̂ = 0, the trot at once
//   PayloadKnowledge::identified  the OPI phase (control::IdentificationController: stand, hold
//                                 the orientation, run the identifier) until its estimate
//                                 settles or max_time, then ω̂ = the estimate, frozen — or, with
//                                 identification continuous, the running estimate every tick
//                                 of the trot. `identify` false skips the phase (ω̂ = 0).
//   PayloadKnowledge::oracle      ω̂ = the payload given with set_oracle() (the simulator's
//                                 truth; a bound for comparisons), the trot at once
//
// Use: reset(m) at the start; every tick step(m, tau, telemetry): while it returns identifying,
// tau holds the identification controller's efforts and telemetry its report; `started` marks
// the hand-over tick (trot_start_time() = m.t, the payload in use updated, telemetry the
// phase's last report), from then on `trotting` (telemetry untouched). Allocation-free and non-throwing
// after construction (reset and set_oracle aside).
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/controller.hpp"
#include "control/identification_controller.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

enum class PayloadKnowledge { none, identified, oracle };

struct IdentifyThenTrotSettings {
  PayloadKnowledge knowledge = PayloadKnowledge::identified;
  bool identify = true;  // with identified: run the OPI phase (false: trot at once, ω̂ = 0)
  IdentificationControllerSettings identification;  // the OPI phase (stand PID, laws, max_time)
  // How the controller's rigid-body model carries the payload it knows (control/payload.hpp
  // payload_body): paper (the paper's SRB: its mass and weight moment, no inertia) or composite
  // (robot + payload one rigid body, the payload a box of the robot's payload_box, as the
  // PINN's residual body). cmpc: the convex MPC's model; acql, opi-pinnpc: the desired wrench
  // (IdentifyingController::wrench_body) and the srb-rk4 NMPC's model (the PINN's is its file's).
  // Default composite: every model-based controller with the PINN's payload knowledge
  // (docs/opi-pinnpc.md "One payload knowledge"; paper is the paper's SRB, kept as an option).
  dynamics::PayloadModel payload_model = dynamics::PayloadModel::composite;
  // Throws InputError("", "controller.<field>" | "identification.<field>", "expected …, got …").
  void validate() const { identification.validate(); }
};

class IdentifyThenTrot {
 public:
  enum class Tick { identifying, started, trotting };

  // Validates (throws InputError).
  IdentifyThenTrot(const RobotDescription& robot, const IdentifyThenTrotSettings& settings);

  // The oracle's payload: mass (kg, ≥ 0) and CoM (m, torso frame, from the torso origin).
  // Throws InputError("", "payload.<field>", …). Takes effect at the next reset().
  void set_oracle(double mass_kg, const Vec3& com_offset_B);
  // Starts at m.t: the OPI phase, or (no phase) the trot at once (trotting() is then true).
  void reset(const RobotMeasurement& m);
  Tick step(const RobotMeasurement& m, Vec12& tau, ControllerTelemetry& telemetry) noexcept;

  bool identifies() const noexcept { return phase_runs(); }  // the OPI phase runs
  bool trotting() const noexcept { return trotting_; }
  double trot_start_time() const noexcept { return trot_start_; }  // s, valid once trotting()
  // The payload in use: kg (≥ 0) and m, torso frame, from the torso origin.
  double mass_kg() const noexcept { return m_p_; }
  const Vec3& com_B() const noexcept { return r_p_B_; }
  // True when the payload in use changed at the last step() (continuous identification).
  bool payload_changed() const noexcept { return changed_; }
  const ident::PayloadIdentifier& identifier() const { return identification_.identifier(); }
  const IdentifyThenTrotSettings& settings() const noexcept { return settings_; }
  // The identification phase's telemetry (valid before the trot).
  const ControllerTelemetry& identification_telemetry() const { return identification_.telemetry(); }
  // Writes the payload fields of t (mass_est_kg, offset_est_m, identification_done,
  // identification_settled_s); p_est is the controller's (it knows the attitude it uses).
  void fill_telemetry(ControllerTelemetry& t) const noexcept;

 private:
  bool phase_runs() const noexcept { return settings_.knowledge == PayloadKnowledge::identified && settings_.identify; }
  bool continuous() const noexcept { return phase_runs() && settings_.identification.ident.continuous; }
  void update_payload() noexcept;

  IdentifyThenTrotSettings settings_;
  IdentificationController identification_;
  double oracle_mass_ = 0.0;
  Vec3 oracle_com_B_ = Vec3::Zero();
  bool trotting_ = false, changed_ = false;
  double trot_start_ = 0.0;
  double m_p_ = 0.0;
  Vec3 r_p_B_ = Vec3::Zero();
};

}  // namespace pinnpc::control
