#include "dynamics/rk4.hpp"

namespace pinnpc::dynamics {

namespace {

// Sensitivities carried through the stages: ∂(·)/∂[x | u | w], 12 × 28.
constexpr int kSensCols = kStateDim + kInputDim + kPayloadDim;
using Sens = Eigen::Matrix<double, 12, kSensCols>;

// K = ∂k/∂[x | u | w] of a stage evaluated at x + h·k_prev, with S = ∂k_prev/∂[x | u | w]:
//   K = A (Z + h S) + [0 | B | G] = [A | B | G] + h A S,   Z = [I | 0 | 0].
// A S uses the structure of A = ∂f/∂x: ṗ = v exactly and no component of f depends on p
// or v, so below its first three rows only the Θ and ω columns of A are nonzero.
void stage_sensitivity(const SrbJacobians& J, double h, const Sens& S, Sens& K) {
  K.topRows<3>() = h * S.middleRows<3>(sx::v);
  // Coefficient-based products: these shapes are too small for Eigen's blocked GEMM path.
  K.bottomRows<9>().noalias() = (h * J.A.block<9, 3>(sx::theta, sx::theta)).lazyProduct(S.middleRows<3>(sx::theta));
  K.bottomRows<9>().noalias() += (h * J.A.block<9, 3>(sx::theta, sx::w)).lazyProduct(S.middleRows<3>(sx::w));
  K.leftCols<kStateDim>() += J.A;
  K.middleCols<kInputDim>(kStateDim) += J.B;
  K.rightCols<kPayloadDim>() += J.G;
}

}  // namespace

State rk4_step(const SrbModel& model, const State& x, const Input& u, const FootVecs& r_c,
               const Payload& w, double T) noexcept {
  const State k1 = model.f(x, u, r_c, w);
  const State k2 = model.f(x + 0.5 * T * k1, u, r_c, w);
  const State k3 = model.f(x + 0.5 * T * k2, u, r_c, w);
  const State k4 = model.f(x + T * k3, u, r_c, w);
  return x + (T / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

State rk4_step_jacobians(const SrbModel& model, const State& x, const Input& u, const FootVecs& r_c,
                         const Payload& w, double T, SrbJacobians& J) noexcept {
  SrbJacobians Js;
  Sens K1, K2, K3, K4;

  const State k1 = model.f_jacobians(x, u, r_c, w, Js);
  K1.leftCols<kStateDim>() = Js.A;
  K1.middleCols<kInputDim>(kStateDim) = Js.B;
  K1.rightCols<kPayloadDim>() = Js.G;

  const State k2 = model.f_jacobians(x + 0.5 * T * k1, u, r_c, w, Js);
  stage_sensitivity(Js, 0.5 * T, K1, K2);
  const State k3 = model.f_jacobians(x + 0.5 * T * k2, u, r_c, w, Js);
  stage_sensitivity(Js, 0.5 * T, K2, K3);
  const State k4 = model.f_jacobians(x + T * k3, u, r_c, w, Js);
  stage_sensitivity(Js, T, K3, K4);

  Sens D = (T / 6.0) * (K1 + 2.0 * K2 + 2.0 * K3 + K4);
  J.A = D.leftCols<kStateDim>();
  J.A.diagonal().array() += 1.0;
  J.B = D.middleCols<kInputDim>(kStateDim);
  J.G = D.rightCols<kPayloadDim>();
  return x + (T / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

}  // namespace pinnpc::dynamics
