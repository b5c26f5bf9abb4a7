#pragma once
// The PINN predictor of the NMPC (the paper's Algorithm 1: x_{k+i+1} = Φ(x_{k+i}, u, T, ω̂)):
// the learned surrogate pinn::PinnModel over one step of length dt with r_c = data.r_c[k]
// and ω̂ = data.payload, linearized about (x̄_k, ū_k) with the network's exact Jacobians:
//   A_k = ∂Φ/∂x₀, B_k = ∂Φ/∂u, c_k = Φ(x̄_k, ū_k) − A_k x̄_k − B_k ū_k.
// The network is trained for step lengths up to its t_max (the model file's; 0.03 s for the
// shipped model): dt beyond it extrapolates in time (the MPC's settings should match it).
// One predictor is used by one thread at a time (it keeps the network's workspace).
#include <memory>
#include <string>

#include "mpc/predictor.hpp"
#include "pinn/pinn_model.hpp"

namespace pinnpc::mpc {

class PinnPredictor final : public Predictor {
 public:
  explicit PinnPredictor(std::shared_ptr<const pinn::PinnModel> model);

  std::string name() const override { return "pinn"; }
  // A: the position columns are the identity on p (Φ is translation invariant: p₀ enters
  // only through x = x₀ + …); every other entry may be non-zero. B: dense.
  ModelStructure structure() const override;
  void linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                 AffineModel& out) const noexcept override;

  const pinn::PinnModel& model() const noexcept { return *model_; }

 private:
  std::shared_ptr<const pinn::PinnModel> model_;
  mutable pinn::PinnWorkspace ws_;  // the network's scratch (linearize is logically const)
};

}  // namespace pinnpc::mpc
