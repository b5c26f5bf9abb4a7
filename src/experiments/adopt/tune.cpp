#include "experiments/adopt/tune.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/gain_multipliers.hpp"

namespace pinnpc::experiments::adoption {

namespace {
bool same_point(const GainPoint& a, const GainPoint& b) {
  for (const auto& [k, v] : a)
    if (std::abs(std::log(v / b.at(k))) > 1e-9) return false;
  return true;
}

bool in_range(double v) {  // with rounding's slack: 1000 reached by doublings stays in
  return v >= control::kGainMultiplierMin * (1.0 - 1e-12) && v <= control::kGainMultiplierMax * (1.0 + 1e-12);
}
}  // namespace

CoordinateSearch::CoordinateSearch(std::vector<std::string> params, int budget, const std::vector<GainPoint>& starts)
    : params_(std::move(params)), budget_(budget) {
  if (budget_ < 1) throw std::invalid_argument("CoordinateSearch: budget must be >= 1");
  for (const std::string& p : params_) best_[p] = 1.0;
  candidate_ = best_;
  std::vector<GainPoint> seen{best_};
  for (const GainPoint& s : starts) {
    GainPoint full = best_;
    for (const auto& [k, v] : s) {
      if (!(v > 0.0) || !std::isfinite(v)) throw std::invalid_argument("CoordinateSearch: a start's multiplier must be > 0");
      if (full.count(k)) full[k] = std::clamp(v, control::kGainMultiplierMin, control::kGainMultiplierMax);
    }
    bool fresh = true;
    for (const GainPoint& q : seen) fresh = fresh && !same_point(full, q);
    if (!fresh) continue;
    seen.push_back(full);
    starts_.push_back(full);
  }
}

std::optional<GainPoint> CoordinateSearch::next() const {
  if (static_cast<int>(history_.size()) >= budget_) return std::nullopt;
  if (!history_.empty() && params_.empty()) return std::nullopt;
  return candidate_;
}

void CoordinateSearch::report(double cost) {
  if (!next()) throw std::logic_error("CoordinateSearch::report: no point was pending");
  history_.emplace_back(candidate_, cost);
  const bool was_start = history_.size() > 1 && !starts_.empty() && same_point(candidate_, starts_.front());
  if (history_.size() == 1) {
    best_ = candidate_;
    best_cost_ = cost;
  } else if (was_start) {
    starts_.erase(starts_.begin());
    if (cost < best_cost_ - 1e-9) {
      best_ = candidate_;
      best_cost_ = cost;
    }
  } else if (cost < best_cost_ - 1e-9) {
    best_ = candidate_;
    best_cost_ = cost;
    moved_in_pass_ = true;
    ++param_;  // keep the move; the next parameter
    sign_ = 0;
  } else if (sign_ == 0) {
    sign_ = 1;
  } else {
    ++param_;
    sign_ = 0;
  }
  advance();
}

void CoordinateSearch::advance() {
  if (!starts_.empty()) {
    candidate_ = starts_.front();
    return;
  }
  if (params_.empty()) return;
  for (;;) {
    if (param_ >= params_.size()) {
      if (!moved_in_pass_) factor_ = std::sqrt(factor_);
      moved_in_pass_ = false;
      param_ = 0;
    }
    candidate_ = best_;
    double& v = candidate_[params_[param_]];
    v *= sign_ == 0 ? factor_ : 1.0 / factor_;
    if (in_range(v)) return;
    // Outside what a scenario accepts (control::kGainMultiplierMin … Max): taken as tried and
    // not better, without an evaluation.
    if (sign_ == 0) {
      sign_ = 1;
    } else {
      ++param_;
      sign_ = 0;
    }
  }
}

GainPoint CoordinateSearch::shown(const GainPoint& p) {
  GainPoint s;
  for (const auto& [k, v] : p)
    if (std::abs(v - 1.0) > 1e-9) s[k] = v;
  return s;
}

double tuning_cost(const std::vector<RunFigures>& runs) {
  if (runs.empty()) throw std::invalid_argument("tuning_cost: no runs");
  double c = 0.0;
  for (const RunFigures& r : runs) c += r.fell ? 200.0 : 1000.0 * (r.rmse_position_m + r.rmse_orientation_rad);
  return c / static_cast<double>(runs.size());
}

}  // namespace pinnpc::experiments::adoption
