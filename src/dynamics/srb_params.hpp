#pragma once
// Parameters of the single-rigid-body (SRB) model of the robot (docs/dynamics.md).
#include <string>

#include "common/robot_description.hpp"
#include "common/types.hpp"

namespace pinnpc::dynamics {

struct SrbParams {
  double mass = 50.0;                     // kg, nominal robot mass m (payload excluded), > 0
  Mat3 inertia_B = Vec3(1.0, 2.5, 3.0).asDiagonal();  // kg·m², about the CoM, torso axes;
                                          // symmetric positive definite, triangle inequality
  Vec3 com_B = Vec3::Zero();              // m, CoM minus base origin, torso frame (0: the
                                          // base origin is the CoM, as in the paper)
  double gravity = kGravity;              // m/s², magnitude along −e_z, ≥ 0
  bool gyroscopic = false;                // include −ω × I_W ω in ω̇ (false: the paper's and
                                          // the convex MPC's model; true: exact rigid body)

  // Throws InputError(source, "<field>", "expected …, got …") for the first bad field.
  void validate(const std::string& source = "SrbParams") const;
};

// The SRB parameters of a robot: whole-robot mass, inertia about its CoM and CoM offset at
// the standing posture (legs lumped into the body). `gyroscopic` keeps its default.
SrbParams srb_params_from_robot(const RobotDescription& robot);

}  // namespace pinnpc::dynamics
