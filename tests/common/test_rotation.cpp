#include <gtest/gtest.h>

#include <random>

#include "common/rotation.hpp"

using namespace pinnpc;

TEST(Rotation, RpyRoundTrip) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.4, 1.4), y(-3.1, 3.1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 rpy(u(rng), u(rng), y(rng));
    const Vec3 back = rpy_from_rotation(rotation_from_rpy(rpy));
    EXPECT_LT((back - rpy).norm(), 1e-12);
  }
}

TEST(Rotation, EulerRateMapMatchesFiniteDifference) {
  // ω_W from dR/dt · Rᵀ = [ω]×, compared with E(Θ) Θ̇.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 rpy(u(rng), u(rng), 3.0 * u(rng));
    const Vec3 rate(u(rng), u(rng), u(rng));
    const double h = 1e-6;
    const Mat3 dR = (rotation_from_rpy(rpy + h * rate) - rotation_from_rpy(rpy - h * rate)) / (2 * h);
    const Mat3 W = dR * rotation_from_rpy(rpy).transpose();
    const Vec3 omega_fd(W(2, 1), W(0, 2), W(1, 0));
    EXPECT_LT((euler_rate_to_omega_world(rpy) * rate - omega_fd).norm(), 1e-8);
    EXPECT_LT((omega_world_to_euler_rate(rpy) * euler_rate_to_omega_world(rpy) - Mat3::Identity()).norm(), 1e-12);
  }
}

TEST(Rotation, WrapAngle) {
  EXPECT_NEAR(wrap_angle(3.5), 3.5 - 2 * M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(-3.5), -3.5 + 2 * M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(0.3), 0.3, 1e-15);
  EXPECT_NEAR(wrap_angle(M_PI), M_PI, 1e-15);
  EXPECT_NEAR(wrap_angle(7 * M_PI + 0.1), -M_PI + 0.1, 1e-12);
}

TEST(Rotation, Skew) {
  const Vec3 a(1, -2, 3), b(0.5, 4, -1);
  EXPECT_LT((skew(a) * b - a.cross(b)).norm(), 1e-15);
}
