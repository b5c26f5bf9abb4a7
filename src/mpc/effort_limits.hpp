#pragma once
// The motors' effort limits as linear rows on the stance feet's forces (docs/mpc.md "Motor
// limits"), shared by the MPC (mpc/mpc.hpp) and the stance-force QP (control/stance_force_qp.hpp).
//
// The leg controller's stance law is affine in the foot force: τ_leg = M_leg F_leg + τ0_leg
// (locomotion::LegController::stance_effort_map: M = −J_Fᵀ, τ0 = −D q̇). With the motor limit
// τ_max and a margin ε (the QP's setting), each stance foot gets three rows
//
//     −(1 − ε) τ_max,j − τ0_j  ≤  (M_leg F_leg)_j  ≤  (1 − ε) τ_max,j − τ0_j,   j = HAA, HFE, KFE
//
// and a swing foot (F = 0 by its force rows) the same rows without τ0, which F = 0 satisfies.
// The controller writes the maps at its current configuration; the QPs read them as given.
#include <array>

#include "common/types.hpp"
#include "qp/settings.hpp"

namespace pinnpc::mpc {

struct LegEffortLimits {
  // M_leg (3×3, rows HAA, HFE, KFE; columns f_x, f_y, f_z world): joint effort per unit of foot
  // force, m (hinge rows) | dimensionless (slide rows).
  std::array<Mat3, kNumLegs> M = zero_per_leg<Mat3>();
  // τ0 (12, N·m | N, joint order of q): the stance law's force-independent efforts (damping).
  Vec12 tau_0 = Vec12::Zero();
  // τ_max (12, N·m | N, > 0, joint order of q): the motors' limits; ≥ qp::kInfinity: no limit
  // (the rows are free), the default.
  Vec12 tau_max = Vec12::Constant(qp::kInfinity);
};

// The bounds [lo, hi] (N·m | N) of row j (0..2) of `leg`: those of the header for a stance foot,
// ±(1 − margin) τ_max,j for a swing foot; ±qp::kInfinity where τ_max is.
inline void effort_row_bounds(const LegEffortLimits& e, double margin, int leg, int j, bool stance, double& lo,
                              double& hi) noexcept {
  const int q = kJointsPerLeg * leg + j;
  const double lim = e.tau_max[q];
  if (!(lim < qp::kInfinity)) {  // qp::kInfinity or beyond (or NaN): no limit
    lo = -qp::kInfinity;
    hi = qp::kInfinity;
    return;
  }
  const double b = (1.0 - margin) * lim, off = stance ? e.tau_0[q] : 0.0;
  lo = -b - off;
  hi = b - off;
}

}  // namespace pinnpc::mpc
