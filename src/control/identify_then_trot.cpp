#include "control/identify_then_trot.hpp"

#include <algorithm>

#include "control/payload.hpp"

namespace pinnpc::control {

IdentifyThenTrot::IdentifyThenTrot(const RobotDescription& robot, const IdentifyThenTrotSettings& settings)
    : settings_(settings), identification_(robot, settings.identification) {
  settings_.validate();
}

void IdentifyThenTrot::set_oracle(const dynamics::PayloadEstimate& payload) {
  validate_payload(payload);
  oracle_ = payload;
}

void IdentifyThenTrot::reset(const RobotMeasurement& m) {
  identification_.reset(m);
  trotting_ = false;
  changed_ = false;
  trot_start_ = m.t;
  payload_ = {};
  if (!phase_runs()) {
    update_payload();
    trotting_ = true;
  }
}

void IdentifyThenTrot::update_payload() noexcept {
  dynamics::PayloadEstimate p;
  if (settings_.knowledge == PayloadKnowledge::oracle)
    p = oracle_;
  else if (phase_runs())
    p = identification_.identifier().estimate();
  changed_ = p != payload_;
  payload_ = p;
}

IdentifyThenTrot::Tick IdentifyThenTrot::step(const RobotMeasurement& m, Vec12& tau,
                                              ControllerTelemetry& telemetry) noexcept {
  changed_ = false;
  if (trotting_) {
    if (continuous()) {
      identification_.observe(m);
      update_payload();
    }
    return Tick::trotting;
  }
  identification_.step(m, tau);
  telemetry = identification_.telemetry();
  if (!identification_.done()) return Tick::identifying;
  update_payload();
  trotting_ = true;
  trot_start_ = m.t;
  return Tick::started;
}

void IdentifyThenTrot::step(const RobotMeasurement& m, Vec12& tau, ControllerTelemetry& telemetry,
                            Trot& trot) noexcept {
  const Tick tick = step(m, tau, telemetry);
  if (tick == Tick::identifying) return;
  if (tick == Tick::started)
    trot.begin_trot(m);
  else if (changed_)
    trot.payload_changed_in_trot();
  trot.trot_step(m, tau);
}

void IdentifyThenTrot::fill_telemetry(ControllerTelemetry& t) const noexcept {
  t.mass_est_kg = payload_.mass_kg;
  t.offset_est_m = payload_.p_BP_B;
  const bool id = phase_runs();
  t.identification_done = id && identification_.identifier().done();
  t.identification_settled_s = id ? identification_.identifier().settled_time() : -1.0;
  t.identification_change_s = id ? identification_.identifier().change_time() : -1.0;
}

}  // namespace pinnpc::control
