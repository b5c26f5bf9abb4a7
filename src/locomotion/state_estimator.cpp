#include "locomotion/state_estimator.hpp"

#include <cmath>
#include <numbers>

#include "common/rotation.hpp"

namespace pinnpc::locomotion {

void GroundTruthEstimator::reset(const RobotMeasurement& m) {
  initialized_ = false;
  update(m);
}

void GroundTruthEstimator::update(const RobotMeasurement& m) noexcept {
  Vec3 rpy = rpy_from_quat(m.quat_WB);
  if (unwrap_yaw_ && initialized_) {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    const double prev = x_(sx::theta + 2);
    rpy.z() += two_pi * std::round((prev - rpy.z()) / two_pi);
  }
  x_.segment<3>(sx::p) = m.p_WB;
  x_.segment<3>(sx::theta) = rpy;
  x_.segment<3>(sx::v) = m.v_WB;
  x_.segment<3>(sx::w) = m.omega_W;
  initialized_ = true;
}

FootVecs foot_vectors(const RobotMeasurement& m, const Vec3& p_WB) noexcept {
  FootVecs r;
  for (int leg = 0; leg < kNumLegs; ++leg) r.segment<3>(3 * leg) = m.p_WF[leg] - p_WB;
  return r;
}

}  // namespace pinnpc::locomotion
