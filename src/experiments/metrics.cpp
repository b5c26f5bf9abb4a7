#include "experiments/metrics.hpp"

#include <algorithm>
#include <cmath>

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
  ++n_;
}

double EstimatorMetrics::rmse_position() const { return n_ ? std::sqrt(sum_sq_pos_ / n_) : 0.0; }
double EstimatorMetrics::rmse_velocity() const { return n_ ? std::sqrt(sum_sq_vel_ / n_) : 0.0; }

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
