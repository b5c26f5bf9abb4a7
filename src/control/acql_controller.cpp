#include "control/acql_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "control/payload.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kAcqlSettings = "AcqlSettings";

// The paper's law is acql's identification: with the payload told (oracle) or ignored (none)
// acql uses that knowledge as with opi-phase.
bool paper_law(const AcqlSettings& s) {
  return s.update_law == AcqlUpdateLaw::paper && s.payload.knowledge == PayloadKnowledge::identified;
}
// The paper's law runs (identify false: no identification, the estimate stays 0).
bool law_runs(const AcqlSettings& s) { return paper_law(s) && s.payload.identify; }

// The payload phase acql composes: with the paper's law there is no OPI phase (the law is the
// identification and runs through the stand and the trot).
IdentifyThenTrotSettings phase_settings(const AcqlSettings& s) {
  IdentifyThenTrotSettings p = s.payload;
  if (paper_law(s)) p.identify = false;
  return p;
}

// The trot's locomotion: with the paper's law the stand before the gait is its identification
// stand, identification max_time long (at least the shared stand_time).
LocomotionAssemblySettings trot_locomotion(const AcqlSettings& s) {
  LocomotionAssemblySettings l = s.locomotion;
  if (law_runs(s)) l.stand_time = std::max(l.stand_time, s.payload.identification.ident.max_time);
  return l;
}

}  // namespace

void AcqlSettings::validate() const {
  payload.validate();
  locomotion.validate();
  reference.validate();
  pid.validate(kAcqlSettings);
  require_setting(qp_decimation >= 1, kAcqlSettings, "qp_decimation", "an integer ≥ 1", qp_decimation);
  qp.validate();
  paper_law.validate();
}

AcqlController::AcqlController(const RobotDescription& robot, const AcqlSettings& settings)
    : IdentifyingForceQpController(robot, phase_settings(settings), settings.locomotion, trot_locomotion(settings),
                                   settings.reference, settings.qp, settings.pid),
      settings_(settings),
      law_(robot, settings.paper_law) {
  settings_.validate();
}

void AcqlController::reset(const RobotMeasurement& m_in) {
  reset_phase(m_in);
  qp_failures_ = qp_solves_ = 0;
  ticks_to_qp_ = 0;
  tau_p_W_.setZero();
  update_payload_terms();
  if (phase_.trotting()) start_trot(estimator_->measurement(m_in));
}

void AcqlController::start_trot(const RobotMeasurement& m) noexcept {
  Input F0;
  // stand_time of standing under the QP first
  trot_.begin(m, estimator_->state(), yaw0_, phase_.payload(), F0);
  ticks_to_qp_ = 0;
  if (paper()) {
    const State& x = estimator_->state();
    law_.reset(x.segment<3>(sx::v), x.segment<3>(sx::w));
  }
}

void AcqlController::update_payload_terms() noexcept {
  if (trot_.payload_model() == dynamics::PayloadModel::composite) {
    tau_p_W_.setZero();  // gravity acts at the composite CoM (wrench_body())
  } else if (phase_.identifies()) {
    // The identifier's own weight moment (what its laws estimated).
    tau_p_W_ = phase_.identifier().payload_moment();
  } else {
    const Mat3 R = rotation_from_rpy(estimator_->state().segment<3>(sx::theta));
    tau_p_W_ = phase_.payload().gravity_moment_W(R, robot_.com_B);
  }
  trot_.legs().set_payload(phase_.payload());
}

void AcqlController::begin_trot(const RobotMeasurement& m) noexcept {
  update_payload_terms();
  start_trot(m);
}

