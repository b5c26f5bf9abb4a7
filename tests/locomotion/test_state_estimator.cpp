#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "common/rotation.hpp"
#include "locomotion/state_estimator.hpp"
#include "zero_measurement.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {
RobotMeasurement measurement_with_rpy(const Vec3& rpy) {
  RobotMeasurement m = test::zero_measurement();
  m.quat_WB = Quat(rotation_from_rpy(rpy));
  return m;
}
}  // namespace

TEST(GroundTruthEstimator, ReadsTheBaseTruth) {
  RobotMeasurement m = measurement_with_rpy(Vec3(0.1, -0.2, 2.0));
  m.p_WB = Vec3(1.0, -2.0, 0.37);
  m.v_WB = Vec3(0.2, 0.01, -0.03);
  m.omega_W = Vec3(0.05, -0.1, 0.3);
  m.imu_quat = Quat::Identity();  // the truth estimator must not read the IMU
  GroundTruthEstimator est;
  est.reset(m);
  const State& x = est.state();
  EXPECT_LT((x.segment<3>(sx::p) - m.p_WB).norm(), 1e-15);
  EXPECT_LT((x.segment<3>(sx::theta) - Vec3(0.1, -0.2, 2.0)).norm(), 1e-12);
  EXPECT_LT((x.segment<3>(sx::v) - m.v_WB).norm(), 1e-15);
  EXPECT_LT((x.segment<3>(sx::w) - m.omega_W).norm(), 1e-15);
}

TEST(GroundTruthEstimator, YawIsUnwrappedAcrossPi) {
  GroundTruthEstimator unwrapped, wrapped(false);
  const double yaws[] = {2.95, 3.10, 3.20, 3.40, 3.05, 2.90, 3.30, 9.6};
  bool first = true;
  for (double yaw : yaws) {
    const RobotMeasurement m = measurement_with_rpy(Vec3(0.0, -0.05, yaw));
    if (first) {
      unwrapped.reset(m);
      wrapped.reset(m);
      first = false;
    } else {
      unwrapped.update(m);
      wrapped.update(m);
    }
    if (yaw < 4.0) {
      EXPECT_NEAR(unwrapped.state()(sx::theta + 2), yaw, 1e-12) << yaw;
    }
    EXPECT_NEAR(wrapped.state()(sx::theta + 2), wrap_angle(yaw), 1e-12) << yaw;
  }
  // From 3.30 the measurement 9.6 ≡ 3.3168 is the nearest branch, not 9.6 itself.
  EXPECT_NEAR(unwrapped.state()(sx::theta + 2), 9.6 - 2 * std::numbers::pi, 1e-12);
  // reset() restarts from the wrapped value.
  unwrapped.reset(measurement_with_rpy(Vec3(0.0, 0.0, 3.3)));
  EXPECT_NEAR(unwrapped.state()(sx::theta + 2), 3.3 - 2 * std::numbers::pi, 1e-12);
}

TEST(FootVectors, FeetMinusBase) {
  RobotMeasurement m = test::zero_measurement();
  for (int leg = 0; leg < kNumLegs; ++leg) m.p_WF[leg] = Vec3(0.3 * leg, -0.1 * leg, 0.02);
  const Vec3 p_WB(0.5, 0.2, 0.38);
  const FootVecs r = foot_vectors(m, p_WB);
  for (int leg = 0; leg < kNumLegs; ++leg)
    EXPECT_LT((r.segment<3>(3 * leg) - (m.p_WF[leg] - p_WB)).norm(), 1e-15);
}
