// The motors' limits in the force QPs (docs/mpc.md "Motor limits") on the shipped revolute robot
// (models/revolute/revolute.xml, 33.5 N·m on every joint): the legs' effort maps against finite
// differences of the simulator's own foot kinematics, and the stance-force QP's effort rows
// against the leg controller's torque mapping (the force at the bound gives the joint its bound).
#include <gtest/gtest.h>

#include <cmath>

#include "control/locomotion_assembly.hpp"
#include "control/robot_scale.hpp"
#include "control/stance_force_qp.hpp"
#include "locomotion/leg_controller.hpp"
#include "sim/simulator.hpp"

using namespace pinnpc;
using namespace pinnpc::control;

namespace {

const std::string kRevolute = std::string(PINNPC_SOURCE_DIR) + "/models/revolute/revolute.xml";

// The revolute robot standing, heading 0.4 rad, base tilted and joints off the standing posture
// (so that every entry of the legs' Jacobians is non-trivial), at rest.
void tilted_pose(sim::Simulator& s) {
  s.reset_standing(0.4);
  VecX qpos = s.qpos();
  const Quat q_base = Quat(Eigen::AngleAxisd(0.4, Vec3::UnitZ())) * Quat(Eigen::AngleAxisd(0.1, Vec3(1, 1, 0).normalized()));
  qpos.segment<4>(3) << q_base.w(), q_base.x(), q_base.y(), q_base.z();
  for (int k = 0; k < kNumJoints; ++k) qpos(7 + k) += 0.1 * std::sin(1.0 + k);
  s.set_state(qpos, VecX::Zero(s.qvel().size()));
}

}  // namespace

// M_leg = −J_Fᵀ with J_F the derivative of the world foot position w.r.t. the leg's joints at a
// fixed base (central differences, h = 1e-6 rad), and τ_max the model's ctrlrange; a swing leg
// keeps the map of its last stance, turned with the torso.
TEST(MotorLimits, EffortMapsAreMinusTheFootJacobianTransposed) {
  sim::Simulator s(kRevolute);
  tilted_pose(s);
  const RobotDescription& robot = s.description();
  LocomotionAssembly legs(robot, LocomotionAssemblySettings{});
  const RobotMeasurement m = s.measure();
  mpc::LegEffortLimits e;
  legs.effort_limits(m, e);  // before any plan every leg is in stance
  EXPECT_EQ(e.tau_max, robot.effort_limit);
  EXPECT_NEAR(robot.effort_limit.minCoeff(), 33.5, 1e-12);
  const VecX qpos = s.qpos(), qvel = s.qvel();
  const double h = 1e-6;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    Mat3 J_fd;
    for (int j = 0; j < 3; ++j) {
      VecX qp = qpos, qm = qpos;
      qp(7 + 3 * leg + j) += h;
      qm(7 + 3 * leg + j) -= h;
      s.set_state(qp, qvel);
      const Vec3 p_plus = s.measure().p_WF[leg];
      s.set_state(qm, qvel);
      const Vec3 p_minus = s.measure().p_WF[leg];
      J_fd.col(j) = (p_plus - p_minus) / (2 * h);
    }
    EXPECT_LT((e.M[leg] + J_fd.transpose()).cwiseAbs().maxCoeff(), 1e-7) << kLegNames[leg];
    EXPECT_GT(J_fd.cwiseAbs().maxCoeff(), 0.05);
  }
}

// Two diagonal feet asked for twice the weight of the robot and a 22 kg payload (≈ 340 N
// each): the knees would need ≈ 1.5 × their 33.5 N·m. With the effort rows the QP's forces,
// mapped by the leg controller, give every joint at most (1 − ε) 33.5 N·m and the most loaded
// joint exactly that; without them the leg controller is asked beyond the motors and clips.
TEST(MotorLimits, ForceQpForcesGiveTheJointsAtMostTheirBound) {
  sim::Simulator s(kRevolute);
  s.reset_standing(0.4);
  const RobotDescription& robot = s.description();
  const RobotMeasurement& m = s.measure();
  const std::array<bool, kNumLegs> stance = {true, false, false, true};
  FootVecs r;
  const Vec3 com_W = m.p_WB + m.quat_WB * robot.com_B;
  for (int l = 0; l < kNumLegs; ++l) r.segment<3>(3 * l) = m.p_WF[l] - Vec3(0.0, 0.0, robot.foot_radius) - com_W;
  Eigen::Matrix<double, 6, 1> w = Eigen::Matrix<double, 6, 1>::Zero();
  w(2) = 2.0 * (robot.mass_total + 22.0) * kGravity;
  double ratio_max[2] = {0.0, 0.0};
  for (const bool rows : {true, false}) {
    StanceForceQpSettings st;
    fit_to_robot(st, RobotScale::of(robot));
    st.effort_limits = rows;
    StanceForceQp qp(st);
    LocomotionAssembly legs(robot, LocomotionAssemblySettings{});
    legs.effort_limits(m, qp.efforts());
    ASSERT_NE(qp.solve(stance, r, w), ForceQpStatus::failed);
    locomotion::LegController lc(LocomotionAssemblySettings{}.legs, robot.effort_limit);
    locomotion::LegCommands cmd{};
    for (int l = 0; l < kNumLegs; ++l) {
      cmd[l].F = qp.forces().segment<3>(3 * l);
      if (!stance[l]) EXPECT_LT(cmd[l].F.norm(), 1e-3);
    }
    Vec12 tau;
    lc.step(m, cmd, tau);
    for (int l = 0; l < kNumLegs; ++l) {
      if (!stance[l]) continue;
      const Vec3 want = qp.efforts().M[l] * cmd[l].F + qp.efforts().tau_0.segment<3>(3 * l);
      ratio_max[rows ? 0 : 1] = std::max(ratio_max[rows ? 0 : 1], lc.effort_ratio().segment<3>(3 * l).maxCoeff());
      if (rows) {
        EXPECT_LT((tau.segment<3>(3 * l) - want).norm(), 1e-12) << "unclipped: the leg controller's own mapping";
        for (int j = 0; j < 3; ++j) EXPECT_LE(std::abs(tau[3 * l + j]), (1.0 - st.effort_margin) * 33.5 * (1 + 1e-3));
      }
    }
  }
  EXPECT_NEAR(ratio_max[0], 0.95, 0.95e-3);  // the bound, to the QP's tolerance
  EXPECT_GT(ratio_max[1], 1.2);              // clipped by the leg controller
}
