#include "control/identifying_controller.hpp"

#include "control/payload.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

IdentifyingController::IdentifyingController(const RobotDescription& robot, const IdentifyThenTrotSettings& payload,
                                             const LocomotionAssemblySettings& locomotion,
                                             const locomotion::ReferenceSettings& reference,
                                             const StanceForceQpSettings& qp, const PosePidSettings& pid)
    : robot_(robot),
      phase_(robot, payload),
      legs_(robot, locomotion),
      ref_(reference),
      estimator_(locomotion::make_state_estimator(locomotion.estimator, robot)),
      qp_(qp),
      pid_(pid),
      payload_model_(payload.payload_model),
      robot_srb_(dynamics::srb_params_from_robot(robot)) {
  body_.com_B = robot.com_B;
  body_.inertia_B = robot.inertia_B;
  telemetry_.stance.fill(true);
}

const IdentifyingController::WrenchBody& IdentifyingController::wrench_body() noexcept {
  const double m_p = phase_.mass_kg();
  const Vec3& r_p = phase_.com_B();
  if (m_p == body_m_p_ && r_p == body_r_p_B_) return body_;
  body_m_p_ = m_p;
  body_r_p_B_ = r_p;
  const mpc::HorizonData::PayloadBody b = payload_body(payload_model_, robot_.payload_box, m_p, r_p);
  if (b.composite && b.mass_kg > 0.0) {
    // A valid robot plus a payload of mass > 0 with a box's inertia: composite_srb_params does not throw.
    const dynamics::SrbParams c =
        dynamics::composite_srb_params(robot_srb_, b.mass_kg, b.com_B, b.inertia_B);
    body_.com_B = c.com_B;
    body_.inertia_B = c.inertia_B;
  } else {
    body_.com_B = robot_.com_B;
    body_.inertia_B = robot_.inertia_B;
  }
  return body_;
}

void IdentifyingController::step(const RobotMeasurement& m_in, Vec12& tau) noexcept {
  estimator_->set_planned_stance(legs_.planned_stance_at(m_in.t));
  estimator_->update(m_in);
  const RobotMeasurement& m = estimator_->measurement(m_in);  // base and feet as estimated
  const IdentifyThenTrot::Tick tick = phase_.step(m, tau, telemetry_);
  if (tick != IdentifyThenTrot::Tick::identifying) {
    if (tick == IdentifyThenTrot::Tick::started)
      begin_trot(m);
    else if (phase_.payload_changed())
      payload_changed_in_trot();
    trot_step(m, tau);
  }
  t_prev_ = m.t;
}

void IdentifyingController::reset_common(const RobotMeasurement& m_in) {
  estimator_->reset(m_in);
  const RobotMeasurement& m = estimator_->measurement(m_in);
  yaw0_ = estimator_->state()(sx::theta + 2);
  phase_.reset(m);
  t_prev_ = m.t;
  pid_.reset();
  telemetry_ = phase_.identification_telemetry();
  telemetry_.tracking = false;
}

void IdentifyingController::start_common(const RobotMeasurement& m, Input& F0) noexcept {
  const State& x = estimator_->state();
  const double t_start = legs_.begin(m.t);  // stand_time of standing under the controller first
  ref_.start(t_start, x(sx::p), x(sx::p + 1), yaw0_);
  pid_.reset();
  F0.setZero();
  const double weight = (robot_.mass_total + phase_.mass_kg()) * kGravity;
  for (int l = 0; l < kNumLegs; ++l) F0(3 * l + 2) = weight / kNumLegs;
  qp_.reset(F0);
}

}  // namespace pinnpc::control
