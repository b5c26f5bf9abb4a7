#pragma once
// Settings of the MPC problem (docs/mpc.md): horizon, weights, force and rate bounds,
// optional state bounds and the QP solver settings.
//
// Units: states in the docs/design.md convention (m, rad, m/s, rad/s), forces in N (world frame),
// rates Δu in N per prediction step.
#include <string_view>

#include "common/types.hpp"
#include "qp/settings.hpp"

namespace pinnpc::mpc {

// N: the unit of both QP backends' force variables ũ = u / kForceUnit (mpc.hpp, condensed_qp.hpp).
inline constexpr double kForceUnit = 100.0;
inline constexpr double kForceUnitSquared = kForceUnit * kForceUnit;  // N²

// Largest horizon the fixed-size horizon tables hold.
inline constexpr int kMaxHorizon = 50;

// The QP settings the MPC uses unless told otherwise (docs/mpc.md, "Solver settings"):
// 4 equilibration passes (the force variables are already in units of 100 N), renewed every
// 10 updates, tolerances 1e-3, a termination check every 5 iterations from the 15th (no
// warm-started MPC solve met the tolerances sooner, docs/mpc.md) so that a warm-started solve
// stops after a few tens of iterations, at most 400 iterations, no polishing.
qp::Settings default_mpc_qp_settings();

// The QP path of Mpc (docs/mpc.md "The condensed backend"): the sparse QP of mpc/mpc.hpp solved
// by src/qp's OSQP-algorithm solver (the reference), or the same QP condensed on the stance
// forces (mpc/condensed_qp.hpp: states and swing forces eliminated, dense ADMM).
enum class QpBackend { sparse, condensed };
std::string_view qp_backend_name(QpBackend b);
// The backend of a name ("sparse" | "condensed"), false for another.
bool parse_qp_backend(std::string_view name, QpBackend& out);

struct MpcSettings {
  int horizon = 10;    // N, prediction steps, in [1, kMaxHorizon]
  double dt = 0.03;    // s, prediction step length, > 0
  // Diagonal of Q (12), weight of (x_i − x_ref,i)², i = 1..N, order [p, Θ, v, ω]; ≥ 0.
  State q_weights = (State() << 5e4, 5e4, 1e5, 2e4, 4e4, 2e4, 1e3, 1e3, 1e3, 1e2, 1e2, 1e2).finished();
  // Diagonal of R per force axis (x, y, z; the same for every foot), weight of Δu_j², 1/N²; ≥ 0.
  Vec3 r_weights = Vec3(1e-5, 1e-5, 1e-5);
  // α of the regularization α Σ_j ‖u_j‖² (1/N²), ≥ 0: picks the smallest internal force
  // among the force distributions that give the same wrench (docs/mpc.md).
  double u_regularization = 1e-6;
  // β of the proximal term β Σ_j ‖u_j − ū_j‖² (1/N²), ≥ 0: damps the change of the forces
  // from the linearization point ū (the previous solution) — a Levenberg–Marquardt-type step
  // control for nonlinear predictors, whose affine models hold only near ū. 0: none (the
  // convex MPC's model is affine everywhere).
  double step_weight = 0.0;
  double mu = 0.6;         // friction coefficient of the pyramid |f_x|, |f_y| ≤ μ f_z, in (0, 2]
  double fz_min = 10.0;    // N, least normal force of a stance foot, ≥ 0
  double fz_max = 1500.0;  // N, largest normal force of a stance foot, > fz_min
  // N per step, |Δu| bound per axis while a foot stays in stance (relaxed across a contact
  // switch, where the force must jump to or from zero), > 0 (may be +inf).
  Vec3 du_max = Vec3(400.0, 400.0, 800.0);
  // The motors' effort rows per foot on the first min(effort_steps, horizon) steps (mpc/
  // effort_limits.hpp, docs/mpc.md "Motor limits"; pattern fixed at setup), in [0, kMaxHorizon];
  // 0: none. |M_leg F_leg + τ0|_j ≤ (1 − effort_margin) τ_max,j with the horizon's maps
  // (HorizonData::efforts; rows free while its τ_max is infinite).
  int effort_steps = kMaxHorizon;
  // Share of each motor's limit the effort rows keep free, in [0, 1): for what the planned force
  // does not carry — the Jacobian's change while a force is held between updates, the composite
  // PID forces, the estimate's attitude error (docs/mpc.md "Motor limits").
  double effort_margin = 0.05;
  bool state_bounds = false;  // add the rows x_min ≤ x_i ≤ x_max, i = 1..N (pattern fixed at setup)
  State x_min = State::Constant(-qp::kInfinity);  // lower state bounds (used if state_bounds)
  State x_max = State::Constant(qp::kInfinity);   // upper state bounds (used if state_bounds), ≥ x_min
  qp::Settings qp = default_mpc_qp_settings();    // QP solver settings
  // When the QP's iteration budget (qp.max_iter) runs out short of 10× the tolerances: true
  // applies the last ADMM iterate (MpcStatus::iteration_limit, the bounded compute of a
  // real-time MPC: the iterate is near the optimum after tens of warm-started iterations);
  // false reports failed, and the controller holds its previous forces (docs/mpc.md).
  bool accept_iteration_limit = true;
  // The QP path (above). condensed takes the same qp settings (ρ, σ, α, scaling passes,
  // tolerances, termination checks, max_iter, adaptive ρ) and no state bounds.
  QpBackend qp_backend = QpBackend::sparse;
  // condensed only: ADMM iterations (≤ qp.max_iter) before an interior-point solve takes over
  // from its iterate, and the interior point's iteration limit (0: no interior point, ADMM up to
  // qp.max_iter). docs/mpc.md "The condensed backend".
  int condensed_admm_iterations = 25;
  int condensed_ipm_iterations = 40;
  // condensed only: > 0 solves with the dual active-set method first (exact to rounding; at most
  // this many constraint additions and drops), ADMM and the interior point only when it fails;
  // 0: ADMM, then the interior point. docs/mpc.md "The dual active-set solve".
  int condensed_active_set_iterations = 0;

  // Throws InputError("mpc settings", field, "expected …, got …") for the first bad field.
  void validate() const;
};

// The dual active set's limit in the controllers' MPCs: the logged closed-loop QPs need ≤ 91
// additions and drops (docs/mpc.md "The dual active-set solve").
inline constexpr int kDefaultActiveSetIterations = 500;

// The settings the trotting controllers' MPCs start from (cmpc, OPI + cMPC, l1-mpc, opi-pinnpc,
// opi-srb; their tuned weights are applied on top): MpcSettings{} with the condensed QP path,
// solved by the dual active set (ADMM and the interior point where it fails).
// Chosen in issue 28 (docs/mpc.md "The default backend"): on the standard and hard sets over five
// seeds every MPC controller tracks as with the sparse solver to within the closed loop's own
// sensitivity to the QP's tolerance, at 3–17× less MPC time. MpcSettings{} keeps `sparse`, the
// reference path and the one with state bounds; `qp_backend: sparse` selects it in a scenario.
MpcSettings default_controller_mpc_settings();

}  // namespace pinnpc::mpc
