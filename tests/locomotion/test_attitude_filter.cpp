// AttitudeFilter: exact on exact data, its noise and bias errors against the steady-state
// formulas of a first-order filter with the gain it settles at, and its settings' errors.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "common/error.hpp"
#include "locomotion/attitude_filter.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {

constexpr double kDt = 0.001;  // s

// The rotation vector of R_aᵀ R_b (rad), the torso-frame error between two orientations.
Vec3 error_B(const Quat& a, const Quat& b) {
  const Eigen::AngleAxisd aa(a.conjugate() * b);
  return aa.angle() * aa.axis();
}

// rad/s, torso frame: a tumbling rate (every axis moves).
Vec3 rate_B(double t) { return Vec3(0.6 * std::sin(2.1 * t), -0.4 * std::cos(1.3 * t), 0.5 + 0.2 * std::sin(0.7 * t)); }

// The truth over one tick from t: 20 substeps of the exact rate (the filter sees the rate at the
// ticks only: its trapezoid is off by O(dt³) per tick).
Quat step(Quat q, double t) {
  constexpr int kSub = 20;
  for (int i = 0; i < kSub; ++i) {
    const Vec3 phi = rate_B(t + (i + 0.5) * kDt / kSub) * (kDt / kSub);
    q = (q * Quat(Eigen::AngleAxisd(phi.norm(), phi.normalized()))).normalized();
  }
  return q;
}

Quat noisy(const Quat& q, double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Vec3 d(sigma * n(rng), sigma * n(rng), sigma * n(rng));
  return (q * Quat(Eigen::AngleAxisd(d.norm(), d.normalized()))).normalized();
}

}  // namespace

// The trapezoid's error per tick is ≈ dt³ (|ω̈| + |ω| |ω̇|) / 12 (≤ 0.35 nrad for rate_B: |ω̈| ≤ 2.8,
// |ω| ≤ 1.0, |ω̇| ≤ 1.4); the correction removes it at the rate K per tick, so the error stays
// below that over K (K ≈ 0.031 at the defaults): ≤ 11 nrad.
TEST(AttitudeFilter, FollowsExactDataWithinTheTrapezoidsError) {
  AttitudeFilter f;
  Quat q = Quat(Eigen::AngleAxisd(0.4, Vec3(1.0, 2.0, -1.0).normalized()));
  f.reset(q, rate_B(0.0));
  double worst = 0.0;
  for (int k = 0; k < 5000; ++k) {
    q = step(q, k * kDt);
    f.update(rate_B((k + 1) * kDt), q, kDt);
    worst = std::max(worst, error_B(f.quat_WB(), q).norm());
  }
  std::printf("worst error %.3e rad\n", worst);
  EXPECT_LT(worst, 1.2e-8);
}

TEST(AttitudeFilter, WhiteOrientationNoiseFallsAsTheSteadyGainPredicts) {
  // σ_m = 1 mrad of white orientation noise, 0.0055 rad/s of gyro noise per 1 kHz sample (the
  // campaigns' sensors). At a constant gain K the error per axis obeys
  // e⁺ = (1 − K)(e + w) + K v, var(v) = σ_m², w the trapezoid's gyro noise (σ_g dt / 2)(n_k + n_k+1):
  // var(w) = σ_g² dt² / 2 and, to first order in K, the stationary variance is
  // ((1 − K)² σ_g² dt² / 2 + K² σ_m²) / (1 − (1 − K)²) (the lag-one correlation of w adds O(K)).
  const double sigma_m = 1e-3, sigma_g = 0.0055;
  AttitudeFilter f(AttitudeFilterSettings{1e-3, sigma_m});
  std::mt19937_64 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  Quat q = Quat::Identity();
  f.reset(noisy(q, sigma_m, rng), rate_B(0.0));
  double sum_sq = 0.0, sum_sq_raw = 0.0;
  int count = 0;
  for (int k = 0; k < 40000; ++k) {
    q = step(q, k * kDt);
    const Vec3 w = rate_B((k + 1) * kDt);
    const Vec3 w_meas = w + sigma_g * Vec3(n(rng), n(rng), n(rng));
    const Quat q_meas = noisy(q, sigma_m, rng);
    f.update(w_meas, q_meas, kDt);
    if (k < 2000) continue;  // the gain has settled after ≈ 10 time constants
    sum_sq += error_B(f.quat_WB(), q).squaredNorm() / 3.0;
    sum_sq_raw += error_B(q_meas, q).squaredNorm() / 3.0;
    ++count;
  }
  const double K = f.gain();
  const double predicted = std::sqrt((0.5 * std::pow((1.0 - K) * sigma_g * kDt, 2) + K * K * sigma_m * sigma_m) /
                                     (1.0 - (1.0 - K) * (1.0 - K)));
  const double rms = std::sqrt(sum_sq / count), raw = std::sqrt(sum_sq_raw / count);
  std::printf("K %.4f: filtered %.3e rad per axis (predicted %.3e), raw %.3e\n", K, rms, predicted, raw);
  EXPECT_NEAR(K, 1e-3 * std::sqrt(kDt) / sigma_m, 0.1 * K);  // K ≈ σ_p √dt / σ_m
  EXPECT_NEAR(rms, predicted, 0.05 * predicted);
  EXPECT_NEAR(raw, sigma_m, 0.02 * sigma_m);
  EXPECT_LT(rms, 0.2 * raw);
}

TEST(AttitudeFilter, AConstantGyroBiasLagsByTheFiltersTimeConstant) {
  // e⁺ = (1 − K)(e + b dt): the stationary error is (1 − K) b dt / K on the biased axis, for a
  // torso at rest (a turning torso carries the lag into the other axes by ≈ |ω| dt / K).
  AttitudeFilter f;
  const Vec3 bias(0.0, 0.02, 0.0);  // rad/s
  const Quat q(Eigen::AngleAxisd(0.3, Vec3(0.0, 0.0, 1.0)));
  f.reset(q, bias);
  for (int k = 0; k < 5000; ++k) f.update(bias, q, kDt);
  const double K = f.gain();
  const double expected = (1.0 - K) * bias.y() * kDt / K;
  const Vec3 e = error_B(q, f.quat_WB());
  EXPECT_NEAR(e.y(), expected, 0.02 * expected);
  EXPECT_LT(std::hypot(e.x(), e.z()), 1e-3 * expected);
}

TEST(AttitudeFilter, ZeroMeasurementNoiseIsTheImusOrientation) {
  AttitudeFilter f(AttitudeFilterSettings{1e-3, 0.0});
  std::mt19937_64 rng(3);
  Quat q = Quat::Identity();
  f.reset(q);
  for (int k = 0; k < 100; ++k) {
    q = step(q, k * kDt);
    const Quat q_meas = noisy(q, 1e-3, rng);
    f.update(Vec3(1.0, 1.0, 1.0), q_meas, kDt);  // a wrong gyro must not matter
    EXPECT_LT(error_B(f.quat_WB(), q_meas).norm(), 1e-12);
  }
}

TEST(AttitudeFilter, BadSettingsNameTheField) {
  const auto message = [](const AttitudeFilterSettings& s) {
    try {
      AttitudeFilter f(s);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message({0.0, 1e-3}).find("process_attitude"), std::string::npos);
  EXPECT_NE(message({std::nan(""), 1e-3}).find("process_attitude"), std::string::npos);
  EXPECT_NE(message({1e-3, -1e-3}).find("meas_attitude"), std::string::npos);
  EXPECT_NE(message({1e-3, INFINITY}).find("meas_attitude"), std::string::npos);
  EXPECT_EQ(message({1e-3, 0.0}), "no error");
}
