#pragma once
// libtorch side of the PINN (trainer target only; includes torch — do not include this
// header outside src/pinn/trainer*.cpp and the trainer's tests).
//
// Everything is vectorized over a batch (rows) and works in any floating dtype (the trainer
// uses float32; the tests use float64 to compare with the C++ SRB model to 1e-9).
#include <torch/torch.h>

#include "dynamics/srb_params.hpp"
#include "pinn/layout.hpp"
#include "pinn/model_file.hpp"

namespace pinnpc::pinn::torch_impl {

// Heading-frame features (B × 37, layout.hpp) from x₀ (B×12), u (B×12), r_c (B×12),
// t (B), w (B×4), all world frame as in TrainingPairs; with `stance` (B × 4, 0/1) defined,
// the 4 stance flags are appended (B × 41, contact inputs).
torch::Tensor features(const torch::Tensor& x0, const torch::Tensor& u, const torch::Tensor& r_c,
                       const torch::Tensor& t, const torch::Tensor& w, const torch::Tensor& stance = {});

// Labels Δ_H (B × 12) of the network from x₀ and the recorded x(T): the change of state in
// the heading frame of x₀, Euler-angle differences wrapped to (−π, π].
torch::Tensor heading_deltas(const torch::Tensor& x0, const torch::Tensor& xT);

// x(t) = x₀ + Q(ψ₀) Δ_H (B × 12), the inverse of heading_deltas (yaw not wrapped).
torch::Tensor compose_state(const torch::Tensor& x0, const torch::Tensor& delta_H);

// The SRB dynamics f(x, u, r_c, w) of dynamics/srb_model.hpp (B × 12), including the CoM
// offset terms and, if srb.gyroscopic, the gyroscopic term. Differentiable.
torch::Tensor srb_f(const dynamics::SrbParams& srb, const torch::Tensor& x, const torch::Tensor& u,
                    const torch::Tensor& r_c, const torch::Tensor& w);

// Rigid-body parameters per row (B rows): what SrbParams holds, batched.
struct BodyRows {
  torch::Tensor mass;   // B × 1, kg
  torch::Tensor com;    // B × 3, m, CoM minus base origin, torso frame
  torch::Tensor I;      // B × 3 × 3, kg·m², about the CoM, torso axes
  torch::Tensor I_inv;  // B × 3 × 3
};

// The composite bodies of the robot `srb` and payloads of mass m_p (B × 1, kg) at r_p
// (B × 3, m, torso frame, from the base origin) with inertia m_p · payload.inertia_per_kg
// (dynamics::composite_srb_params, batched).
BodyRows composite_rows(const dynamics::SrbParams& srb, const dynamics::PayloadPhysics& payload,
                        const torch::Tensor& m_p, const torch::Tensor& r_p);

// The rows `idx` (Long tensor) of every member.
BodyRows select_rows(const BodyRows& b, const torch::Tensor& idx);

// f with per-row bodies (gravity and gyroscopic from srb) and the payload's angular
// acceleration term p (B × 3; undefined: none). srb_f(srb, …, w) is
// srb_f_rows(srb, {m + m_p, com_B, I_B, I_B⁻¹}, …, p).
torch::Tensor srb_f_rows(const dynamics::SrbParams& srb, const BodyRows& body, const torch::Tensor& x,
                         const torch::Tensor& u, const torch::Tensor& r_c, const torch::Tensor& p);

// The state in the heading frame of x₀ reached by the change Δ_H (B × 12):
// [Δp_H, roll₀ + Δroll, pitch₀ + Δpitch, Δyaw, v_H0 + Δv_H, ω_H0 + Δω_H], x₀'s part read
// from the features φ (B × 37).
torch::Tensor heading_state(const torch::Tensor& phi, const torch::Tensor& delta_H);

// f of the SRB model in the heading frame at that state with the inputs of φ (u_H, r_H,
// [m̂_p, p̂_H]); equals Rz(ψ₀)ᵀ-rotated world f by the model's invariance (tested).
// payload.model == composite: the composite body of the robot and the payload of mass φ's
// m̂_p at r_p (B × 3, torso frame; required then, ignored otherwise), with no p term.
torch::Tensor heading_f(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& delta_H,
                        const dynamics::PayloadPhysics& payload = {}, const torch::Tensor& r_p = {});
// The same with the rows' bodies given (composite_rows of φ's m̂_p, computed once).
torch::Tensor heading_f_body(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& delta_H,
                             const BodyRows& body);

// The SRB term of the residual form in the heading frame of x₀: Δ_H of one RK4 step over t
// (B, s; any sign) of the SRB model from the heading-frame state of φ (p = 0, yaw 0, x₀'s
// roll, pitch, v_H, ω_H) with φ's u_H, r_H held, i.e. Rz(ψ₀)ᵀ-rotated (RK4_SRB(x₀, t) − x₀)
// (the model's invariance). body defined (composite rows): that body, no p term; undefined
// (body.mass undefined): the nominal srb with φ's m̂_p and p̂_H (the paper's payload).
torch::Tensor srb_rk4_delta(const dynamics::SrbParams& srb, const torch::Tensor& phi, const torch::Tensor& t,
                            const BodyRows& body);

// The MLP N with the input/output normalization and the hard initial condition:
// rate(φ) = μ_out + σ_out ⊙ N((φ − μ_in)/σ_in), Δ_H(t) = t · rate.
class PinnNetImpl : public torch::nn::Module {
 public:
  // inputs: the number of features (kNumFeatures, or kMaxFeatures with contact inputs).
  // force_inputs false: the first layer's columns on the 12 force features are zero and kept
  // zero (their gradients are masked), so the network does not depend on the forces.
  PinnNetImpl(int hidden_layers, int hidden_width, Activation activation, const Normalization& norm,
              torch::Dtype dtype, int inputs = kNumFeatures, bool force_inputs = true);

  // rate (B × 12) of features φ (B × inputs, raw units).
  torch::Tensor rate(const torch::Tensor& phi);
  // rate and its derivative with respect to the feature t (B × 12 each), by propagating the
  // tangent ∂/∂t through the layers alongside the values (exact forward-mode derivative;
  // differentiable by autograd with respect to the weights).
  std::pair<torch::Tensor, torch::Tensor> rate_and_dt(const torch::Tensor& phi);
  // Δ_H(t) = t ⊙ rate and dΔ_H/dt = rate + t ⊙ ∂rate/∂t, t = φ[:, feat::t].
  std::pair<torch::Tensor, torch::Tensor> delta_and_dt(const torch::Tensor& phi);

  // The weights as model-file layers (double), and loading them back.
  std::vector<DenseLayer> export_layers() const;
  void import_layers(const std::vector<DenseLayer>& layers);

  Activation activation() const { return activation_; }
  const std::vector<torch::nn::Linear>& linears() const { return linears_; }

 private:
  torch::Tensor act(const torch::Tensor& z) const;
  torch::Tensor act_slope(const torch::Tensor& z, const torch::Tensor& a) const;  // σ'(z), a = σ(z)

  Activation activation_;
  std::vector<torch::nn::Linear> linears_;
  torch::Tensor mu_in_, sd_in_, mu_out_, sd_out_;
};
TORCH_MODULE(PinnNet);

}  // namespace pinnpc::pinn::torch_impl
