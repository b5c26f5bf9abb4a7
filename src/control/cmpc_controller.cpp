#include "control/cmpc_controller.hpp"

#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "control/payload.hpp"
#include "control/mpc_horizon.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

// `s`'s payload part, validated with the rest of `s` first (cmpc's errors before the parts').
const IdentifyThenTrotSettings& validated_payload_settings(const CmpcSettings& s) {
  s.validate();
  return s.payload;
}

}  // namespace

void CmpcSettings::validate() const {
  mpc.validate();
  if (mpc_decimation < 1)
    throw InputError("cmpc settings", "mpc_decimation", "expected an integer >= 1, got " + num(mpc_decimation));
  locomotion.validate();
  reference.validate();
  payload.validate();
}

CmpcController::CmpcController(const RobotDescription& robot, const CmpcSettings& settings)
    : robot_(robot),
      settings_(settings),
      srb_(dynamics::srb_params_from_robot(robot), robot.model_file.empty() ? "RobotDescription" : robot.model_file),
      phase_(robot, validated_payload_settings(settings)),
      legs_(robot, settings.locomotion),
      ref_(settings.reference),
      estimator_(locomotion::make_state_estimator(settings.locomotion.estimator, robot.foot_radius)) {
  predictor_ = std::make_shared<mpc::ConvexSrbPredictor>(srb_.params());
  mpc_ = std::make_unique<mpc::Mpc>(settings_.mpc, predictor_);
  telemetry_.stance.fill(true);
}

void CmpcController::reset(const RobotMeasurement& m_in) {
  estimator_->reset(m_in);
  const RobotMeasurement& m = estimator_->measurement(m_in);  // base and feet as estimated
  phase_.reset(m);
  mpc_failures_ = 0;
  mpc_updates_ = 0;
  telemetry_ = ControllerTelemetry{};
  telemetry_.stance.fill(true);
  if (phase_.trotting()) begin(m);
}

void CmpcController::update_payload(const State& x_at) noexcept {
  // Payload parameters ω = [m_p, p] at the attitude x_at; r_p relative to the robot CoM.
  payload_w_ = srb_.payload_params(x_at.segment<3>(sx::theta), phase_.mass_kg(), phase_.com_B() - robot_.com_B);
  legs_.set_payload(phase_.mass_kg(), phase_.com_B());
}

void CmpcController::begin(const RobotMeasurement& m) noexcept {
  const State& x = estimator_->state();
  const double t_start = legs_.begin(m.t);  // stand_time of standing under the MPC first
  ref_.start(t_start, x(sx::p), x(sx::p + 1), x(sx::theta + 2));
  ticks_to_mpc_ = 0;
  update_payload(ref_.at(t_start));
  u_hold_.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg)
    u_hold_(3 * leg + 2) = (robot_.mass_total + phase_.mass_kg()) * srb_.params().gravity / kNumLegs;
  telemetry_.stance.fill(true);
  telemetry_.u_cmd = u_hold_;
  phase_.fill_telemetry(telemetry_);
}

void CmpcController::update_mpc(const RobotMeasurement& m, const State& x, double t) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  mpc::HorizonData& d = mpc_->data();
  fill_horizon(legs_, ref_, robot_.foot_radius, m, x, t, settings_.mpc.dt, mpc_->horizon(), d);
  d.payload = payload_w_;

  const mpc::MpcStatus st = mpc_->solve(x, u_hold_);
  ++mpc_updates_;
  if (mpc::usable(st)) {
    u_hold_ = mpc_->input(0);
  } else {
    ++mpc_failures_;
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (!d.stance[0][leg]) u_hold_.segment<3>(3 * leg).setZero();
  }
  telemetry_.mpc_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void CmpcController::step(const RobotMeasurement& m_in, Vec12& tau) noexcept {
  estimator_->update(m_in);
  const RobotMeasurement& m = estimator_->measurement(m_in);  // base and feet as estimated
  const IdentifyThenTrot::Tick tick = phase_.step(m, tau, telemetry_);
  if (tick == IdentifyThenTrot::Tick::identifying) return;
  if (tick == IdentifyThenTrot::Tick::started) {
    telemetry_.tracking = false;
    begin(m);
  } else if (phase_.payload_changed()) {
    update_payload(estimator_->state());
  }
  const State& x = estimator_->state();
  const double t = m.t;
  const State x_ref = ref_.at(t);

  const bool switched = legs_.plan(m, x, x_ref);

  telemetry_.mpc_ms = -1.0;
  if (ticks_to_mpc_ <= 0 || switched) {
    update_mpc(m, x, t);
    ticks_to_mpc_ = settings_.mpc_decimation;
  }
  --ticks_to_mpc_;

  legs_.apply(m, u_hold_, tau);

  telemetry_.x = x;
  telemetry_.x_ref = x_ref;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    telemetry_.stance[leg] = legs_.stance(leg);
    if (legs_.stance(leg))
      telemetry_.u_cmd.segment<3>(3 * leg) = u_hold_.segment<3>(3 * leg);
    else
      telemetry_.u_cmd.segment<3>(3 * leg).setZero();
  }
  telemetry_.tracking = t >= legs_.gait().start_time();
  phase_.fill_telemetry(telemetry_);
}

}  // namespace pinnpc::control
