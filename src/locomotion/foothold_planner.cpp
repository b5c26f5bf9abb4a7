#include "locomotion/foothold_planner.hpp"

#include <cmath>
#include <string>

#include "common/rotation.hpp"
#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

void FootholdSettings::validate() const {
  require(finite(k_velocity) && k_velocity >= 0.0, "FootholdSettings", "k_velocity", "a gain >= 0 s",
          k_velocity);
  require(finite(max_step) && max_step > 0.0, "FootholdSettings", "max_step", "a length > 0 m", max_step);
  require(finite(ground_height), "FootholdSettings", "ground_height", "a finite height in m", ground_height);
  require(finite(lateral_offset), "FootholdSettings", "lateral_offset", "a finite offset in m",
          lateral_offset);
}

FootholdPlanner::FootholdPlanner(const FootholdSettings& settings, const std::array<Vec3, kNumLegs>& hip_B,
                                 double foot_radius)
    : settings_(settings), hip_B_(hip_B), foot_radius_(foot_radius) {
  settings_.validate();
  require(finite(foot_radius) && foot_radius >= 0.0, "FootholdPlanner", "foot_radius", "a radius >= 0 m",
          foot_radius);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    require(hip_B[leg].allFinite(), "FootholdPlanner", std::string("hip_B[") + kLegNames[leg] + "]",
            "a finite position", hip_B[leg].norm());
    const double outward = (leg == 0 || leg == 2) ? 1.0 : -1.0;  // left legs +y_B
    hip_B_[leg].y() += outward * settings_.lateral_offset;
  }
}

Vec3 FootholdPlanner::hip_at_touchdown(int leg, const State& x, double t_td) const noexcept {
  const Vec3 p = x.segment<3>(sx::p), v = x.segment<3>(sx::v);
  const Mat3 R_WB = rotation_from_rpy(x.segment<3>(sx::theta));
  const Mat3 Rz = Eigen::AngleAxisd(x(sx::w + 2) * t_td, Vec3::UnitZ()).toRotationMatrix();
  Vec3 p_H = p + t_td * Vec3(v.x(), v.y(), 0.0) + Rz * R_WB * hip_B_[leg];
  p_H.z() = settings_.ground_height + foot_radius_;
  return p_H;
}

Vec3 FootholdPlanner::plan(int leg, const State& x, const State& x_ref, double t_td,
                           double T_stance) const noexcept {
  const Vec3 v = x.segment<3>(sx::v), v_ref = x_ref.segment<3>(sx::v), w_ref = x_ref.segment<3>(sx::w);
  Vec3 d = 0.5 * T_stance * v + settings_.k_velocity * (v - v_ref);
  if (settings_.centrifugal) {
    const double h = x(sx::p + 2) - settings_.ground_height;
    d += 0.5 * (h / kGravity) * v.cross(w_ref);
  }
  d.z() = 0.0;
  const double n = d.norm();
  if (n > settings_.max_step) d *= settings_.max_step / n;
  return hip_at_touchdown(leg, x, t_td) + d;
}

}  // namespace pinnpc::locomotion