void AcqlController::trot_step(const RobotMeasurement& m, Vec12& tau) noexcept {
  const double dt = std::max(0.0, m.t - t_prev_);
  const State& x = estimator_->state();
  LocomotionAssembly& legs = trot_.legs();
  StanceForceQp& qp = trot_.qp();
  const State x_ref = trot_.reference().at(m.t);
  const bool switched = legs.plan(m, x, x_ref);
  const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
  if (!paper() && (!phase_.identifies() || phase_.payload_changed())) {
    // The oracle's weight moment turns with the torso; a continuous estimate moves.
    update_payload_terms();
  }

  Vec3 a_des, alpha_B;
  trot_.pid().update(x, x_ref, dt, a_des, alpha_B);
  // Desired wrench of the feet about the body's CoM (the robot's, or the composite's).
  const ForceQpTrot::WrenchBody& body = trot_.wrench_body(phase_.payload());
  const Mat3 I_W = R * body.inertia_B * R.transpose();
  const Vec3 c_W = R * body.com_B;
  const Vec3 tau_legs = ident::legs_weight_moment(robot_.mass_total, R, m.com_robot_B, robot_.com_B);
  std::array<bool, kNumLegs> stance{};
  FootVecs r;
  for (int l = 0; l < kNumLegs; ++l) {
    stance[l] = legs.stance(l);
    Vec3 contact = m.p_WF[l];
    contact.z() -= robot_.foot_radius;
    r.segment<3>(3 * l) = contact - x.segment<3>(sx::p) - c_W;
  }
  if (law_runs(settings_)) {
    // The update law over the last tick (the forces the measured efforts give), then its
    // estimate's footholds.
    law_.update(m, r, R, x.segment<3>(sx::v), x.segment<3>(sx::w), dt);
    legs.set_payload(law_.estimate());
  }

  Eigen::Matrix<double, 6, 1> w;
  if (paper()) {  // the paper's A₁: nominal m and I_W, the payload's estimated wrench compensated
    w.head<3>() = robot_.mass_total * (a_des + Vec3(0.0, 0.0, kGravity)) - law_.force_W();
    w.tail<3>() = I_W * (R * alpha_B) - law_.moment_W() - tau_legs;
  } else {
    w.head<3>() = (robot_.mass_total + phase_.payload().mass_kg) * (a_des + Vec3(0.0, 0.0, kGravity));
    w.tail<3>() = I_W * (R * alpha_B) - tau_p_W_ - tau_legs;
  }

  int path = -1;
  if (ticks_to_qp_ <= 0 || switched) {
    legs.effort_limits(m, qp.efforts());
    const ForceQpStatus st = qp.solve(stance, r, w);
    path = force_qp_path(st, qp);
    ++qp_solves_;
    if (st == ForceQpStatus::failed) ++qp_failures_;
    ticks_to_qp_ = settings_.qp_decimation;
  }
  --ticks_to_qp_;
  const Input& F = qp.forces();
  legs.apply(m, F, tau);

  telemetry_.x = x;
  telemetry_.x_ref = x_ref;
  for (int l = 0; l < kNumLegs; ++l) {
    telemetry_.stance[l] = legs.stance(l);
    telemetry_.u_cmd.segment<3>(3 * l) = legs.stance(l) ? Vec3(F.segment<3>(3 * l)) : Vec3::Zero();
  }
  telemetry_.tracking = m.t >= legs.gait().start_time();
  telemetry_.mpc_ms = -1.0;
  telemetry_.force_qp_path = path;
  telemetry_.effort_ratio = legs.effort_ratio();
  telemetry_.effort_bound_share = qp.settings().effort_limits ? 1.0 - qp.settings().effort_margin : 1.0;
  phase_.fill_telemetry(telemetry_);
  telemetry_.p_est = phase_.identifies() ? phase_.identifier().payload_p() : Vec3(I_W.inverse() * tau_p_W_);
  if (paper()) {
    const dynamics::PayloadEstimate e = law_.estimate();
    telemetry_.mass_est_kg = e.mass_kg;
    telemetry_.offset_est_m = e.p_BP_B;
    telemetry_.p_est = I_W.inverse() * law_.moment_W();
    telemetry_.identification_done = telemetry_.tracking;  // the identification stand is over
  }
}

}  // namespace pinnpc::control
