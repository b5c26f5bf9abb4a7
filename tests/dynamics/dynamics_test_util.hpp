#pragma once
// Seeded random samples of SRB model arguments and central finite differences, shared by
// the dynamics tests.
#include <random>

#include "common/rotation.hpp"
#include "dynamics/srb_model.hpp"

namespace pinnpc::dynamics::test_util {

// Central-difference step and the tolerance of the derivative checks against it.
inline constexpr double kFdStep = 1e-6;
inline constexpr double kFdTol = 1e-6;

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  Vec3 vec3(double lo, double hi) { return {uniform(lo, hi), uniform(lo, hi), uniform(lo, hi)}; }

  // A rotated, non-diagonal inertia of a torso-sized body (kg·m²).
  Mat3 inertia() {
    const Mat3 Q = rotation_from_rpy(vec3(-3.0, 3.0));
    const Vec3 d(uniform(1.0, 1.2), uniform(2.2, 2.6), uniform(2.7, 3.1));  // d.z ≤ d.x + d.y
    return Q * d.asDiagonal() * Q.transpose();
  }

  SrbParams params(bool gyroscopic, bool com_offset) {
    SrbParams p;
    p.mass = uniform(40.0, 60.0);
    p.inertia_B = inertia();
    p.com_B = com_offset ? vec3(-0.06, 0.06) : Vec3::Zero();
    p.gyroscopic = gyroscopic;
    return p;
  }

  // |roll|, |pitch| ≤ 0.7 rad keeps E(Θ) well conditioned.
  State state() {
    State x;
    x.segment<3>(sx::p) = vec3(-1.0, 1.0);
    x.segment<3>(sx::theta) = Vec3(uniform(-0.7, 0.7), uniform(-0.7, 0.7), uniform(-3.1, 3.1));
    x.segment<3>(sx::v) = vec3(-1.0, 1.0);
    x.segment<3>(sx::w) = vec3(-2.0, 2.0);
    return x;
  }

  // Stance-like ground reaction forces, N.
  Input input() {
    Input u;
    for (int i = 0; i < kNumLegs; ++i)
      u.segment<3>(3 * i) = Vec3(uniform(-80.0, 80.0), uniform(-80.0, 80.0), uniform(0.0, 400.0));
    return u;
  }

  // Feet near the corners of a 0.7 m × 0.4 m stance, 0.38 m below the base, m.
  FootVecs feet() {
    FootVecs r;
    const double sx_[4] = {1, 1, -1, -1}, sy_[4] = {1, -1, 1, -1};
    for (int i = 0; i < kNumLegs; ++i)
      r.segment<3>(3 * i) = Vec3(0.35 * sx_[i], 0.2 * sy_[i], -0.38) + vec3(-0.05, 0.05);
    return r;
  }

  Payload payload() {
    Payload w;
    w(0) = uniform(0.0, 100.0);
    w.segment<3>(1) = vec3(-3.0, 3.0);
    return w;
  }

 private:
  std::mt19937 rng_;
};

// Central difference (g(z + h e_j) − g(z − h e_j)) / 2h of a map g: R^n → R^12.
template <int N, class Fn>
Eigen::Matrix<double, 12, N> central_difference(const Eigen::Matrix<double, N, 1>& z, double h, Fn g) {
  Eigen::Matrix<double, 12, N> D;
  for (int j = 0; j < N; ++j) {
    Eigen::Matrix<double, N, 1> zp = z, zm = z;
    zp(j) += h;
    zm(j) -= h;
    D.col(j) = (g(zp) - g(zm)) / (2.0 * h);
  }
  return D;
}

// Largest elementwise |analytic − fd| / (1 + |analytic|).
template <class M>
double max_scaled_error(const M& analytic, const M& fd) {
  return ((analytic - fd).array().abs() / (1.0 + analytic.array().abs())).maxCoeff();
}

}  // namespace pinnpc::dynamics::test_util
