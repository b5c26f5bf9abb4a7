#include "mpc/srb_rk4_predictor.hpp"

#include "dynamics/rk4.hpp"

namespace pinnpc::mpc {

SrbRk4Predictor::SrbRk4Predictor(const dynamics::SrbParams& params, const std::string& source)
    : model_(params, source) {}

ModelStructure SrbRk4Predictor::structure() const { return srb_rk4_structure(); }

ModelStructure srb_rk4_structure() {
  ModelStructure s;
  s.A.setConstant(true);
  // Columns of p: only ∂p⁺/∂p = I.
  s.A.middleCols<3>(sx::p).setConstant(false);
  for (int i = 0; i < 3; ++i) s.A(sx::p + i, sx::p + i) = true;
  // Columns of v: v enters ṗ = v and is carried by v̇ (which does not depend on v).
  s.A.middleCols<3>(sx::v).setConstant(false);
  s.A.block<3, 3>(sx::p, sx::v).setConstant(true);
  for (int i = 0; i < 3; ++i) s.A(sx::v + i, sx::v + i) = true;
  s.B.setConstant(true);
  return s;
}

const dynamics::SrbModel& SrbRk4Predictor::composite_model(const HorizonData::PayloadBody& pb) const noexcept {
  if (!composite_ || !pb.same_as(composite_key_)) {
    // A valid robot plus a payload of mass > 0 with a valid inertia is a valid body: the
    // constructor's validation does not throw here.
    composite_.emplace(dynamics::composite_srb_params(model_.params(), pb.mass_kg, pb.com_B, pb.inertia_B), "composite");
    composite_key_ = pb;
  }
  return *composite_;
}

void SrbRk4Predictor::linearize(const HorizonData& data, int k, double dt, const State& x_bar, const Input& u_bar,
                                AffineModel& out) const noexcept {
  dynamics::SrbJacobians J;
  const HorizonData::PayloadBody& pb = data.payload_body;
  State x_next;
  if (pb.composite && pb.mass_kg > 0.0) {
    x_next = dynamics::rk4_step_jacobians(composite_model(pb), x_bar, u_bar, data.r_c[k], dynamics::Payload::Zero(),
                                          dt, J);
  } else {
    const dynamics::Payload w = pb.composite ? dynamics::Payload::Zero() : data.payload;
    x_next = dynamics::rk4_step_jacobians(model_, x_bar, u_bar, data.r_c[k], w, dt, J);
  }
  out.A = J.A;
  out.B = J.B;
  out.c = x_next - J.A * x_bar - J.B * u_bar;
}

}  // namespace pinnpc::mpc
