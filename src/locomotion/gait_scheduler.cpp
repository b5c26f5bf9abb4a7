#include "locomotion/gait_scheduler.hpp"

#include <algorithm>
#include <cmath>

#include "common/text.hpp"
#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

namespace {

struct GaitEntry {
  GaitType type;
  const char* name;
  std::array<double, kNumLegs> offset;  // cycle phase offsets LF, RF, LH, RH
  double period;                        // s, default
  double duty;                          // default
  double min_duty;                      // smallest accepted duty (> 0 means "any fraction > 0")
};

// The one table of the gaits (docs/locomotion.md "Gaits": offsets, order, defaults, reasons).
constexpr std::array<GaitEntry, 5> kGaits{{
    {GaitType::stand, "stand", {0.0, 0.0, 0.0, 0.0}, 0.4, 0.5, 0.0},
    {GaitType::trot, "trot", {0.0, 0.5, 0.5, 0.0}, 0.4, 0.5, 0.0},
    {GaitType::pace, "pace", {0.0, 0.5, 0.0, 0.5}, 0.25, 0.6, 0.0},
    {GaitType::bound, "bound", {0.0, 0.0, 0.5, 0.5}, 0.25, 0.7, 0.0},
    // Lift-off of a leg at cycle phase `duty`, i.e. (duty − offset) T after t_start: with
    // duty 0.75 LH at 0, LF at T/4, RH at T/2, RF at 3T/4.
    {GaitType::walk, "walk", {0.5, 0.0, 0.75, 0.25}, 0.8, 0.75, 0.75},
}};

const GaitEntry* entry(GaitType type) noexcept {
  for (const GaitEntry& e : kGaits)
    if (e.type == type) return &e;
  return nullptr;
}

}  // namespace

const char* to_string(GaitType type) noexcept {
  const GaitEntry* e = entry(type);
  return e ? e->name : "unknown";
}

std::optional<GaitType> gait_type_from_string(const std::string& name) {
  for (const GaitEntry& e : kGaits)
    if (name == e.name) return e.type;
  return std::nullopt;
}

const char* gait_type_names() noexcept { return "stand, trot, pace, bound or walk"; }

double min_duty(GaitType type) noexcept {
  const GaitEntry* e = entry(type);
  return e ? e->min_duty : 0.0;
}

GaitSettings default_gait_settings(GaitType type) noexcept {
  GaitSettings s;
  s.type = type;
  if (const GaitEntry* e = entry(type)) {
    s.period = e->period;
    s.duty = e->duty;
  }
  return s;
}

void GaitSettings::validate() const {
  require(entry(type) != nullptr, "GaitSettings", "type", "stand, trot, pace, bound or walk",
          static_cast<double>(type));
  require(finite(period) && period > 0.0, "GaitSettings", "period", "a period > 0 s", period);
  require(finite(duty) && duty > 0.0 && duty < 1.0, "GaitSettings", "duty", "a fraction in (0, 1)", duty);
  if (min_duty(type) > 0.0)
    require(duty >= min_duty(type), "GaitSettings", "duty",
            (std::string("a fraction in [") + format_general(min_duty(type), 6) + ", 1) for " + to_string(type)).c_str(),
            duty);
  require(finite(t_start), "GaitSettings", "t_start", "a finite time", t_start);
  require(sampling == HorizonSampling::step_start || sampling == HorizonSampling::step_midpoint,
          "GaitSettings", "sampling", "step_start or step_midpoint", static_cast<double>(sampling));
}

GaitSettings gait_settings_from_config(const ConfigNode& gait) {
  const std::string name = gait.get_string("type");
  const std::optional<GaitType> type = gait_type_from_string(name);
  if (!type) gait.fail("type", std::string("expected ") + gait_type_names() + ", got '" + name + "'");
  GaitSettings s = default_gait_settings(*type);
  s.period = gait.get_double("period", s.period);
  if (!(std::isfinite(s.period) && s.period > 0.0))
    gait.fail("period", "expected a period > 0 s, got " + format_general(s.period, 6));
  s.duty = gait.get_double("duty", s.duty);
  if (!(std::isfinite(s.duty) && s.duty > 0.0 && s.duty < 1.0))
    gait.fail("duty", "expected a fraction in (0, 1), got " + format_general(s.duty, 6));
  if (s.duty < min_duty(s.type))
    gait.fail("duty", "expected a fraction in [" + format_general(min_duty(s.type), 6) + ", 1) for " + name +
                          ", got " + format_general(s.duty, 6));
  gait.finish();
  s.validate();
  return s;
}

GaitScheduler::GaitScheduler(const GaitSettings& settings) : settings_(settings) {
  settings_.validate();
  offset_ = entry(settings_.type)->offset;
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
