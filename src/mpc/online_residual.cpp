#include "mpc/online_residual.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "common/error.hpp"

namespace pinnpc::mpc {

namespace {

void check(bool ok, const char* field, const std::string& expected, double got) {
  if (!ok) throw InputError("online residual", field, "expected " + expected + ", got " + format_value(got));
}

// v clamped to the norm `bound`.
Vec3 clamp_norm(const Vec3& v, double bound) {
  const double n = v.norm();
  return n > bound ? Vec3(v * (bound / n)) : v;
}

}  // namespace

void OnlineResidualSettings::validate() const {
  check(features >= 0 && features <= 256, "features", "a number of features in [0, 256]", features);
  check(length_scale > 0.0 && std::isfinite(length_scale), "length_scale", "a length scale > 0", length_scale);
  check(forgetting >= 0.9 && forgetting <= 1.0, "forgetting", "a forgetting factor in [0.9, 1]", forgetting);
  check(prior_variance > 0.0 && std::isfinite(prior_variance), "prior_variance", "a variance > 0", prior_variance);
  check(trace_max > 0.0 && std::isfinite(trace_max), "trace_max", "a trace > 0", trace_max);
  check(innovation_clip > 0.0 && std::isfinite(innovation_clip), "innovation_clip", "a bound > 0", innovation_clip);
  check(max_linear >= 0.0 && std::isfinite(max_linear), "max_linear", "a bound >= 0 (m/s^2)", max_linear);
  check(max_angular >= 0.0 && std::isfinite(max_angular), "max_angular", "a bound >= 0 (rad/s^2)", max_angular);
  check(warmup >= 0, "warmup", "a number of updates >= 0", warmup);
  check(reset_ratio > 1.0 && std::isfinite(reset_ratio), "reset_ratio", "a ratio > 1", reset_ratio);
}

OnlineResidual::OnlineResidual(const OnlineResidualSettings& settings) : settings_(settings) {
  settings_.validate();
  const int F = settings_.features;
  n_ = F + 1;
  omega_.setZero(F, kInputs);
  bias_.setZero(F);
  std::mt19937_64 rng(settings_.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  for (int i = 0; i < F; ++i) {
    for (int j = 0; j < kInputs; ++j) omega_(i, j) = normal(rng) / settings_.length_scale;
    bias_(i) = phase(rng);
  }
  W_.setZero(n_, 6);
  P_.setZero(n_, n_);
  phi_.setZero(n_);
  phi_before_.setZero(n_);
  Pphi_.setZero(n_);
  clear();
}

void OnlineResidual::clear() noexcept {
  W_.setZero();
  P_.setZero();
  P_.diagonal().setConstant(settings_.prior_variance);
  since_reset_ = 0;
  ms_model_ = ms_adapted_ = 0.0;
}

void OnlineResidual::reset() noexcept { clear(); }

void OnlineResidual::features(const ResidualInput& in, Eigen::VectorXd& phi) const noexcept {
  const double yaw = in.x(sx::theta + 2), c = std::cos(yaw), s = std::sin(yaw);
  // world → yaw frame
  const auto to_yaw = [&](const Vec3& a) { return Vec3(c * a.x() + s * a.y(), -s * a.x() + c * a.y(), a.z()); };
  const Vec3 v = to_yaw(in.x.segment<3>(sx::v)), w = to_yaw(in.x.segment<3>(sx::w));
  Eigen::Matrix<double, kInputs, 1> z;
  z << v / 0.5, w, in.x(sx::theta) / 0.1, in.x(sx::theta + 1) / 0.1, in.F_W(2) / in.weight_N, in.F_W(5) / in.weight_N,
      in.F_W(8) / in.weight_N, in.F_W(11) / in.weight_N, in.stance[0] ? 1.0 : 0.0, in.stance[1] ? 1.0 : 0.0,
      in.stance[2] ? 1.0 : 0.0, in.stance[3] ? 1.0 : 0.0;
  phi(0) = 1.0;
  const int F = settings_.features;
  const double a = F > 0 ? std::sqrt(2.0 / F) : 0.0;
  for (int i = 0; i < F; ++i) phi(i + 1) = a * std::cos(omega_.row(i).dot(z) + bias_(i));
}

Vec6 OnlineResidual::raw(const Eigen::VectorXd& phi) const noexcept {
  Vec6 d = Vec6::Zero();
  for (int i = 0; i < n_; ++i) d.noalias() += phi(i) * W_.row(i).transpose();
  return d;
}

Vec6 OnlineResidual::residual(const ResidualInput& in) const noexcept {
  if (since_reset_ < settings_.warmup) return Vec6::Zero();
  features(in, phi_);
  const Vec6 d = raw(phi_);
  Vec6 out;
  out << clamp_norm(d.head<3>(), settings_.max_linear), clamp_norm(d.tail<3>(), settings_.max_angular);
  return out;
}

void OnlineResidual::update(const ResidualInput& before, const Vec6& applied, const State& x_meas,
                            const State& x_pred, double interval_s) noexcept {
  if (!(interval_s > 0.0) || !x_meas.allFinite() || !x_pred.allFinite()) return;
  features(before, phi_before_);
  const Vec6 y = (x_meas.tail<6>() - x_pred.tail<6>()) / interval_s;
  // The monitor: the model's error and the error with the correction the MPC used.
  const double lam = settings_.forgetting;
  ms_model_ = lam * ms_model_ + (1.0 - lam) * y.squaredNorm();
  ms_adapted_ = lam * ms_adapted_ + (1.0 - lam) * (y - applied).squaredNorm();
  ++updates_;
  if (since_reset_ >= settings_.warmup && ms_adapted_ > settings_.reset_ratio * ms_model_) {
    clear();
    ++resets_;
    return;
  }
  // RLS with forgetting (no forgetting while P's trace is above its bound).
  Vec6 e = y - raw(phi_before_);
  for (int i = 0; i < 6; ++i) e(i) = std::clamp(e(i), -settings_.innovation_clip, settings_.innovation_clip);
  const double l = P_.trace() > settings_.trace_max ? 1.0 : lam;
  Pphi_.noalias() = P_ * phi_before_;
  const double denom = l + phi_before_.dot(Pphi_);
  if (!(denom > 0.0) || !std::isfinite(denom)) return;
  for (int i = 0; i < n_; ++i) {
    const double ki = Pphi_(i) / denom;
    for (int c = 0; c < 6; ++c) W_(i, c) += ki * e(c);
  }
  // P = (P − (Pφ)(Pφ)ᵀ / denom) / l, kept symmetric
  for (int j = 0; j < n_; ++j)
    for (int i = 0; i < n_; ++i) P_(i, j) = (P_(i, j) - Pphi_(i) * Pphi_(j) / denom) / l;
  ++since_reset_;
}

}  // namespace pinnpc::mpc
