#include "common/rotation.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pinnpc {

Mat3 rotation_from_rpy(const Vec3& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 rpy_from_rotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return {roll, pitch, yaw};
}

Vec3 rpy_from_quat(const Quat& q) { return rpy_from_rotation(q.normalized().toRotationMatrix()); }

Mat3 euler_rate_to_omega_world(const Vec3& rpy) {
  // ω_W = ψ̇ e_z + θ̇ Rz e_y + φ̇ Rz Ry e_x
  const double cp = std::cos(rpy.y()), sp = std::sin(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 E;
  E << cp * cy, -sy, 0.0,
       cp * sy, cy, 0.0,
       -sp, 0.0, 1.0;
  return E;
}

Mat3 omega_world_to_euler_rate(const Vec3& rpy) {
  const double cp = std::cos(rpy.y()), tp = std::tan(rpy.y());
  const double cy = std::cos(rpy.z()), sy = std::sin(rpy.z());
  Mat3 Einv;
  Einv << cy / cp, sy / cp, 0.0,
          -sy, cy, 0.0,
          cy * tp, sy * tp, 1.0;
  return Einv;
}

Mat3 skew(const Vec3& a) {
  Mat3 S;
  S << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return S;
}

double wrap_angle(double a) {
  constexpr double pi = std::numbers::pi;
  a = std::fmod(a + pi, 2.0 * pi);
  if (a <= 0.0) a += 2.0 * pi;
  return a - pi;
}

Vec3 wrap_angles(const Vec3& a) { return {wrap_angle(a.x()), wrap_angle(a.y()), wrap_angle(a.z())}; }

}  // namespace pinnpc
