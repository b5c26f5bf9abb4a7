#include "control/robot_scale.hpp"

#include <cmath>

namespace pinnpc::control {

namespace {

constexpr double kTunedLateralOffset = 0.08;  // m, Kirin's feet outside its HAA axes

}  // namespace

RobotScale RobotScale::of(const RobotDescription& robot) {
  RobotScale k;
  k.mass = robot.mass_total / kTunedRobotMass;
  double legs = 0.0, lateral = 0.0;
  for (int l = 0; l < kNumLegs; ++l) {
    legs += robot.mass_leg[l];
    lateral += std::abs(robot.foot_B[l].y()) - std::abs(robot.hip_B[l].y());
  }
  k.leg_mass = legs / kNumLegs / kTunedRobotLegMass;
  k.length = robot.stand_height / kTunedRobotHeight;
  k.knee = robot.knee;
  k.lateral_offset = std::round(lateral / kNumLegs * 1e4) / 1e4;
  return k;
}

void fit_to_robot(LocomotionAssemblySettings& s, const RobotScale& k) noexcept {
  s.foothold.max_step *= k.length;
  s.foothold.lateral_offset *= k.lateral_offset / kTunedLateralOffset;
  s.swing.apex_height *= k.length;
  s.legs.kp_swing *= k.leg_mass;
  s.legs.kd_swing *= k.leg_mass;
  s.legs.ff_mass *= k.leg_mass;
  s.legs.late_descent_speed *= k.length;
  s.legs.late_max_depth *= k.length;
  const double hinge = k.mass * k.length * k.length;
  s.legs.joint_damping.head<2>() *= hinge;
  s.legs.joint_damping(2) *= k.knee == KneeType::prismatic ? k.mass : hinge;
  s.touchdown_depth *= k.length;
}

void fit_to_robot(mpc::MpcSettings& s, const RobotScale& k) noexcept {
  const double len2 = 1.0 / (k.length * k.length);
  s.q_weights.segment<3>(0) *= len2;  // position
  s.q_weights.segment<3>(6) *= len2;  // velocity
  s.r_weights /= k.mass * k.mass;
  s.step_weight /= k.mass * k.mass;
  s.fz_min *= k.mass;
  s.fz_max *= k.mass;
  s.du_max *= k.mass;
}

void fit_to_robot(StanceForceQpSettings& s, const RobotScale& k) noexcept {
  const double moment = k.mass * k.length;
  s.force_weight /= k.mass * k.mass;
  s.moment_weight /= moment * moment;
  s.regularization /= k.mass * k.mass;
  s.smoothing /= k.mass * k.mass;
  s.fz_min *= k.mass;
  s.fz_max *= k.mass;
}

void fit_to_robot(PosePidSettings& s, const RobotScale& k) noexcept { s.integral_limit_position *= k.length; }

void fit_to_robot(StandSettings& s, const RobotScale& k) noexcept {
  const double hinge = k.mass * k.length * k.length, slide = k.mass;
  if (k.knee == KneeType::revolute) {  // the knee is a hinge: the HFE's gains
    s.kp(2) = s.kp(1);
    s.kd(2) = s.kd(1);
    s.ki(2) = s.ki(1);
    s.integral_limit(2) = s.integral_limit(1);
  }
  const double knee = k.knee == KneeType::prismatic ? slide : hinge;
  const Vec3 gain(hinge, hinge, knee);
  s.kp = s.kp.cwiseProduct(gain);
  s.kd = s.kd.cwiseProduct(gain);
  s.ki = s.ki.cwiseProduct(gain);
  s.integral_limit = s.integral_limit.cwiseProduct(
      Vec3(k.mass * k.length, k.mass * k.length, k.knee == KneeType::prismatic ? k.mass : k.mass * k.length));
}

void fit_to_robot(OpiStandSettings& s, const RobotScale& k) noexcept {
  fit_to_robot(s.stand, k);
  s.ident.e_threshold *= k.mass * k.length;
  s.ident.mass_threshold *= k.mass;
  s.ident.min_payload_mass *= k.mass;
  s.ident.change_threshold *= k.mass;
}

}  // namespace pinnpc::control
