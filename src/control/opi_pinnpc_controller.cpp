#include "control/opi_pinnpc_controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "control/payload.hpp"
#include "common/rotation.hpp"
#include "control/mpc_horizon.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kOpiPinnpcSettings = "OpiPinnpcSettings";

}  // namespace

mpc::MpcSettings default_opi_pinnpc_mpc_settings() {
  mpc::MpcSettings s = mpc::default_controller_mpc_settings();
  s.step_weight = 1e-4;
  // The sparse path's compute budget of 60 ADMM iterations (≈ 0.8 ms on the reference machine,
  // docs/opi-pinnpc.md, "Speed"; `qp_backend: sparse`): the few QPs at contact switches that need more apply the last iterate
  // (accept_iteration_limit); the standard set's RMSE is the same as with 1000.
  s.qp.max_iter = 60;
  return s;
}

PosePidSettings default_opi_pinnpc_pid_settings() {
  PosePidSettings p;
  p.kp_position = Vec3(25.0, 25.0, 100.0);
  p.kd_position = Vec3(5.0, 5.0, 10.0);
  p.ki_position = Vec3(10.0, 10.0, 100.0);
  p.kp_orientation = Vec3(100.0, 100.0, 25.0);
  p.kd_orientation = Vec3(10.0, 10.0, 5.0);
  p.ki_orientation = Vec3(50.0, 50.0, 0.0);
  return p;
}

void OpiPinnpcSettings::validate() const {
  payload.validate();
  mpc.validate();
  require_setting(mpc_decimation >= 1, kOpiPinnpcSettings, "mpc_decimation", "an integer ≥ 1", mpc_decimation);
  require_setting(sqp_iterations >= 1 && sqp_iterations <= 10, kOpiPinnpcSettings, "sqp_iterations", "an integer in [1, 10]",
                  sqp_iterations);
  locomotion.validate();
  reference.validate();
  pid.validate(kOpiPinnpcSettings);
  qp.validate();
  if (adaptation == Adaptation::rls) residual.validate();
}

OpiPinnpcController::OpiPinnpcController(const RobotDescription& robot, const OpiPinnpcSettings& settings,
                                         std::shared_ptr<const mpc::Predictor> predictor)
    : IdentifyingForceQpController(robot, settings.payload, settings.locomotion, settings.locomotion, settings.reference,
                                   settings.qp, settings.pid),
      settings_(settings),
      predictor_(std::move(predictor)),
      srb_(dynamics::srb_params_from_robot(robot), robot.model_file.empty() ? "RobotDescription" : robot.model_file) {
  settings_.validate();
  if (!predictor_) throw InputError(kOpiPinnpcSettings, "predictor", "expected a prediction model, got none");
  mpc_ = std::make_unique<mpc::Mpc>(settings_.mpc, predictor_);
  if (settings_.adaptation == Adaptation::rls) residual_.emplace(settings_.residual);
}

void OpiPinnpcController::reset(const RobotMeasurement& m_in) {
  reset_phase(m_in);
  ticks_to_mpc_ = 0;
  mpc_updates_ = mpc_failures_ = qp_failures_ = 0;
  trot_.legs().set_payload(phase_.payload());
  if (phase_.trotting()) start_trot(estimator_->measurement(m_in));
}

void OpiPinnpcController::start_trot(const RobotMeasurement& m) noexcept {
  // stand_time of standing under the NMPC first
  trot_.begin(m, estimator_->state(), yaw0_, phase_.payload(), u_opt_);
  ticks_to_mpc_ = 0;
  if (residual_) residual_->reset();
  have_before_ = false;
}

void OpiPinnpcController::begin_trot(const RobotMeasurement& m) noexcept {
  trot_.legs().set_payload(phase_.payload());
  start_trot(m);
}

void OpiPinnpcController::payload_changed_in_trot() noexcept {
  trot_.legs().set_payload(phase_.payload());
  if (residual_) residual_->reset();  // what it learned was about another payload
  have_before_ = false;
}

void OpiPinnpcController::adapt_before_fill(const State& x, double t) noexcept {
  // The shortest interval an update uses: at a contact switch right after an update the
  // velocity difference over a few ms is mostly the estimate's noise.
  constexpr double kMinInterval = 0.005;  // s
  const double interval = t - t_before_;
  if (!have_before_ || F_count_ == 0 || interval < kMinInterval || interval > 2.0 * settings_.mpc.dt) return;
  // The model's prediction from the last update's state with the mean of the forces applied
  // since, over the interval (the previous update's data: its contacts, payload and stance).
  const Input u = F_sum_ / static_cast<double>(F_count_);
  predictor_->linearize(mpc_->data(), 0, interval, before_.x, u, measured_);
  State x_pred = measured_.c;
  x_pred.noalias() += measured_.A * before_.x;
  x_pred.noalias() += measured_.B * u;
  residual_->update(before_, d_applied_, x, x_pred, interval);
}

