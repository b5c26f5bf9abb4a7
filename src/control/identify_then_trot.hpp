#pragma once
// The payload phase every payload-aware trotting controller composes (cmpc, acql, opi-pinnpc;
// docs/acql.md "Phases"): what the controller knows of the payload, the OPI standing phase
// that identifies it, and the hand-over to the trot.
//
//   PayloadKnowledge::none        the payload is unknown and ignored: ω̂ = 0, the trot at once
//   PayloadKnowledge::identified  the OPI phase (control::OpiStandController: stand, hold
//                                 the orientation, run the identifier) until its estimate
//                                 settles or max_time, then ω̂ = the estimate, frozen — or, with
//                                 identification continuous, the running estimate every tick
//                                 of the trot. `identify` false skips the phase (ω̂ = 0).
//   PayloadKnowledge::oracle      ω̂ = the payload given with set_oracle() (the simulator's
//                                 truth; a bound for comparisons), the trot at once
//
// Every identifying controller (cmpc, acql, opi-pinnpc) composes one and hands it its trot
// (IdentifyThenTrot::Trot) every tick: step(m, tau, telemetry, trot) runs the phase while it
// identifies (tau the OPI stand controller's efforts, telemetry its report), calls
// trot.begin_trot(m) at the hand-over tick (trot_start_time() = m.t, the payload in use updated,
// telemetry the phase's last report), trot.payload_changed_in_trot() when a continuous estimate
// changes, and trot.trot_step(m, tau) on every tick from the hand-over on. The identification
// phase alone (`pinnpc identify`, datagen) is control::IdentifyOnlyController, which runs this
// part with no trot. Allocation-free and non-throwing after construction (reset and set_oracle
// aside).
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "control/controller.hpp"
#include "control/opi_stand_controller.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

enum class PayloadKnowledge { none, identified, oracle };

struct IdentifyThenTrotSettings {
  PayloadKnowledge knowledge = PayloadKnowledge::identified;
  bool identify = true;  // with identified: run the OPI phase (false: trot at once, ω̂ = 0)
  OpiStandSettings identification;  // the OPI phase (stand PID, laws, max_time)
  // How the controller's rigid-body model carries the payload it knows (control/payload.hpp
  // payload_body): paper (the paper's SRB: its mass and weight moment, no inertia) or composite
  // (robot + payload one rigid body, the payload a box of the robot's payload_box, as the
  // PINN's residual body). cmpc: the convex MPC's model; acql, opi-pinnpc: the desired wrench
  // (ForceQpTrot::wrench_body) and the srb-rk4 NMPC's model (the PINN's is its file's).
  // Default composite: every model-based controller with the PINN's payload knowledge
  // (docs/opi-pinnpc.md "One payload knowledge"; paper is the paper's SRB, kept as an option).
  dynamics::PayloadModel payload_model = dynamics::PayloadModel::composite;
  // Throws InputError("", "controller.<field>" | "identification.<field>", "expected …, got …").
  void validate() const { identification.validate(); }
};

class IdentifyThenTrot {
 public:
  enum class Tick { identifying, started, trotting };

  // What the phase hands over to: the composing controller's trot.
  class Trot {
   public:
    // At the hand-over tick, the payload in use final (or, continuous, the estimate of now).
    virtual void begin_trot(const RobotMeasurement& m) noexcept = 0;
    // A continuous estimate changed the payload in use this tick (before trot_step()).
    virtual void payload_changed_in_trot() noexcept {}
    // Every tick from the hand-over on: the trot's efforts into tau.
    virtual void trot_step(const RobotMeasurement& m, Vec12& tau) noexcept = 0;

   protected:
    ~Trot() = default;
  };

  // Validates (throws InputError).
  IdentifyThenTrot(const RobotDescription& robot, const IdentifyThenTrotSettings& settings);

  // The oracle's payload (mass ≥ 0). Throws InputError("", "payload.<field>", …). Takes effect
  // at the next reset().
  void set_oracle(const dynamics::PayloadEstimate& payload);
  // Starts at m.t: the OPI phase, or (no phase) the trot at once (trotting() is then true).
  void reset(const RobotMeasurement& m);
  // One tick of the controller composed of this phase and `trot` (above).
  void step(const RobotMeasurement& m, Vec12& tau, ControllerTelemetry& telemetry, Trot& trot) noexcept;
  // One tick of the phase alone: identifying (tau, telemetry the OPI stand controller's), started
  // (the hand-over tick, as identifying), trotting (nothing written; the continuous estimate follows).
  Tick step(const RobotMeasurement& m, Vec12& tau, ControllerTelemetry& telemetry) noexcept;

  bool identifies() const noexcept { return phase_runs(); }  // the OPI phase runs
  bool trotting() const noexcept { return trotting_; }
  double trot_start_time() const noexcept { return trot_start_; }  // s, valid once trotting()
  // The payload in use (mass ≥ 0): none, the oracle's, or the identifier's estimate.
  const dynamics::PayloadEstimate& payload() const noexcept { return payload_; }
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
  OpiStandController identification_;
  dynamics::PayloadEstimate oracle_;
  bool trotting_ = false, changed_ = false;
  double trot_start_ = 0.0;
  dynamics::PayloadEstimate payload_;
};

}  // namespace pinnpc::control
