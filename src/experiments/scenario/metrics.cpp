#include "experiments/scenario/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/rotation.hpp"

namespace pinnpc::experiments {

void TrackingMetrics::add(const State& x, const State& x_ref) {
  const Vec3 ep = x.segment<3>(sx::p) - x_ref.segment<3>(sx::p);
  const Vec3 eo = wrap_angles(x.segment<3>(sx::theta) - x_ref.segment<3>(sx::theta));
  sum_sq_pos_ += ep.cwiseAbs2();
  sum_sq_rpy_ += eo.cwiseAbs2();
  max_pos_ = std::max(max_pos_, ep.norm());
  ++n_;
}

double TrackingMetrics::rmse_position() const { return n_ ? std::sqrt(sum_sq_pos_.sum() / n_) : 0.0; }
double TrackingMetrics::rmse_orientation() const { return n_ ? std::sqrt(sum_sq_rpy_.sum() / n_) : 0.0; }
Vec3 TrackingMetrics::rmse_xyz() const { return n_ ? Vec3((sum_sq_pos_ / n_).cwiseSqrt()) : Vec3::Zero(); }
Vec3 TrackingMetrics::rmse_rpy() const { return n_ ? Vec3((sum_sq_rpy_ / n_).cwiseSqrt()) : Vec3::Zero(); }

void EstimatorMetrics::add(const State& x_est, const State& x_true) {
  sum_sq_pos_ += (x_est.segment<3>(sx::p) - x_true.segment<3>(sx::p)).squaredNorm();
  sum_sq_vel_ += (x_est.segment<3>(sx::v) - x_true.segment<3>(sx::v)).squaredNorm();
  sum_sq_ori_ += wrap_angles(x_est.segment<3>(sx::theta) - x_true.segment<3>(sx::theta)).squaredNorm();
  ++n_;
}

double EstimatorMetrics::rmse_position() const { return n_ ? std::sqrt(sum_sq_pos_ / n_) : 0.0; }
double EstimatorMetrics::rmse_velocity() const { return n_ ? std::sqrt(sum_sq_vel_ / n_) : 0.0; }
double EstimatorMetrics::rmse_orientation() const { return n_ ? std::sqrt(sum_sq_ori_ / n_) : 0.0; }

void MotorSaturation::add(const Vec12& tau, const Vec12& limit, const std::array<bool, kNumLegs>& stance,
                          const Vec12& effort_ratio, double effort_bound_share) {
  constexpr double kAtLimit = 1.0 - 1e-9;  // |τ| of a clipped command equals the limit
  constexpr double kAtBound = 0.99;        // within 1 % of the force QP's effort bound
  for (int leg = 0; leg < kNumLegs; ++leg) {
    bool any = false;
    std::array<bool, kJointsPerLeg> at{};
    for (int j = 0; j < kJointsPerLeg; ++j) {
      const int q = kJointsPerLeg * leg + j;
      at[j] = std::abs(tau[q]) >= kAtLimit * limit[q];
      any = any || at[j];
    }
    if (!stance[leg]) {
      ++n_swing_;
      swing_at_limit_ += any ? 1 : 0;
      continue;
    }
    ++n_stance_;
    at_limit_ += any ? 1 : 0;
    for (int j = 0; j < kJointsPerLeg; ++j) joint_at_limit_[j] += at[j] ? 1 : 0;
    if (effort_bound_share > 0.0) {
      const double demand = effort_ratio.segment<3>(kJointsPerLeg * leg).maxCoeff();
      ++n_reported_;
      at_bound_ += demand >= kAtBound * effort_bound_share ? 1 : 0;
      demand_max_ = std::max(demand_max_, demand);
    }
  }
}

double MotorSaturation::share() const {
  return n_stance_ ? static_cast<double>(at_limit_) / static_cast<double>(n_stance_) : 0.0;
}

Vec3 MotorSaturation::share_by_joint() const {
  Vec3 s = Vec3::Zero();
  if (n_stance_)
    for (int j = 0; j < kJointsPerLeg; ++j)
      s[j] = static_cast<double>(joint_at_limit_[j]) / static_cast<double>(n_stance_);
  return s;
}

double MotorSaturation::swing_share() const {
  return n_swing_ ? static_cast<double>(swing_at_limit_) / static_cast<double>(n_swing_) : 0.0;
}

nlohmann::json MotorSaturation::to_json() const {
  const Vec3 by = share_by_joint();
  nlohmann::json joints;
  for (int j = 0; j < kJointsPerLeg; ++j) joints[kLegJointNames[j]] = by[j];
  const bool reported = n_reported_ > 0;
  return {{"stance_samples", n_stance_},
          {"share", share()},
          {"share_by_joint", joints},
          {"swing_share", swing_share()},
          {"at_effort_bound_share", reported ? nlohmann::json(static_cast<double>(at_bound_) / n_reported_)
                                             : nlohmann::json(nullptr)},
          {"demand_max", reported ? nlohmann::json(demand_max_) : nlohmann::json(nullptr)}};
}

std::string motor_saturation_warning(const nlohmann::json& metrics, double threshold) {
  if (!metrics.contains("motor_saturation")) return "";
  const nlohmann::json& s = metrics.at("motor_saturation");
  const double share = s.at("share").get<double>();
  if (!(share > threshold)) return "";
  char line[320];
  const nlohmann::json& j = s.at("share_by_joint");
  std::snprintf(line, sizeof line,
                "warning: motors at their effort limit in %.1f %% of stance samples (HAA %.1f, HFE %.1f, KFE %.1f %%; "
                "above %.0f %%): the gait asks more than the motors give (metrics.json motor_saturation)",
                100.0 * share, 100.0 * j.at("HAA").get<double>(), 100.0 * j.at("HFE").get<double>(),
                100.0 * j.at("KFE").get<double>(), 100.0 * threshold);
  return line;
}

TimingStats timing_stats(std::vector<double> s) {
  TimingStats t;
  t.count = s.size();
  if (s.empty()) return t;
  std::sort(s.begin(), s.end());
  const auto at = [&](double q) {
    const double pos = q * (s.size() - 1);
    const auto lo = static_cast<std::size_t>(std::floor(pos));
    const auto hi = std::min(lo + 1, s.size() - 1);
    return s[lo] + (pos - lo) * (s[hi] - s[lo]);
  };
  t.median = at(0.5);
  t.p99 = at(0.99);
  t.max = s.back();
  double sum = 0.0;
  for (double v : s) sum += v;
  t.mean = sum / s.size();
  return t;
}

nlohmann::json to_json(const TimingStats& s) {
  if (s.count == 0)
    return {{"median", nullptr}, {"p99", nullptr}, {"max", nullptr}, {"mean", nullptr}, {"count", 0}};
  return {{"median", s.median}, {"p99", s.p99}, {"max", s.max}, {"mean", s.mean}, {"count", s.count}};
}

nlohmann::json to_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace pinnpc::experiments
