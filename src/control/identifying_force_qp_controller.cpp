#include "control/identifying_force_qp_controller.hpp"

namespace pinnpc::control {

IdentifyingForceQpController::IdentifyingForceQpController(
    const RobotDescription& robot, const IdentifyThenTrotSettings& phase, const LocomotionAssemblySettings& locomotion,
    const LocomotionAssemblySettings& trot_locomotion, const locomotion::ReferenceSettings& reference,
    const StanceForceQpSettings& qp, const PosePidSettings& pid)
    : robot_(robot),
      phase_(robot, phase),
      trot_(robot, trot_locomotion, reference, qp, pid, phase.payload_model),
      estimator_(locomotion::make_state_estimator(locomotion.estimator, robot)) {
  telemetry_.stance.fill(true);
}

void IdentifyingForceQpController::reset_phase(const RobotMeasurement& m_in) {
  estimator_->reset(m_in);
  const RobotMeasurement& m = estimator_->measurement(m_in);
  yaw0_ = estimator_->state()(sx::theta + 2);
  phase_.reset(m);
  t_prev_ = m.t;
  trot_.pid().reset();
  telemetry_ = phase_.identification_telemetry();
  telemetry_.tracking = false;
}

void IdentifyingForceQpController::step(const RobotMeasurement& m_in, Vec12& tau) noexcept {
  double estimator_ms = -1.0;
  const RobotMeasurement& m = trot_.legs().estimate(*estimator_, m_in, estimator_ms);  // base and feet as estimated
  phase_.step(m, tau, telemetry_, *this);  // (the identification phase replaces telemetry_)
  telemetry_.estimator_ms = estimator_ms;
  t_prev_ = m.t;
}

}  // namespace pinnpc::control
