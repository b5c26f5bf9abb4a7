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

// How a physics model treats the payload (docs/dynamics.md "Payload models").
//   paper:     the paper's SRB — the payload adds its mass to the translation and the moment
//              of its weight through p = I⁻¹ (r_p × m_p g); its inertia is neglected and the
//              rotation keeps the robot's inertia about the robot's CoM.
//   composite: robot and payload as one rigid body — mass m + m_p, CoM and inertia combined
//              by the parallel-axis theorem, the payload's own inertia m_p · inertia_per_kg
//              (a payload of known shape and unknown mass; 0: a point mass). Used with
//              Payload::Zero(): gravity acts at the composite CoM.
enum class PayloadModel { paper, composite };
const char* to_string(PayloadModel m);
// "paper" | "composite"; false for anything else.
bool parse_payload_model(const std::string& name, PayloadModel& out);

struct PayloadPhysics {
  PayloadModel model = PayloadModel::paper;
  Mat3 inertia_per_kg = Mat3::Zero();  // m², payload inertia about its CoM per kg, torso axes (composite)
  // Throws InputError(source, "<field>", …): inertia_per_kg symmetric PSD with the triangle inequality.
  void validate(const std::string& source = "PayloadPhysics") const;
};

// m², the inertia per kg of a solid box of size (x, y, z) about its centre:
// diag(y² + z², x² + z², x² + y²) / 12.
Mat3 box_inertia_per_kg(const Vec3& size_m);

// The composite rigid body of `robot` and a payload welded to the torso: mass m_p (kg, ≥ 0),
// CoM r_p_B (m, torso frame, from the base origin), inertia I_p_B (kg·m², about its CoM,
// torso axes). Keeps gravity and gyroscopic. m_p = 0 returns `robot` unchanged.
SrbParams composite_srb_params(const SrbParams& robot, double m_p, const Vec3& r_p_B, const Mat3& I_p_B);

}  // namespace pinnpc::dynamics
