#pragma once
// Single-rigid-body (SRB) dynamics of the robot with the paper's payload terms
// (docs/design.md "Conventions", paper eqs. (1), (14)–(17); derivation in docs/dynamics.md).
//
//   x = [p_W (3) m, Θ (3) rad roll-pitch-yaw ZYX, v_W (3) m/s, ω_W (3) rad/s]
//       p, v: position and velocity of the base (torso) frame origin, world frame;
//       ω: angular velocity of the torso, world frame.
//   u = [F_0 … F_3] (12) N, ground reaction forces on the robot at the feet LF, RF, LH, RH,
//       world frame.
//   r_c (12) m: foot positions minus the base origin, world frame (per step, from the plan).
//   w = [m_p kg, p (3) rad/s²]: payload mass and the payload's angular acceleration
//       p = I⁻¹ (r_p × m_p g) (world frame), constant over a step.
//
//   c_W    = R(Θ) com_B                      CoM minus base origin, world
//   I_W    = R(Θ) I_B R(Θ)ᵀ                  nominal robot inertia about its CoM, world
//   τ      = Σ_i (r_ci − c_W) × F_i          moment of the feet forces about the CoM
//   ṗ      = v
//   Θ̇      = E(Θ)⁻¹ ω
//   ω̇      = I_W⁻¹ (τ − [gyroscopic] ω × I_W ω) + p
//   v̇      = ΣF_i / (m + m_p) − g e_z − ω̇ × c_W − ω × (ω × c_W)
//
// With com_B = 0 (the paper's assumption: the base origin is the CoM) the last two terms
// vanish. The payload adds mass to the translation and the torque of its weight through
// p; its own inertia is neglected (as in the paper).
//
// Hot-path rules: every evaluation is allocation-free, does no I/O and never throws.
// Preconditions (not checked on the hot path): m + m_p > 0, |pitch| < π/2 (E(Θ)⁻¹ is
// singular at pitch = ±π/2).
#include <string>

#include "common/types.hpp"
#include "dynamics/payload_estimate.hpp"
#include "dynamics/srb_params.hpp"

namespace pinnpc::dynamics {

using Payload = Vec4;                          // ω = [m_p kg, p (3) rad/s² world]
using Mat12x4 = Eigen::Matrix<double, 12, 4>;

// Jacobians of a state derivative or of a discrete step with respect to the state x,
// the input u and the payload parameters w.
struct SrbJacobians {
  Mat12 A = Mat12::Zero();      // ∂/∂x (12×12)
  Mat12 B = Mat12::Zero();      // ∂/∂u (12×12)
  Mat12x4 G = Mat12x4::Zero();  // ∂/∂w (12×4), columns [m_p, p_x, p_y, p_z]
};

// Constant model: validated parameters and their precomputed inverses.
class SrbModel {
 public:
  // Validates `params` (throws InputError naming `source` and the field).
  explicit SrbModel(const SrbParams& params, const std::string& source = "SrbParams");

  const SrbParams& params() const noexcept { return params_; }

  // Continuous dynamics ẋ = f(x, u, r_c, w).
  State f(const State& x, const Input& u, const FootVecs& r_c, const Payload& w) const noexcept;

  // ẋ and its analytic Jacobians (J.A = ∂f/∂x, J.B = ∂f/∂u, J.G = ∂f/∂w).
  State f_jacobians(const State& x, const Input& u, const FootVecs& r_c, const Payload& w,
                    SrbJacobians& J) const noexcept;

  // The payload parameters w for a payload of mass m_p (kg) whose CoM is r_p_B (m, torso
  // frame, relative to the robot's CoM) at orientation Θ: p = I_W⁻¹ (R r_p_B × (−m_p g e_z)).
  Payload payload_params(const Vec3& rpy, double m_p, const Vec3& r_p_B) const noexcept;
  // The same for a payload estimate (its CoM from the torso origin; the reference point C is this
  // model's com_B): p = I_W⁻¹ payload.gravity_moment_W(R, com_B).
  Payload payload_params(const Vec3& rpy, const PayloadEstimate& payload) const noexcept;

 private:
  SrbParams params_;
  Mat3 inertia_inv_B_;  // I_B⁻¹, kg⁻¹·m⁻²
};

}  // namespace pinnpc::dynamics
