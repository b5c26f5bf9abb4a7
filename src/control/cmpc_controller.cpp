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

// The gait-and-legs part of `s`, validated with the rest of `s` first (cmpc's errors).
LocomotionAssemblySettings validated_locomotion_settings(const CmpcSettings& s) {
  s.validate();
  LocomotionAssemblySettings l;
  l.gait = s.gait;
  l.foothold = s.foothold;
  l.swing = s.swing;
  l.legs = s.legs;
  l.touchdown_depth = s.touchdown_depth;
  return l;
}

}  // namespace

void CmpcSettings::validate() const {
  mpc.validate();
  if (mpc_decimation < 1)
    throw InputError("cmpc settings", "mpc_decimation", "expected an integer >= 1, got " + num(mpc_decimation));
  if (!(std::isfinite(touchdown_depth) && touchdown_depth >= 0.0))
    throw InputError("cmpc settings", "touchdown_depth", "expected a depth >= 0 m, got " + num(touchdown_depth));
  if (!(std::isfinite(stand_time) && stand_time >= 0.0))
    throw InputError("cmpc settings", "stand_time", "expected a time >= 0 s, got " + num(stand_time));
  gait.validate();
  reference.validate();
  foothold.validate();
  swing.validate();
  legs.validate();
}

CmpcController::CmpcController(const RobotDescription& robot, const CmpcSettings& settings)
    : robot_(robot),
      settings_(settings),
      srb_(dynamics::srb_params_from_robot(robot), robot.model_file.empty() ? "RobotDescription" : robot.model_file),
      legs_(robot, validated_locomotion_settings(settings)),
      ref_(settings.reference) {
  predictor_ = std::make_shared<mpc::ConvexSrbPredictor>(srb_.params());
  mpc_ = std::make_unique<mpc::Mpc>(settings_.mpc, predictor_);
  telemetry_.stance.fill(true);
}

void CmpcController::set_payload(double mass_kg, const Vec3& com_offset_B) {
  validate_payload(mass_kg, com_offset_B);
  payload_mass_kg_ = mass_kg;
  payload_com_B_ = com_offset_B;
}

void CmpcController::reset(const RobotMeasurement& m) {
  estimator_.reset(m);
  const State& x = estimator_.state();
  // The trot starts at m.t + stand_time less 1 ns: a tick at that nominal time (whose
  // accumulated clock may fall a rounding error short of it) already trots, and every later
  // contact switch falls on its nominal tick too.
  constexpr double kClockSlack = 1e-9;  // s
  const double t_start = m.t + settings_.stand_time - kClockSlack;
  legs_.reset(t_start);
  ref_.start(t_start, x(sx::p), x(sx::p + 1), x(sx::theta + 2));
  ticks_to_mpc_ = 0;
  mpc_failures_ = 0;
  mpc_updates_ = 0;

  // Payload parameters ω = [m_p, p] at the reference orientation; r_p relative to the robot CoM.
  const double m_p = settings_.mass_model ? payload_mass_kg_ : 0.0;
  payload_w_ = srb_.payload_params(ref_.at(t_start).segment<3>(sx::theta), m_p, payload_com_B_ - robot_.com_B);
  u_hold_.setZero();
  for (int leg = 0; leg < kNumLegs; ++leg)
    u_hold_(3 * leg + 2) = (robot_.mass_total + m_p) * srb_.params().gravity / kNumLegs;

  telemetry_ = ControllerTelemetry{};
  telemetry_.stance.fill(true);
  telemetry_.mass_est_kg = m_p;
  telemetry_.offset_est_m = settings_.mass_model ? payload_com_B_ : Vec3::Zero();
  telemetry_.u_cmd = u_hold_;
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

void CmpcController::step(const RobotMeasurement& m, Vec12& tau) noexcept {
  estimator_.update(m);
  const State& x = estimator_.state();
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
}

}  // namespace pinnpc::control