void OpiPinnpcController::adapt_after_fill(const State& x, double t) noexcept {
  mpc::HorizonData& d = mpc_->data();
  before_.x = x;
  before_.F_W = F_;
  for (int l = 0; l < kNumLegs; ++l) before_.stance[l] = d.stance[0][l];
  before_.weight_N = (robot_.mass_total + phase_.payload().mass_kg) * 9.81;
  d_applied_ = residual_->residual(before_);
  // Along the horizon: each step's residual at the MPC's linearization point of that step (its
  // last solution, as Mpc::solve takes it) and the step's planned stance.
  const int N = mpc_->horizon();
  d.accel_residual[0] = d_applied_;
  mpc::ResidualInput step = before_;
  for (int k = 1; k < N; ++k) {
    step.x = mpc_->has_solution() ? mpc_->state(k) : d.x_ref[k];
    step.F_W = mpc_->has_solution() ? mpc_->input(k) : u_opt_;
    for (int l = 0; l < kNumLegs; ++l) step.stance[l] = d.stance[k][l];
    d.accel_residual[k] = residual_->residual(step);
  }
  d.accel_residual_steps = N;
  t_before_ = t;
  have_before_ = true;
  F_sum_.setZero();
  F_count_ = 0;
}

void OpiPinnpcController::update_mpc(const RobotMeasurement& m, const State& x, double t) noexcept {
  const auto t0 = std::chrono::steady_clock::now();
  mpc::HorizonData& d = mpc_->data();
  if (residual_) adapt_before_fill(x, t);
  fill_horizon(trot_.legs(), trot_.reference(), robot_.foot_radius, m, x, t, settings_.mpc.dt, mpc_->horizon(), d);
  trot_.legs().effort_limits(m, d.efforts);
  // ω̂ = [m̂_p, p̂] with p̂ at the current attitude (as the training data's w_est).
  d.payload = srb_.payload_params(x.segment<3>(sx::theta), phase_.payload());
  d.payload_estimate = phase_.payload();  // the PINN's r̂_p
  // The rigid-body predictor's payload body (composite: a box of the robot's payload_box; the
  // PINN predictor ignores it, its model file says how it treats the payload).
  d.payload_body = payload_body(settings_.payload.payload_model, robot_.payload_box, phase_.payload());
  if (residual_) {
    const auto ta = std::chrono::steady_clock::now();
    adapt_after_fill(x, t);
    telemetry_.adaptation_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - ta).count();
  }
  // SQP iterations: each solve re-linearizes about the previous one's trajectory (the first
  // about the last update's: the real-time iteration), all from the same x and u_prev.
  // A later iteration that fails keeps the last usable one's solution (Mpc::solve), which is this
  // update's plan: it is applied as such (its first input, t_plan = t).
  mpc::MpcStatus st = mpc_->solve(x, u_opt_);
  mpc::MpcStatus applied = st;
  for (int i = 1; i < settings_.sqp_iterations && mpc::usable(st); ++i) {
    st = mpc_->solve(x, u_opt_);
    if (mpc::usable(st)) applied = st;
  }
  ++mpc_updates_;
  if (!take_first_input(*mpc_, applied, d, t, t_plan_, u_opt_)) ++mpc_failures_;
  telemetry_.mpc_status = static_cast<int>(st);
  telemetry_.mpc_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

State OpiPinnpcController::pid_target(const State& x_ref, double t) const noexcept {
  if (settings_.pid_target == PidTarget::reference) return x_ref;
  // s = steps since the plan's start; x_k + (s − k)(x_{k+1} − x_k) for s in [0, N]. No plan, or
  // one from before a reset or past its horizon: the reference.
  const int N = mpc_->horizon();
  const double s = (t - t_plan_) / settings_.mpc.dt;
  if (!mpc_->has_solution() || s < 0.0 || s > N) return x_ref;
  const int k = std::min(static_cast<int>(s), N - 1);
  State target = mpc_->state(k);
  target.noalias() += (s - k) * (mpc_->state(k + 1) - mpc_->state(k));
  return target;
}

