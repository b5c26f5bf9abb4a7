#include "mpc/pinn_predictor.hpp"

namespace pinnpc::mpc {

PinnPredictor::PinnPredictor(std::shared_ptr<const pinn::PinnModel> model) : model_(std::move(model)), ws_(*model_) {}

ModelStructure PinnPredictor::structure() const {
  ModelStructure s;
  s.A.setConstant(true);
  s.A.middleCols<3>(sx::p).setConstant(false);
  for (int i = 0; i < 3; ++i) s.A(sx::p + i, sx::p + i) = true;
  s.B.setConstant(true);
  return s;
}

void PinnPredictor::linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                              AffineModel& out) const noexcept {
  pinn::PinnJacobians J;
  const State x_next = model_->predict_jacobians(ws_, x_bar, u_bar, data.r_c[k], dt, data.payload, J);
  out.A = J.A;
  out.B = J.B;
  out.c = x_next - J.A * x_bar - J.B * u_bar;
}

}  // namespace pinnpc::mpc
