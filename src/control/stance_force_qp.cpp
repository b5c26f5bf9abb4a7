#include "control/stance_force_qp.hpp"

#include <cmath>
#include <sstream>
#include <vector>

#include "common/error.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kSource = "stance force qp settings";

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  require_setting(ok, kSource, field, expected, got);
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

qp::Settings default_stance_force_qp_settings() {
  qp::Settings s;
  s.eps_abs = 1e-4;
  s.eps_rel = 1e-4;
  s.max_iter = 400;
  s.check_termination = 5;
  s.warm_start = true;
  s.polish = false;
  return s;
}

void StanceForceQpSettings::validate() const {
  require_gains(force_weight, "qp.force_weight", true);
  require_gains(moment_weight, "qp.moment_weight", true);
  require(std::isfinite(regularization) && regularization >= 0.0, "qp.regularization", "a value ≥ 0", regularization);
  require(std::isfinite(smoothing) && smoothing >= 0.0, "qp.smoothing", "a value ≥ 0", smoothing);
  require(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "qp.mu", "a friction coefficient in (0, 2]", mu);
  require(std::isfinite(fz_min) && fz_min >= 0.0, "qp.fz_min", "a force ≥ 0 N", fz_min);
  require(std::isfinite(fz_max) && fz_max > fz_min, "qp.fz_max", "a force > fz_min = " + format_value(fz_min) + " N", fz_max);
  qp.validate();
}

StanceForceQp::StanceForceQp(const StanceForceQpSettings& settings) : settings_(settings) {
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

void StanceForceQp::reset(const Input& F) noexcept {
  F_ = F;
  solver_.cold_start();
}

ForceQpStatus StanceForceQp::solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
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

}  // namespace pinnpc::control
