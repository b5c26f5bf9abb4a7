#include "control/identify_then_trot.hpp"

#include <algorithm>

#include "control/payload.hpp"

namespace pinnpc::control {

IdentifyThenTrot::IdentifyThenTrot(const RobotDescription& robot, const IdentifyThenTrotSettings& settings)
    : settings_(settings), identification_(robot, settings.identification) {
  settings_.validate();
}

void IdentifyThenTrot::set_oracle(double mass_kg, const Vec3& com_offset_B) {
  validate_payload(mass_kg, com_offset_B);
  oracle_mass_ = mass_kg;
  oracle_com_B_ = com_offset_B;
}

void IdentifyThenTrot::reset(const RobotMeasurement& m) {
  identification_.reset(m);
  trotting_ = false;
  changed_ = false;
  trot_start_ = m.t;
  m_p_ = 0.0;
  r_p_B_.setZero();
  if (!phase_runs()) {
    update_payload();
    trotting_ = true;
  }
}

void IdentifyThenTrot::update_payload() noexcept {
  double m = 0.0;
  Vec3 r = Vec3::Zero();
  if (settings_.knowledge == PayloadKnowledge::oracle) {
    m = oracle_mass_;
    r = oracle_com_B_;
  } else if (phase_runs()) {
    const ident::PayloadIdentifier& id = identification_.identifier();
    m = std::max(0.0, id.payload_mass());
    r = id.offset_B();
  }
  changed_ = m != m_p_ || r != r_p_B_;
  m_p_ = m;
  r_p_B_ = r;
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
  t.mass_est_kg = m_p_;
  t.offset_est_m = r_p_B_;
  const bool id = phase_runs();
  t.identification_done = id && identification_.identifier().done();
  t.identification_settled_s = id ? identification_.identifier().settled_time() : -1.0;
  t.identification_change_s = id ? identification_.identifier().change_time() : -1.0;
}

}  // namespace pinnpc::control
