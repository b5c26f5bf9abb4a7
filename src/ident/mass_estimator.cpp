#include "ident/mass_estimator.hpp"

#include <algorithm>
#include <cmath>

#include "common/error.hpp"
#include "common/text.hpp"

namespace pinnpc::ident {

namespace {
}  // namespace

void MassEstimatorSettings::validate() const {
  if (!(std::isfinite(time_constant) && time_constant > 0.0))
    throw InputError("", "identification.mass_time_constant", "expected a time > 0 s, got " + format_general(time_constant, 6));
  if (!(std::isfinite(min_specific_force) && min_specific_force > 0.0))
    throw InputError("", "identification.min_specific_force",
                     "expected an acceleration > 0 m/s², got " + format_general(min_specific_force, 6));
}

MassEstimator::MassEstimator(double robot_mass, const MassEstimatorSettings& settings)
    : settings_(settings), robot_mass_(robot_mass) {
  settings_.validate();
  if (!(std::isfinite(robot_mass) && robot_mass > 0.0))
    throw InputError("", "mass_total", "expected a robot mass > 0 kg, got " + format_general(robot_mass, 6));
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

void WindowMassSettings::validate() const {
  if (!(std::isfinite(block_time) && block_time > 0.0))
    throw InputError("", "identification.trot_block_time", "expected a time > 0 s, got " + format_general(block_time, 6));
  if (!(std::isfinite(window) && window >= block_time * (1.0 - 1e-9) &&
        window <= WindowMassEstimator::kMaxBlocks * block_time * (1.0 + 1e-9)))
    throw InputError("", "identification.trot_window",
                     "expected a time in [" + format_general(block_time, 6) + ", " + format_general(WindowMassEstimator::kMaxBlocks * block_time, 6) +
                         "] s, got " + format_general(window, 6));
}

WindowMassEstimator::WindowMassEstimator(double robot_mass, const WindowMassSettings& settings)
    : settings_(settings), robot_mass_(robot_mass) {
  settings_.validate();
  if (!(std::isfinite(robot_mass) && robot_mass > 0.0))
    throw InputError("", "mass_total", "expected a robot mass > 0 kg, got " + format_general(robot_mass, 6));
  blocks_ = std::max(1, std::min(kMaxBlocks, static_cast<int>(std::lround(settings_.window / settings_.block_time))));
}

void WindowMassEstimator::reset() noexcept {
  head_ = stored_ = 0;
  acc_F_ = acc_f_ = acc_t_ = 0.0;
  completed_ = false;
  payload_ = 0.0;
}

void WindowMassEstimator::update(double sum_Fz, double f_z, double dt, double min_specific_force) noexcept {
  completed_ = false;
  if (!std::isfinite(sum_Fz) || !std::isfinite(f_z) || !std::isfinite(dt) || dt < 0.0) return;
  if (f_z < min_specific_force) return;
  acc_F_ += dt * sum_Fz;
  acc_f_ += dt * f_z;
  acc_t_ += dt;
  if (acc_t_ < settings_.block_time - 1e-12) return;
  F_[head_] = acc_F_;
  f_[head_] = acc_f_;
  head_ = (head_ + 1) % blocks_;
  if (stored_ < blocks_) ++stored_;
  acc_F_ = acc_f_ = acc_t_ = 0.0;
  double sF = 0.0, sf = 0.0;
  for (int b = 0; b < stored_; ++b) {
    sF += F_[b];
    sf += f_[b];
  }
  if (sf > 0.0) payload_ = sF / sf - robot_mass_;
  completed_ = true;
}

double MassEstimator::total_mass() const noexcept { return initialized_ ? force_lp_ / acc_lp_ : robot_mass_; }

}  // namespace pinnpc::ident
