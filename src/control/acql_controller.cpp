#include "control/acql_controller.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "control/payload.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kSource = "acql settings";

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) throw InputError(kSource, field, "expected " + expected + ", got " + num(got));
}

void require_gains(const Vec3& g, const char* field, bool positive) {
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(g(i)) && (positive ? g(i) > 0.0 : g(i) >= 0.0), std::string(field) + "[" + std::to_string(i) + "]",
            positive ? "a finite value > 0" : "a finite value ≥ 0", g(i));
}

Eigen::Matrix<double, 6, 12> build_wrench_matrix(const FootVecs& r) {
  Eigen::Matrix<double, 6, 12> A = Eigen::Matrix<double, 6, 12>::Zero();
  for (int l = 0; l < kNumLegs; ++l) {
    A.block<3, 3>(0, 3 * l).setIdentity();
    A.block<3, 3>(3, 3 * l) = skew(r.segment<3>(3 * l));
  }
  return A;
}

}  // namespace

qp::Settings default_acql_qp_settings() {
  qp::Settings s;
  s.eps_abs = 1e-4;
  s.eps_rel = 1e-4;
  s.max_iter = 400;
  s.check_termination = 5;
  s.warm_start = true;
  s.polish = false;
  return s;
}

void AcqlQpSettings::validate() const {
  require_gains(force_weight, "qp.force_weight", true);
  require_gains(moment_weight, "qp.moment_weight", true);
  require(std::isfinite(regularization) && regularization >= 0.0, "qp.regularization", "a value ≥ 0", regularization);
  require(std::isfinite(smoothing) && smoothing >= 0.0, "qp.smoothing", "a value ≥ 0", smoothing);
  require(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "qp.mu", "a friction coefficient in (0, 2]", mu);
  require(std::isfinite(fz_min) && fz_min >= 0.0, "qp.fz_min", "a force ≥ 0 N", fz_min);
  require(std::isfinite(fz_max) && fz_max > fz_min, "qp.fz_max", "a force > fz_min = " + num(fz_min) + " N", fz_max);
  qp.validate();
}

AcqlForceQp::AcqlForceQp(const AcqlQpSettings& settings) : settings_(settings) {
  settings_.validate();
  // P: the dense upper triangle (values from a nominal stance with zero lever arms).
  const FootVecs r0 = FootVecs::Zero();
  A_ = build_wrench_matrix(r0);
  Eigen::Matrix<double, 6, 1> S;
  S << settings_.force_weight, settings_.moment_weight;
  const Mat12 P_dense = A_.transpose() * S.asDiagonal() * A_ +
                        (settings_.regularization + settings_.smoothing + 1e-9) * Mat12::Identity();
  std::vector<Eigen::Triplet<double, int>> tp;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i <= j; ++i) tp.emplace_back(i, j, P_dense(i, j));
  P_.resize(12, 12);
  P_.setFromTriplets(tp.begin(), tp.end());
  P_.makeCompressed();
  // Constraints: per foot 5 rows (pyramid ×4, normal force).
  std::vector<Eigen::Triplet<double, int>> tc;
  const double mu = settings_.mu;
  for (int l = 0; l < kNumLegs; ++l) {
    const int r = 5 * l, c = 3 * l;
    tc.emplace_back(r + 0, c + 0, 1.0);
    tc.emplace_back(r + 0, c + 2, -mu);
    tc.emplace_back(r + 1, c + 0, 1.0);
    tc.emplace_back(r + 1, c + 2, mu);
    tc.emplace_back(r + 2, c + 1, 1.0);
    tc.emplace_back(r + 2, c + 2, -mu);
    tc.emplace_back(r + 3, c + 1, 1.0);
    tc.emplace_back(r + 3, c + 2, mu);
    tc.emplace_back(r + 4, c + 2, 1.0);
  }
  C_.resize(5 * kNumLegs, 12);
  C_.setFromTriplets(tc.begin(), tc.end());
  C_.makeCompressed();
  q_ = Eigen::VectorXd::Zero(12);
  l_ = Eigen::VectorXd::Zero(5 * kNumLegs);
  u_ = Eigen::VectorXd::Zero(5 * kNumLegs);
  for (int l = 0; l < kNumLegs; ++l) {
    l_.segment<5>(5 * l) << -qp::kInfinity, 0.0, -qp::kInfinity, 0.0, settings_.fz_min;
    u_.segment<5>(5 * l) << 0.0, qp::kInfinity, 0.0, qp::kInfinity, settings_.fz_max;
  }
  solver_.setup(P_, q_, C_, l_, u_, settings_.qp);
}

