#include "control/l1_adaptation.hpp"

#include <cmath>
#include <string>

#include "common/error.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kL1Settings = "l1 adaptation settings";

void require_positive(const Vec6& v, const char* field, const char* expected) {
  for (int i = 0; i < 6; ++i)
    require_setting(std::isfinite(v[i]) && v[i] > 0.0, kL1Settings, std::string(field) + "[" + std::to_string(i) + "]",
                    expected, v[i]);
}

}  // namespace

void L1AdaptationSettings::validate() const {
  require_setting(std::isfinite(sample_time) && sample_time > 0.0, kL1Settings, "sample_time", "a period > 0 s",
                  sample_time);
  require_positive(predictor_poles, "predictor_poles", "a pole > 0 1/s (A_s = -diag(a) Hurwitz)");
  require_positive(cutoff, "cutoff", "a cut-off frequency > 0 rad/s");
}

L1Adaptation::L1Adaptation(const L1AdaptationSettings& settings) : settings_(settings) {
  settings_.validate();
  const double T = settings_.sample_time;
  for (int i = 0; i < 6; ++i) {
    const double a = settings_.predictor_poles[i];
    e_[i] = std::exp(-a * T);
    phi_[i] = -std::expm1(-a * T) / a;  // (1 − e^{−aT}) / a without cancellation
    law_[i] = -e_[i] / phi_[i];
    beta_[i] = -std::expm1(-settings_.cutoff[i] * T);
    kappa_[i] = a * T / std::expm1(a * T);
  }
}

void L1Adaptation::reset(const Vec6& z, const Vec6& sigma0) noexcept {
  z_ = z;
  z_hat_ = z;
  z_err_.setZero();
  sigma_hat_.setZero();
  sigma_f_ = sigma0;
  predicted_ = true;
  sampled_ = false;
}

void L1Adaptation::update(const Vec6& z) noexcept {
  sampled_ = z.allFinite();
  if (!sampled_) {
    predicted_ = false;
    return;
  }
  z_ = z;
  if (!predicted_) {  // restart: no prediction of this sample
    z_hat_ = z;
    z_err_.setZero();
    sigma_hat_.setZero();
    return;
  }
  z_err_ = z_hat_ - z;
  sigma_hat_ = law_.cwiseProduct(z_err_);
  sigma_f_ += beta_.cwiseProduct(sigma_hat_ - sigma_f_);
  predicted_ = false;
}

void L1Adaptation::propagate(const Vec6& a_nom) noexcept {
  predicted_ = sampled_ && a_nom.allFinite();
  sampled_ = false;
  if (!predicted_) return;
  z_hat_ = z_ + settings_.sample_time * a_nom + e_.cwiseProduct(z_err_) + phi_.cwiseProduct(sigma_hat_);
}

}  // namespace pinnpc::control
