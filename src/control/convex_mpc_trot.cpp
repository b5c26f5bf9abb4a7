#include "control/convex_mpc_trot.hpp"

#include <chrono>

#include "common/error.hpp"
#include "control/mpc_horizon.hpp"
#include "control/payload.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

void ConvexMpcTrotSettings::validate(const char* source) const {
  mpc.validate();
  require_setting(mpc_decimation >= 1, source, "mpc_decimation", "an integer >= 1", mpc_decimation);
  locomotion.validate();
  reference.validate();
}

ConvexMpcTrot::ConvexMpcTrot(const RobotDescription& robot, const ConvexMpcTrotSettings& settings)
    : robot_mass_(robot.mass_total),
      foot_radius_(robot.foot_radius),
      mpc_decimation_(settings.mpc_decimation),
      mpc_dt_(settings.mpc.dt),
      srb_(dynamics::srb_params_from_robot(robot), robot.model_file.empty() ? "RobotDescription" : robot.model_file),
      legs_(robot, settings.locomotion),
      ref_(settings.reference),
      payload_box_(robot.payload_box) {
  predictor_ = std::make_shared<mpc::ConvexSrbPredictor>(srb_.params());
  mpc_ = std::make_unique<mpc::Mpc>(settings.mpc, predictor_);
}

void ConvexMpcTrot::set_payload(const dynamics::PayloadEstimate& payload, const State& x_at) noexcept {
  // Payload parameters ω = [m_p, p] at the attitude x_at.
  payload_w_ = srb_.payload_params(x_at.segment<3>(sx::theta), payload);
  payload_body_ = payload_body(payload_model_, payload_box_, payload);
  legs_.set_payload(payload);
}

void ConvexMpcTrot::begin(const RobotMeasurement& m, const State& x, const dynamics::PayloadEstimate& payload,
                          ControllerTelemetry& telemetry) noexcept {
  const double t_start = legs_.begin(m.t);  // stand_time of standing under the MPC first
  ref_.start(t_start, x(sx::p), x(sx::p + 1), x(sx::theta + 2));
  ticks_to_mpc_ = 0;
  mpc_failures_ = 0;
  mpc_updates_ = 0;
  set_payload(payload, ref_.at(t_start));
  u_hold_.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg)
    u_hold_(3 * leg + 2) = (robot_mass_ + payload.mass_kg) * srb_.params().gravity / kNumLegs;
  telemetry.stance.fill(true);
  telemetry.u_cmd = u_hold_;
}

void ConvexMpcTrot::update_mpc(const RobotMeasurement& m, const State& x, double t,
                               ControllerTelemetry& telemetry) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  mpc::HorizonData& d = mpc_->data();
  fill_horizon(legs_, ref_, foot_radius_, m, x, t, mpc_dt_, mpc_->horizon(), d);
  legs_.effort_limits(m, d.efforts);
  d.payload = payload_w_;
  d.payload_body = payload_body_;
  d.accel_disturbance = accel_disturbance_;

  const mpc::MpcStatus st = mpc_->solve(x, u_hold_);
  ++mpc_updates_;
  if (!take_first_input(*mpc_, st, d, t, t_plan_, u_hold_)) ++mpc_failures_;
  telemetry.mpc_status = static_cast<int>(st);
  telemetry.mpc_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void ConvexMpcTrot::step(const RobotMeasurement& m, const State& x, Vec12& tau,
                         ControllerTelemetry& telemetry) noexcept {
  const double t = m.t;
  const State x_ref = ref_.at(t);

  const bool switched = legs_.plan(m, x, x_ref);

  telemetry.mpc_ms = -1.0;
  telemetry.mpc_status = -1;
  if (ticks_to_mpc_ <= 0 || switched) {
    update_mpc(m, x, t, telemetry);
    ticks_to_mpc_ = mpc_decimation_;
  }
  --ticks_to_mpc_;

  legs_.apply(m, u_hold_, tau);

  telemetry.x = x;
  telemetry.x_ref = x_ref;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    telemetry.stance[leg] = legs_.stance(leg);
    if (legs_.stance(leg))
      telemetry.u_cmd.segment<3>(3 * leg) = u_hold_.segment<3>(3 * leg);
    else
      telemetry.u_cmd.segment<3>(3 * leg).setZero();
  }
  telemetry.tracking = t >= legs_.gait().start_time();
  telemetry.effort_ratio = legs_.effort_ratio();
  const mpc::MpcSettings& s = mpc_->settings();
  telemetry.effort_bound_share = s.effort_steps > 0 ? 1.0 - s.effort_margin : 1.0;
}

}  // namespace pinnpc::control
