#include "control/stand_controller.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

namespace {

void check_gains(const Vec3& g, const char* field, bool positive) {
  for (int i = 0; i < 3; ++i) {
    const bool ok = std::isfinite(g(i)) && (positive ? g(i) > 0.0 : g(i) >= 0.0);
    if (!ok) {
      std::ostringstream got;
      got << g.transpose();
      throw InputError("", std::string("controller.") + field,
                       std::string("expected three finite values ") + (positive ? "> 0" : "≥ 0") +
                           " (HAA, HFE, KFE), got [" + got.str() + "]");
    }
  }
}

Vec12 per_joint(const Vec3& per_type) {
  Vec12 v;
  for (int l = 0; l < kNumLegs; ++l) v.segment<3>(kJointsPerLeg * l) = per_type;
  return v;
}

}  // namespace

void StandSettings::validate() const {
  check_gains(kp, "kp", true);
  check_gains(kd, "kd", false);
  check_gains(ki, "ki", false);
  check_gains(integral_limit, "integral_limit", false);
}

StandController::StandController(const RobotDescription& robot, const StandSettings& settings)
    : robot_(robot), settings_(settings) {
  settings_.validate();
  if (!(robot_.mass_total > 0.0))
    throw InputError(robot_.model_file, "mass_total", "expected a robot mass > 0 kg");
  kp_ = per_joint(settings_.kp);
  kd_ = per_joint(settings_.kd);
  ki_ = per_joint(settings_.ki);
  i_limit_ = per_joint(settings_.integral_limit);
  telemetry_.stance.fill(true);
}

void StandController::set_payload_mass(double mass_kg) {
  if (!std::isfinite(mass_kg) || mass_kg < 0.0) {
    std::ostringstream got;
    got << mass_kg;
    throw InputError("", "payload.mass", "expected a finite mass ≥ 0 kg, got " + got.str());
  }
  payload_mass_kg_ = mass_kg;
  telemetry_.mass_est_kg = settings_.mass_model ? payload_mass_kg_ : 0.0;
}

double StandController::model_mass() const {
  return robot_.mass_total + (settings_.mass_model ? payload_mass_kg_ : 0.0);
}

void StandController::reset(const RobotMeasurement& m) {
  integral_.setZero();
  first_step_ = true;
  t_prev_ = m.t;
  State& r = telemetry_.x_ref;
  r.setZero();
  r.segment<2>(sx::p) = m.p_WB.head<2>();
  r(sx::p + 2) = robot_.stand_height;
  r(sx::theta + 2) = rpy_from_quat(m.quat_WB).z();
  telemetry_.stance.fill(true);
  telemetry_.tracking = true;
  telemetry_.mpc_ms = -1.0;
  telemetry_.mass_est_kg = settings_.mass_model ? payload_mass_kg_ : 0.0;
  telemetry_.p_est.setZero();
  telemetry_.offset_est_m.setZero();
  telemetry_.identification_done = false;
}

void StandController::step(const RobotMeasurement& m, Vec12& tau) noexcept {
  const double dt = first_step_ ? 0.0 : std::max(0.0, m.t - t_prev_);
  first_step_ = false;
  t_prev_ = m.t;

  const Vec12 e = robot_.q_stand - m.q;
  integral_ = (integral_ + dt * ki_.cwiseProduct(e)).cwiseMax(-i_limit_).cwiseMin(i_limit_);
  tau = kp_.cwiseProduct(e) - kd_.cwiseProduct(m.qd) + integral_;

  const Vec3 F_W(0.0, 0.0, model_mass() * kGravity / kNumLegs);
  for (int l = 0; l < kNumLegs; ++l) {
    tau.segment<3>(kJointsPerLeg * l) -= m.J_F[l].transpose() * F_W;
    telemetry_.u_cmd.segment<3>(3 * l) = F_W;
  }

  State& x = telemetry_.x;
  x.segment<3>(sx::p) = m.p_WB;
  x.segment<3>(sx::theta) = rpy_from_quat(m.quat_WB);
  x.segment<3>(sx::v) = m.v_WB;
  x.segment<3>(sx::w) = m.omega_W;
}

}  // namespace pinnpc::control
