#include "locomotion/leg_controller.hpp"

#include <algorithm>
#include <string>

#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

using detail::finite;
using detail::require;

void LegControllerSettings::validate() const {
  static constexpr const char* kS = "LegControllerSettings";
  static constexpr const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    require(finite(kp_swing[i]) && kp_swing[i] > 0.0, kS, std::string("kp_swing") + kAxis[i],
            "a stiffness > 0 N/m", kp_swing[i]);
    require(finite(kd_swing[i]) && kd_swing[i] >= 0.0, kS, std::string("kd_swing") + kAxis[i],
            "a damping >= 0 N*s/m", kd_swing[i]);
    require(finite(joint_damping[i]) && joint_damping[i] >= 0.0, kS, std::string("joint_damping") + kAxis[i],
            "a damping >= 0", joint_damping[i]);
  }
  require(finite(ff_mass) && ff_mass >= 0.0, kS, "ff_mass", "a mass >= 0 kg", ff_mass);
  require(finite(early_contact_phase) && early_contact_phase >= 0.0 && early_contact_phase <= 1.0, kS,
          "early_contact_phase", "a phase in [0, 1]", early_contact_phase);
  require(finite(late_descent_speed) && late_descent_speed >= 0.0, kS, "late_descent_speed",
          "a speed >= 0 m/s", late_descent_speed);
  require(finite(late_max_depth) && late_max_depth >= 0.0, kS, "late_max_depth", "a depth >= 0 m",
          late_max_depth);
}

LegController::LegController(const LegControllerSettings& settings, const Vec12& effort_limit)
    : settings_(settings), effort_limit_(effort_limit) {
  settings_.validate();
  for (int j = 0; j < kNumJoints; ++j)
    require(finite(effort_limit[j]) && effort_limit[j] > 0.0, "LegController",
            "effort_limit[" + std::to_string(j) + "]", "a limit > 0", effort_limit[j]);
  reset();
}

void LegController::reset() noexcept {
  mode_.fill(LegMode::stance);
  for (auto& t : target_) t.setZero();
  for (auto& t : late_origin_) t.setZero();
  effort_ratio_.setZero();
  late_t0_.fill(0.0);
}

std::array<bool, kNumLegs> LegController::load_bearing() const noexcept {
  std::array<bool, kNumLegs> b{};
  for (int leg = 0; leg < kNumLegs; ++leg) b[leg] = bears_load(mode_[leg]);
  return b;
}

void LegController::update_mode(int leg, const RobotMeasurement& m, const LegCommand& c) noexcept {
  const bool contact = m.contact[leg];
  LegMode& mode = mode_[leg];
  switch (mode) {
    case LegMode::stance:
      if (!c.stance) mode = LegMode::swing;
      break;
    case LegMode::swing:
      if (c.stance) {
        if (contact) {
          mode = LegMode::stance;
        } else {
          mode = LegMode::late_touchdown;
          late_origin_[leg] = target_[leg];
          late_t0_[leg] = m.t;
        }
      } else if (contact && c.swing_phase >= settings_.early_contact_phase) {
        mode = LegMode::early_touchdown;
      }
      break;
    case LegMode::early_touchdown:
      if (c.stance) mode = LegMode::stance;
      break;
    case LegMode::late_touchdown:
      if (contact)
        mode = LegMode::stance;
      else if (!c.stance)
        mode = LegMode::swing;
      break;
  }
}

void LegController::stance_effort_map(const RobotMeasurement& m, int leg, Mat3& M, Vec3& tau_0) const noexcept {
  M = -m.J_F[leg].transpose();
  tau_0 = -settings_.joint_damping.cwiseProduct(m.qd.segment<3>(kJointsPerLeg * leg));
}

void LegController::step(const RobotMeasurement& m, const LegCommands& cmd, Vec12& tau) noexcept {
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegCommand& c = cmd[leg];
    update_mode(leg, m, c);
    const Mat3& J = m.J_F[leg];
    Vec3 tau_leg;
    if (bears_load(mode_[leg])) {
      Mat3 M;
      Vec3 tau_0;
      stance_effort_map(m, leg, M, tau_0);
      tau_leg = M * c.F + tau_0;
    } else {
      Vec3 v_des = c.v_des, a_des = c.a_des;
      if (mode_[leg] == LegMode::swing) {
        target_[leg] = c.p_des;
      } else {  // late touchdown: descend from the last swing target
        const double depth = settings_.late_descent_speed * (m.t - late_t0_[leg]);
        const bool bottom = depth >= settings_.late_max_depth;
        target_[leg] = late_origin_[leg] - Vec3(0.0, 0.0, bottom ? settings_.late_max_depth : depth);
        v_des = bottom ? Vec3::Zero() : Vec3(0.0, 0.0, -settings_.late_descent_speed);
        a_des.setZero();
      }
      const Vec3 F_foot = settings_.kp_swing.cwiseProduct(target_[leg] - m.p_WF[leg]) +
                          settings_.kd_swing.cwiseProduct(v_des - m.v_WF[leg]) +
                          settings_.ff_mass * (a_des + Vec3(0.0, 0.0, kGravity));
      tau_leg = J.transpose() * F_foot - settings_.joint_damping.cwiseProduct(m.qd.segment<3>(kJointsPerLeg * leg));
    }
    const Vec3 lim = effort_limit_.segment<3>(kJointsPerLeg * leg);
    effort_ratio_.segment<3>(kJointsPerLeg * leg) = tau_leg.cwiseAbs().cwiseQuotient(lim);
    tau.segment<3>(kJointsPerLeg * leg) = tau_leg.cwiseMax(-lim).cwiseMin(lim);
  }
}

}  // namespace pinnpc::locomotion
