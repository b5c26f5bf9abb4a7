#include "ident/mass_estimator.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace pinnpc::ident {

namespace {
std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

void MassEstimatorSettings::validate() const {
  if (!(std::isfinite(time_constant) && time_constant > 0.0))
    throw InputError("", "identification.mass_time_constant", "expected a time > 0 s, got " + num(time_constant));
  if (!(std::isfinite(min_specific_force) && min_specific_force > 0.0))
    throw InputError("", "identification.min_specific_force",
                     "expected an acceleration > 0 m/s², got " + num(min_specific_force));
}

MassEstimator::MassEstimator(double robot_mass, const MassEstimatorSettings& settings)
    : settings_(settings), robot_mass_(robot_mass) {
  settings_.validate();
  if (!(std::isfinite(robot_mass) && robot_mass > 0.0))
    throw InputError("", "mass_total", "expected a robot mass > 0 kg, got " + num(robot_mass));
}

void MassEstimator::reset() noexcept {
  initialized_ = false;
  force_lp_ = acc_lp_ = 0.0;
}

void MassEstimator::update(double sum_Fz, double f_z, double dt) noexcept {
  if (!std::isfinite(sum_Fz) || !std::isfinite(f_z) || !std::isfinite(dt) || dt < 0.0) return;
  if (f_z < settings_.min_specific_force) return;
  if (!initialized_) {
    force_lp_ = sum_Fz;
    acc_lp_ = f_z;
    initialized_ = true;
    return;
  }
  // Exact discretization of the first-order low-pass for a sample held over dt.
  const double a = 1.0 - std::exp(-dt / settings_.time_constant);
  force_lp_ += a * (sum_Fz - force_lp_);
  acc_lp_ += a * (f_z - acc_lp_);
}

double MassEstimator::total_mass() const noexcept { return initialized_ ? force_lp_ / acc_lp_ : robot_mass_; }

}  // namespace pinnpc::ident