void AcqlForceQp::reset(const Input& F) noexcept {
  F_ = F;
  solver_.cold_start();
}

ForceQpStatus AcqlForceQp::solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
                                 const Eigen::Matrix<double, 6, 1>& w) noexcept {
  A_ = build_wrench_matrix(r);
  Eigen::Matrix<double, 6, 1> S;
  S << settings_.force_weight, settings_.moment_weight;
  const Eigen::Matrix<double, 12, 6> AtS = A_.transpose() * S.asDiagonal();
  const double diag = settings_.regularization + settings_.smoothing;
  // P values in the order of the pattern (column-major upper triangle).
  double* v = P_.valuePtr();
  int idx = 0;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i <= j; ++i) v[idx++] = AtS.row(i).dot(A_.col(j)) + (i == j ? diag + 1e-9 : 0.0);
  const Vec12 qv = -AtS * w - settings_.smoothing * F_;
  for (int i = 0; i < 12; ++i) q_(i) = qv(i);
  for (int l = 0; l < kNumLegs; ++l) {
    if (stance[l]) {
      l_.segment<5>(5 * l) << -qp::kInfinity, 0.0, -qp::kInfinity, 0.0, settings_.fz_min;
      u_.segment<5>(5 * l) << 0.0, qp::kInfinity, 0.0, qp::kInfinity, settings_.fz_max;
    } else {
      l_.segment<5>(5 * l).setZero();
      u_.segment<5>(5 * l).setZero();
    }
  }
  if (solver_.update_P_values(P_) != qp::UpdateStatus::ok || solver_.update_q(q_) != qp::UpdateStatus::ok ||
      solver_.update_bounds(l_, u_) != qp::UpdateStatus::ok)
    return ForceQpStatus::failed;
  const qp::Result& res = solver_.solve();
  if (res.status != qp::Status::solved && res.status != qp::Status::solved_inaccurate) return ForceQpStatus::failed;
  for (int i = 0; i < 12; ++i) F_(i) = res.x(i);
  for (int l = 0; l < kNumLegs; ++l)
    if (!stance[l]) F_.segment<3>(3 * l).setZero();
  return res.status == qp::Status::solved ? ForceQpStatus::solved : ForceQpStatus::inaccurate;
}

void AcqlSettings::validate() const {
  identification.validate();
  locomotion.validate();
  reference.validate();
  pid.validate(kSource);
  require(qp_decimation >= 1, "qp_decimation", "an integer ≥ 1", qp_decimation);
  qp.validate();
}

AcqlController::AcqlController(const RobotDescription& robot, const AcqlSettings& settings)
    : robot_(robot),
      settings_(settings),
      identification_(robot, settings.identification),
      legs_(robot, settings.locomotion),
      ref_(settings.reference),
      qp_(settings.qp),
      pid_(settings.pid) {
  settings_.validate();
  telemetry_.stance.fill(true);
}

void AcqlController::set_payload(double mass_kg, const Vec3& com_offset_B) {
  validate_payload(mass_kg, com_offset_B);
  oracle_mass_ = mass_kg;
  oracle_com_B_ = com_offset_B;
}

void AcqlController::reset(const RobotMeasurement& m) {
  estimator_.reset(m);
  yaw0_ = estimator_.state()(sx::theta + 2);
  identification_.reset(m);
  trotting_ = false;
  t_prev_ = m.t;
  pid_.reset();
  qp_failures_ = qp_solves_ = 0;
  ticks_to_qp_ = 0;
  m_p_ = 0.0;
  tau_p_W_.setZero();
  telemetry_ = identification_.telemetry();
  telemetry_.tracking = false;
  if (!settings_.identify) start_trot(m);
  update_payload_terms();
}

void AcqlController::start_trot(const RobotMeasurement& m) noexcept {
  trotting_ = true;
  trot_start_ = m.t;
  const State& x = estimator_.state();
  legs_.reset(m.t);
  ref_.start(m.t, x(sx::p), x(sx::p + 1), yaw0_);
  pid_.reset();
  ticks_to_qp_ = 0;
  Input F0 = Input::Zero();
  const double weight = (robot_.mass_total + m_p_) * kGravity;
  for (int l = 0; l < kNumLegs; ++l) F0(3 * l + 2) = weight / kNumLegs;
  qp_.reset(F0);
}

