#pragma once
// The convex MPC predictor of Di Carlo et al. (IROS 2018): the single rigid body linearized
// about the reference yaw ψ_k = x_ref[k](yaw) of each step, with roll and pitch taken as
// small, the gyroscopic term dropped and the contact points r_c fixed per step:
//
//   ṗ = v
//   Θ̇ = Rz(ψ_k)ᵀ ω                                   (E(Θ)⁻¹ at roll = pitch = 0)
//   ω̇ = I_W⁻¹ Σ_i (r_ci − c) × F_i + p,              I_W = Rz I_B Rzᵀ, c = Rz com_B
//   v̇ = Σ_i F_i / (m + m_p) − g e_z + c × ω̇          (base origin = CoM − c)
//
// with m, I_B, com_B the nominal robot (SrbParams; the paper's and the MIT convex MPC's
// payload-free model when the horizon's payload is zero) and ω = [m_p, p] the payload
// parameters of HorizonData (docs/design.md: p = I⁻¹ (r_p × m_p g), world). The continuous system
// ẋ = A_c x + B_c u + g_c has A_c² = 0, so its zero-order-hold discretization over dt is
// exact and closed-form:
//   A = I + A_c dt,  B = (dt I + dt²/2 A_c) B_c,  c = (dt I + dt²/2 A_c) g_c.
// The model is affine: linearize() ignores the point (x̄, ū).
#include "dynamics/srb_params.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::mpc {

class ConvexSrbPredictor final : public Predictor {
 public:
  // Validates `params` (throws InputError naming `source`); `gyroscopic` is ignored (the
  // convex model has no gyroscopic term).
  explicit ConvexSrbPredictor(const dynamics::SrbParams& params, const std::string& source = "SrbParams");

  std::string name() const override { return "convex-srb"; }
  // A: identity, p ← v (diagonal), Θ ← ω (the pattern of Rzᵀ); B: dense.
  ModelStructure structure() const override;
  void linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                 AffineModel& out) const noexcept override;

  const dynamics::SrbParams& params() const noexcept { return params_; }

 private:
  dynamics::SrbParams params_;
  Mat3 inertia_inv_B_;  // I_B⁻¹
  // The composite body of the last data.payload_body and its inverse inertia, built when it
  // changes (not per step; linearize is logically const: one predictor serves one MPC at a time).
  mutable HorizonData::PayloadBody composite_key_;
  mutable dynamics::SrbParams composite_;
  mutable Mat3 composite_inertia_inv_B_ = Mat3::Zero();
  mutable bool composite_valid_ = false;
};

}  // namespace pinnpc::mpc
