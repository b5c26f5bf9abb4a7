#include "locomotion/gait_scheduler.hpp"

#include <algorithm>
#include <cmath>

#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

void GaitSettings::validate() const {
  require(type == GaitType::stand || type == GaitType::trot, "GaitSettings", "type", "stand or trot",
          static_cast<double>(type));
  require(finite(period) && period > 0.0, "GaitSettings", "period", "a period > 0 s", period);
  require(finite(duty) && duty > 0.0 && duty < 1.0, "GaitSettings", "duty", "a fraction in (0, 1)", duty);
  require(finite(t_start), "GaitSettings", "t_start", "a finite time", t_start);
  require(sampling == HorizonSampling::step_start || sampling == HorizonSampling::step_midpoint,
          "GaitSettings", "sampling", "step_start or step_midpoint", static_cast<double>(sampling));
}

GaitSettings gait_settings_from_config(const ConfigNode& gait) {
  GaitSettings s;
  const std::string type = gait.get_string("type");
  if (type == "trot") {
    s.type = GaitType::trot;
  } else if (type == "stand") {
    s.type = GaitType::stand;
  } else {
    gait.fail("type", "expected trot or stand, got '" + type + "'");
  }
  s.period = gait.get_double("period", s.period);
  if (!(std::isfinite(s.period) && s.period > 0.0))
    gait.fail("period", "expected a period > 0 s, got " + detail::number(s.period));
  s.duty = gait.get_double("duty", s.duty);
  if (!(std::isfinite(s.duty) && s.duty > 0.0 && s.duty < 1.0))
    gait.fail("duty", "expected a fraction in (0, 1), got " + detail::number(s.duty));
  gait.finish();
  s.validate();
  return s;
}

GaitScheduler::GaitScheduler(const GaitSettings& settings) : settings_(settings) {
  settings_.validate();
  if (settings_.type == GaitType::trot) offset_ = {0.0, 0.5, 0.5, 0.0};  // LF, RF, LH, RH
}

bool GaitScheduler::running(double t) const noexcept {
  return settings_.type != GaitType::stand && t >= settings_.t_start;
}

double GaitScheduler::stance_duration() const noexcept {
  if (settings_.type == GaitType::stand) return std::numeric_limits<double>::infinity();
  return settings_.duty * settings_.period;
}

double GaitScheduler::swing_duration() const noexcept {
  if (settings_.type == GaitType::stand) return 0.0;
  return (1.0 - settings_.duty) * settings_.period;
}

LegPhase GaitScheduler::leg_phase(int leg, double t) const noexcept {
  LegPhase lp;
  if (settings_.type == GaitType::stand) return lp;
  const double T = settings_.period, duty = settings_.duty, c0 = offset_[leg];
  if (t < settings_.t_start) {
    // Standing before the start; the first switch is the leg's first lift-off.
    lp.remaining = (settings_.t_start - t) + (c0 < duty ? (duty - c0) * T : 0.0);
    return lp;
  }
  const double x = (t - settings_.t_start) / T + c0;
  const double c = x - std::floor(x);
  lp.cycle = c;
  if (c < duty) {
    lp.stance = true;
    lp.phase = std::min(c / duty, std::nextafter(1.0, 0.0));
    lp.remaining = (duty - c) * T;
  } else {
    lp.stance = false;
    lp.phase = std::min((c - duty) / (1.0 - duty), std::nextafter(1.0, 0.0));
    lp.remaining = (1.0 - c) * T;
  }
  return lp;
}

bool GaitScheduler::stance(int leg, double t) const noexcept { return leg_phase(leg, t).stance; }

void GaitScheduler::contact_schedule(double t0, double dt, int N, ContactSchedule& out) const noexcept {
  out.N = std::clamp(N, 0, kMaxHorizon);
  out.t0 = t0;
  out.dt = dt;
  const double shift = settings_.sampling == HorizonSampling::step_midpoint ? 0.5 : 0.0;
  for (int k = 0; k < out.N; ++k) {
    const double tk = t0 + (k + shift) * dt;
    for (int leg = 0; leg < kNumLegs; ++leg) out.stance[k][leg] = stance(leg, tk);
  }
}

}  // namespace pinnpc::locomotion
