#include "mpc/pinn_predictor.hpp"

#include "common/error.hpp"
#include "mpc/srb_rk4_predictor.hpp"

namespace pinnpc::mpc {

PinnPredictor::PinnPredictor(std::shared_ptr<const pinn::PinnModel> model, JacobianSource jacobians,
                             pinn::Precision precision)
    : model_(std::move(model)),
      jacobians_(jacobians),
      precision_(precision),
      needs_r_p_(model_->form() == pinn::ModelForm::residual &&
                 model_->file().payload.model == dynamics::PayloadModel::composite),
      ws_(*model_),
      ctx_(kMaxHorizon),
      x_next_(kMaxHorizon),
      J_(kMaxHorizon) {
  static_assert(pinn::kMaxBatch >= kMaxHorizon, "a horizon must fit one batch");
  if (jacobians_ == JacobianSource::rigid_body && model_->form() != pinn::ModelForm::residual)
    throw InputError("pinn predictor", "jacobians",
                     "expected network for a direct-form model (rigid_body needs a residual model), got rigid_body");
  if (precision_ == pinn::Precision::float32 && jacobians_ != JacobianSource::rigid_body)
    throw InputError("pinn predictor", "precision",
                     "expected float64 with the network's Jacobians (float32 is the rigid_body path's), got float32");
}

ModelStructure PinnPredictor::structure() const {
  if (jacobians_ == JacobianSource::rigid_body) return srb_rk4_structure();
  ModelStructure s;
  s.A.setConstant(true);
  s.A.middleCols<3>(sx::p).setConstant(false);
  for (int i = 0; i < 3; ++i) s.A(sx::p + i, sx::p + i) = true;
  s.B.setConstant(true);
  return s;
}

pinn::StepContext PinnPredictor::context(const HorizonData& data, int k) const noexcept {
  pinn::StepContext c;
  c.stance = data.stance[k];
  if (needs_r_p_ && data.payload_estimate.mass_kg >= 1.0) {
    c.r_p_B = data.payload_estimate.p_BP_B;
    c.r_p_B.z() = model_->file().payload_offset_z;  // the height the model was trained with
  }
  return c;
}

void PinnPredictor::linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                              AffineModel& out) const noexcept {
  pinn::PinnJacobians J;
  const pinn::StepContext ctx = context(data, k);
  const State x_next = jacobians_ == JacobianSource::rigid_body
                           ? model_->predict_body_jacobians(ws_, x_bar, u_bar, data.r_c[k], dt, data.payload, J, ctx)
                           : model_->predict_jacobians(ws_, x_bar, u_bar, data.r_c[k], dt, data.payload, J, ctx);
  out.A = J.A;
  out.B = J.B;
  out.c = x_next - J.A * x_bar - J.B * u_bar;
}

void PinnPredictor::linearize_horizon(const HorizonData& data, double dt, std::span<const State> x_bar,
                                      std::span<const Input> u_bar, std::span<AffineModel> out) const noexcept {
  if (jacobians_ != JacobianSource::rigid_body) {
    Predictor::linearize_horizon(data, dt, x_bar, u_bar, out);
    return;
  }
  const std::size_t n = out.size();
  // r̂_p is held over the horizon: one context, the planned stance per step.
  const pinn::StepContext c0 = context(data, 0);
  for (std::size_t k = 0; k < n; ++k) {
    ctx_[k] = c0;
    ctx_[k].stance = data.stance[k];
  }
  const std::span<const FootVecs> r_c(data.r_c.data(), n);
  model_->predict_body_jacobians_batch(ws_, x_bar, u_bar, r_c, dt, data.payload, {ctx_.data(), n},
                                       {x_next_.data(), n}, {J_.data(), n}, precision_);
  for (std::size_t k = 0; k < n; ++k) {
    out[k].A = J_[k].A;
    out[k].B = J_[k].B;
    out[k].c = x_next_[k] - J_[k].A * x_bar[k] - J_[k].B * u_bar[k];
  }
}

}  // namespace pinnpc::mpc
