#pragma once
// The nonlinear SRB predictor of the NMPC (docs/design.md `mpc`: predictors SRB-RK4, PINN): one
// RK4 step of the SRB model (dynamics/rk4.hpp; gyroscopic term and CoM offset as in the
// parameters) per horizon step, with r_c = data.r_c[k] and ω = data.payload held over it,
// linearized about (x̄_k, ū_k) with the exact Jacobians of the discrete map:
//   A_k = ∂x⁺/∂x, B_k = ∂x⁺/∂u, c_k = x⁺(x̄_k, ū_k) − A_k x̄_k − B_k ū_k,
// so the affine model is exact at the point and first-order accurate around it. The MPC
// re-linearizes along its previous solution at every solve (a real-time iteration).
#include <optional>
#include <string>

#include "dynamics/srb_model.hpp"
#include "mpc/predictor.hpp"

namespace pinnpc::mpc {

// The entries of the SRB-RK4 step's A and B that can be non-zero (SrbRk4Predictor::structure;
// also the PINN predictor's with the rigid body's Jacobians).
ModelStructure srb_rk4_structure();

class SrbRk4Predictor final : public Predictor {
 public:
  // Validates `params` (throws InputError naming `source`).
  explicit SrbRk4Predictor(const dynamics::SrbParams& params, const std::string& source = "SrbParams");

  std::string name() const override { return "srb-rk4"; }
  // A: the position block is the identity on p (nothing depends on p) and v enters only
  // p and v; every other entry may be non-zero. B: dense.
  ModelStructure structure() const override;
  void linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                 AffineModel& out) const noexcept override;

  const dynamics::SrbModel& model() const noexcept { return model_; }

 private:
  // The composite body of data.payload_body, built when it changes (not per step; linearize is
  // logically const: one predictor serves one MPC at a time).
  const dynamics::SrbModel& composite_model(const HorizonData::PayloadBody& pb) const noexcept;

  dynamics::SrbModel model_;
  mutable std::optional<dynamics::SrbModel> composite_;
  mutable HorizonData::PayloadBody composite_key_;
};

}  // namespace pinnpc::mpc