void OpiPinnpcController::trot_step(const RobotMeasurement& m, Vec12& tau) noexcept {
  const double dt = std::max(0.0, m.t - t_prev_);
  const State& x = estimator_->state();
  LocomotionAssembly& legs = trot_.legs();
  StanceForceQp& qp = trot_.qp();
  const State x_ref = trot_.reference().at(m.t);
  const bool switched = legs.plan(m, x, x_ref);

  telemetry_.mpc_ms = -1.0;
  telemetry_.mpc_status = -1;
  telemetry_.force_qp_path = -1;
  telemetry_.adaptation_ms = -1.0;
  if (ticks_to_mpc_ <= 0 || switched) {
    update_mpc(m, x, m.t);
    ticks_to_mpc_ = settings_.mpc_decimation;
  }
  --ticks_to_mpc_;

  // PID feedback (acql's law without its feed-forward).
  const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
  Vec3 a_pid, alpha_B;
  trot_.pid().update(x, pid_target(x_ref, m.t), dt, a_pid, alpha_B);

  std::array<bool, kNumLegs> stance{};
  for (int l = 0; l < kNumLegs; ++l) stance[l] = legs.stance(l);
  if (settings_.composite != Composite::nmpc) {
    // Composite forces: the wrench of u_opt about the CoM (plus the PID wrench), distributed
    // over the stance feet within the friction pyramid.
    const ForceQpTrot::WrenchBody& body = trot_.wrench_body(phase_.payload());  // the robot, or robot + payload (payload_model)
    const Mat3 I_W = R * body.inertia_B * R.transpose();
    const Vec3 c_W = R * body.com_B;
    FootVecs r;
    Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
    for (int l = 0; l < kNumLegs; ++l) {
      Vec3 contact = m.p_WF[l];
      contact.z() -= robot_.foot_radius;
      r.segment<3>(3 * l) = contact - x.segment<3>(sx::p) - c_W;
      if (stance[l]) {
        const Vec3 F = u_opt_.segment<3>(3 * l);
        w.head<3>() += F;
        w.tail<3>() += Vec3(r.segment<3>(3 * l)).cross(F);
      }
    }
    if (settings_.composite == Composite::nmpc_pid_qp) {
      w.head<3>() += (robot_.mass_total + phase_.payload().mass_kg) * a_pid;
      w.tail<3>() += I_W * (R * alpha_B);
    }
    legs.effort_limits(m, qp.efforts());
    const ForceQpStatus st = qp.solve(stance, r, w);
    if (st == ForceQpStatus::failed) ++qp_failures_;
    telemetry_.force_qp_path = force_qp_path(st, qp);
  }
  Input& F = F_;
  if (settings_.composite == Composite::nmpc) {
    F = u_opt_;
    for (int l = 0; l < kNumLegs; ++l)
      if (!stance[l]) F.segment<3>(3 * l).setZero();
  } else {
    F = qp.forces();
  }
  legs.apply(m, F, tau);
  if (residual_) {
    F_sum_ += F;
    ++F_count_;
  }

  fill_trot_telemetry(m, x, x_ref, stance, F);
}

void OpiPinnpcController::fill_trot_telemetry(const RobotMeasurement& m, const State& x, const State& x_ref,
                                              const std::array<bool, kNumLegs>& stance, const Input& F) noexcept {
  const LocomotionAssembly& legs = trot_.legs();
  const StanceForceQp& qp = trot_.qp();
  telemetry_.x = x;
  telemetry_.x_ref = x_ref;
  for (int l = 0; l < kNumLegs; ++l) {
    telemetry_.stance[l] = stance[l];
    telemetry_.u_cmd.segment<3>(3 * l) = stance[l] ? Vec3(F.segment<3>(3 * l)) : Vec3::Zero();
  }
  telemetry_.tracking = m.t >= legs.gait().start_time();
  telemetry_.effort_ratio = legs.effort_ratio();
  const bool nmpc = settings_.composite == Composite::nmpc;
  const bool rows = nmpc ? settings_.mpc.effort_steps > 0 : qp.settings().effort_limits;
  telemetry_.effort_bound_share = rows ? 1.0 - (nmpc ? settings_.mpc.effort_margin : qp.settings().effort_margin) : 1.0;
  phase_.fill_telemetry(telemetry_);
  telemetry_.p_est = mpc_->data().payload.tail<3>();
  if (residual_) {
    telemetry_.accel_residual = d_applied_;
    telemetry_.adaptation_resets = residual_->resets();
    telemetry_.adaptation_model_rms = std::sqrt(residual_->model_mean_square());
    telemetry_.adaptation_adapted_rms = std::sqrt(residual_->adapted_mean_square());
  }
}

}  // namespace pinnpc::control
