#include "control/pose_pid.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

void PosePidSettings::validate(const std::string& source) const {
  const auto gains = [&](const Vec3& g, const char* field) {
    for (int i = 0; i < 3; ++i)
      if (!(std::isfinite(g(i)) && g(i) >= 0.0)) {
        std::ostringstream v;
        v << g(i);
        throw InputError(source, std::string(field) + "[" + std::to_string(i) + "]",
                         "expected a finite value ≥ 0, got " + v.str());
      }
  };
  gains(kp_position, "kp_position");
  gains(kd_position, "kd_position");
  gains(ki_position, "ki_position");
  gains(kp_orientation, "kp_orientation");
  gains(kd_orientation, "kd_orientation");
  gains(ki_orientation, "ki_orientation");
  gains(integral_limit_position, "integral_limit_position");
  gains(integral_limit_orientation, "integral_limit_orientation");
}

void PosePid::reset() noexcept {
  int_p_.setZero();
  int_R_.setZero();
}

void PosePid::update(const State& x, const State& x_ref, double dt, Vec3& a_W, Vec3& alpha_B) noexcept {
  const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
  const Mat3 R_ref = rotation_from_rpy(x_ref.segment<3>(sx::theta));
  const Vec3 e_p = x_ref.segment<3>(sx::p) - x.segment<3>(sx::p);
  const Vec3 e_v = x_ref.segment<3>(sx::v) - x.segment<3>(sx::v);
  int_p_ = (int_p_ + dt * e_p).cwiseMax(-s_.integral_limit_position).cwiseMin(s_.integral_limit_position);
  a_W = s_.kp_position.cwiseProduct(e_p) + s_.kd_position.cwiseProduct(e_v) + s_.ki_position.cwiseProduct(int_p_);
  const Eigen::AngleAxisd aa(R_ref * R.transpose());
  const Vec3 e_R_B = R.transpose() * (aa.angle() * aa.axis());
  const Vec3 e_w_B = R.transpose() * (x_ref.segment<3>(sx::w) - x.segment<3>(sx::w));
  int_R_ = (int_R_ + dt * e_R_B).cwiseMax(-s_.integral_limit_orientation).cwiseMin(s_.integral_limit_orientation);
  alpha_B = s_.kp_orientation.cwiseProduct(e_R_B) + s_.kd_orientation.cwiseProduct(e_w_B) +
            s_.ki_orientation.cwiseProduct(int_R_);
}

}  // namespace pinnpc::control