void AcqlController::update_payload_terms() noexcept {
  const Mat3 R = rotation_from_rpy(estimator_.state().segment<3>(sx::theta));
  if (settings_.mass_model) {
    m_p_ = oracle_mass_;
    r_p_B_ = oracle_com_B_;
    tau_p_W_ = (R * (oracle_com_B_ - robot_.com_B)).cross(Vec3(0.0, 0.0, -m_p_ * kGravity));
  } else if (settings_.identify) {
    const ident::PayloadIdentifier& id = identification_.identifier();
    m_p_ = std::max(0.0, id.payload_mass());
    r_p_B_ = id.offset_B();
    tau_p_W_ = id.payload_moment();
  } else {
    m_p_ = 0.0;
    r_p_B_.setZero();
    tau_p_W_.setZero();
  }
  legs_.set_foothold_shift(settings_.com_footholds ? payload_com_shift(robot_, m_p_, r_p_B_) : Vec3::Zero());
}

void AcqlController::step(const RobotMeasurement& m, Vec12& tau) noexcept {
  estimator_.update(m);
  if (!trotting_) {
    identification_.step(m, tau);
    telemetry_ = identification_.telemetry();
    if (identification_.done()) {
      update_payload_terms();
      start_trot(m);
    }
    if (!trotting_) {
      t_prev_ = m.t;
      return;
    }
  } else if (settings_.identify && settings_.identification.ident.continuous) {
    identification_.observe(m);
  }
  trot_step(m, tau);
  t_prev_ = m.t;
}

void AcqlController::trot_step(const RobotMeasurement& m, Vec12& tau) noexcept {
  const double dt = std::max(0.0, m.t - t_prev_);
  const State& x = estimator_.state();
  const State x_ref = ref_.at(m.t);
  const bool switched = legs_.plan(m, x, x_ref);
  if (settings_.mass_model || settings_.identification.ident.continuous) update_payload_terms();

  const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
  Vec3 a_des, alpha_B;
  pid_.update(x, x_ref, dt, a_des, alpha_B);
  // Desired wrench of the feet about the nominal CoM.
  const Mat3 I_W = R * robot_.inertia_B * R.transpose();
  const Vec3 c_W = R * robot_.com_B;
  const Vec3 tau_legs = ident::legs_weight_moment(robot_.mass_total, R, m.com_robot_B, robot_.com_B);
  Eigen::Matrix<double, 6, 1> w;
  w.head<3>() = (robot_.mass_total + m_p_) * (a_des + Vec3(0.0, 0.0, kGravity));
  w.tail<3>() = I_W * (R * alpha_B) - tau_p_W_ - tau_legs;

  if (ticks_to_qp_ <= 0 || switched) {
    std::array<bool, kNumLegs> stance{};
    FootVecs r;
    for (int l = 0; l < kNumLegs; ++l) {
      stance[l] = legs_.stance(l);
      Vec3 contact = m.p_WF[l];
      contact.z() -= robot_.foot_radius;
      r.segment<3>(3 * l) = contact - x.segment<3>(sx::p) - c_W;
    }
    const ForceQpStatus st = qp_.solve(stance, r, w);
    ++qp_solves_;
    if (st == ForceQpStatus::failed) ++qp_failures_;
    ticks_to_qp_ = settings_.qp_decimation;
  }
  --ticks_to_qp_;
  const Input& F = qp_.forces();
  legs_.apply(m, F, tau);

  telemetry_.x = x;
  telemetry_.x_ref = x_ref;
  for (int l = 0; l < kNumLegs; ++l) {
    telemetry_.stance[l] = legs_.stance(l);
    telemetry_.u_cmd.segment<3>(3 * l) = legs_.stance(l) ? Vec3(F.segment<3>(3 * l)) : Vec3::Zero();
  }
  telemetry_.tracking = true;
  telemetry_.mpc_ms = -1.0;
  const ident::PayloadIdentifier& id = identification_.identifier();
  telemetry_.mass_est_kg = settings_.mass_model ? oracle_mass_ : id.payload_mass();
  telemetry_.p_est = settings_.mass_model ? Vec3(I_W.inverse() * tau_p_W_) : id.payload_p();
  telemetry_.offset_est_m = settings_.mass_model ? oracle_com_B_ : id.offset_B();
  telemetry_.identification_done = id.done();
  telemetry_.identification_settled_s = id.settled_time();
}

}  // namespace pinnpc::control
