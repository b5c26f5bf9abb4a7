#pragma once
// The PINN predictor of the NMPC (the paper's Algorithm 1: x_{k+i+1} = Φ(x_{k+i}, u, T, ω̂)):
// the learned surrogate pinn::PinnModel over one step of length dt with r_c = data.r_c[k]
// and ω̂ = data.payload, linearized about (x̄_k, ū_k) with the network's exact Jacobians:
//   A_k = ∂Φ/∂x₀, B_k = ∂Φ/∂u, c_k = Φ(x̄_k, ū_k) − A_k x̄_k − B_k ū_k.
// Model options (pinn/layout.hpp): a model with contact inputs gets the planned stance of the
// step, data.stance[k]; a residual model with the composite payload gets the identified
// payload CoM r̂_p recovered from ω̂ (below), held over the horizon like ω̂.
// The network is trained for step lengths up to its t_max (the model file's; 0.03 s for the
// shipped model): dt beyond it extrapolates in time (the MPC's settings should match it).
// One predictor is used by one thread at a time (it keeps the network's workspace).
#include <memory>
#include <string>
#include <vector>

#include "mpc/predictor.hpp"
#include "pinn/pinn_model.hpp"

namespace pinnpc::mpc {

// Which Jacobians the affine models take (docs/pinn.md, "Jacobians of the residual"):
//   network     the whole model's: A_k = ∂Φ/∂x₀, B_k = ∂Φ/∂u (the network's reverse sweep)
//   rigid_body  residual models only: the SRB step's, A_k = ∂x_SRB/∂x₀, B_k = ∂x_SRB/∂u; the
//               network's term enters c_k as its value at (x̄_k, ū_k) (its derivatives are
//               neglected: learned from closed-loop data, they are the least reliable part of
//               the model). The affine model is still exact at the point; the QP has the
//               SRB-RK4 predictor's sparsity.
enum class JacobianSource { network, rigid_body };

class PinnPredictor final : public Predictor {
 public:
  // Throws InputError("pinn predictor", "jacobians", …) for rigid_body with a direct-form model
  // and InputError("pinn predictor", "precision", …) for float32 without rigid_body.
  // precision: the arithmetic of the network's batched forward pass over the horizon
  // (pinn::Precision; rigid_body only, where the network is evaluated for its value alone).
  explicit PinnPredictor(std::shared_ptr<const pinn::PinnModel> model,
                         JacobianSource jacobians = JacobianSource::network,
                         pinn::Precision precision = pinn::Precision::float64);

  std::string name() const override { return "pinn"; }
  // network: A's position columns are the identity on p (Φ is translation invariant: p₀
  // enters only through x = x₀ + …, also for the residual form's SRB step); every other entry
  // may be non-zero; B dense. rigid_body: srb_rk4_structure().
  ModelStructure structure() const override;
  void linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                 AffineModel& out) const noexcept override;
  // rigid_body: the network's layers over the horizon as one matrix product each
  // (PinnModel::predict_body_jacobians_batch); network: linearize() step by step.
  void linearize_horizon(const HorizonData& data, double dt, std::span<const State> x_bar,
                         std::span<const Input> u_bar, std::span<AffineModel> out) const noexcept override;

  // The step context of step k: the planned stance data.stance[k] and r̂_p (m, torso frame,
  // from the base origin) = data.payload_estimate's CoM p_BP_B with the height the model's
  // payload_offset_z (the height its training data assumed); r̂_p = 0 below 1 kg, where the
  // identifier reports no offset.
  pinn::StepContext context(const HorizonData& data, int k) const noexcept;

  const pinn::PinnModel& model() const noexcept { return *model_; }
  JacobianSource jacobians() const noexcept { return jacobians_; }
  pinn::Precision precision() const noexcept { return precision_; }

 private:
  std::shared_ptr<const pinn::PinnModel> model_;
  JacobianSource jacobians_ = JacobianSource::network;
  pinn::Precision precision_ = pinn::Precision::float64;
  bool needs_r_p_ = false;          // residual form with the composite payload
  mutable pinn::PinnWorkspace ws_;  // the network's scratch (linearize is logically const)
  // linearize_horizon's scratch (kMaxHorizon entries each): step contexts, predictions, Jacobians.
  mutable std::vector<pinn::StepContext> ctx_;
  mutable std::vector<State> x_next_;
  mutable std::vector<pinn::PinnJacobians> J_;
};

}  // namespace pinnpc::mpc
