#pragma once
// Explicit 4th-order Runge–Kutta discretization of the SRB model over one step of length
// T, with u, r_c and w held constant over the step (zero-order hold), and the exact
// Jacobians of that discrete map obtained by differentiating through the four stages.
//   k1 = f(x), k2 = f(x + T/2 k1), k3 = f(x + T/2 k2), k4 = f(x + T k3)
//   x⁺ = x + T/6 (k1 + 2 k2 + 2 k3 + k4)
// Allocation-free, no I/O, never throws. T in s (> 0 for a forward step).
#include "dynamics/srb_model.hpp"

namespace pinnpc::dynamics {

// x⁺ after one RK4 step of length T (s).
State rk4_step(const SrbModel& model, const State& x, const Input& u, const FootVecs& r_c,
               const Payload& w, double T) noexcept;

// x⁺ and its Jacobians: J.A = ∂x⁺/∂x, J.B = ∂x⁺/∂u, J.G = ∂x⁺/∂w.
State rk4_step_jacobians(const SrbModel& model, const State& x, const Input& u, const FootVecs& r_c,
                         const Payload& w, double T, SrbJacobians& J) noexcept;

}  // namespace pinnpc::dynamics
