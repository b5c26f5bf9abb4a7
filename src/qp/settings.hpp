#pragma once
// Settings, status values and the result of the QP solver (OSQP's algorithm, see docs/qp.md).
// Problem: minimize ½xᵀPx + qᵀx subject to l ≤ Ax ≤ u, x ∈ Rⁿ, A ∈ R^{m×n}.
#include <Eigen/Core>
#include <string_view>

namespace pinnpc::qp {

// Bounds at or beyond ±kInfinity are infinite (OSQP's convention; ±inf are clamped to it).
inline constexpr double kInfinity = 1e30;

struct Settings {
  double rho = 0.1;                     // initial ADMM step size ρ (scaled problem), > 0
  double sigma = 1e-6;                  // primal regularization σ, > 0
  double alpha = 1.6;                   // over-relaxation α, in (0, 2)
  double rho_min = 1e-6;                // lower clamp of ρ (and ρ of free rows), > 0
  double rho_max = 1e6;                 // upper clamp of ρ, ≥ rho_min
  double rho_eq_over_rho_ineq = 1e3;    // ρ factor for equality rows (u − l < 1e-4 scaled), ≥ 1
  int scaling = 10;                     // modified Ruiz equilibration passes, ≥ 0 (0 = off)
  bool adaptive_rho = true;             // adapt ρ from the primal/dual residual ratio
  int adaptive_rho_interval = 50;       // iterations between ρ adaptations, ≥ 1 (OSQP 1.0 default)
  double adaptive_rho_tolerance = 5.0;  // refactor only if ρ changes by more than this factor, ≥ 1
  // Matrix value updates per Ruiz re-equilibration, ≥ 1. 1: every update (OSQP). k > 1 (not in
  // OSQP): the first update after setup() and every k-th one re-equilibrate, those in between
  // scale the new values by the D, E, c in force (a parametric problem whose values drift
  // slowly, as the MPC's, keeps a fitting scaling for a while; docs/qp.md).
  int equilibrate_interval = 1;
  int max_iter = 4000;                  // maximum ADMM iterations, ≥ 1
  double eps_abs = 1e-3;                // absolute tolerance of residuals and gap, ≥ 0
  double eps_rel = 1e-3;                // relative tolerance of residuals and gap, ≥ 0
  double eps_prim_inf = 1e-4;           // primal infeasibility certificate tolerance, > 0
  double eps_dual_inf = 1e-4;           // dual infeasibility certificate tolerance, > 0
  bool scaled_termination = false;      // test residuals of the scaled problem instead
  bool check_dualgap = true;            // also require |duality gap| ≤ eps (OSQP 1.0)
  int check_termination = 25;           // iterations between termination checks, ≥ 0 (0 = at end)
  // First iteration that may check termination, ≥ 0 (not in OSQP; 0: from the first multiple
  // of check_termination). A warm-started parametric solve that is known to need k iterations
  // skips the checks (residual products) before k; the iterates are the same.
  int check_termination_from = 0;
  bool warm_start = true;               // start solve() from the last iterates (else from zero)
  bool polish = false;                  // refine the solution on the guessed active set
  double delta = 1e-6;                  // regularization of the polishing system, > 0
  int polish_refine_iter = 3;           // iterative refinement steps in polishing, ≥ 0
  double time_limit = 0.0;              // s, limit of one solve() (ADMM loop), ≥ 0 (0 = none)

  // Throws pinnpc::InputError("qp settings", field, "expected …, got …") for a bad field.
  void validate() const;
};

enum class Status {
  unsolved,                      // setup done, solve() not called yet
  solved,                        // residuals (and gap) within eps_abs/eps_rel
  solved_inaccurate,             // within 10×eps when the iteration budget ran out
  primal_infeasible,             // Result::prim_inf_cert certifies it
  primal_infeasible_inaccurate,  // certificate within 10×eps_prim_inf
  dual_infeasible,               // Result::dual_inf_cert certifies it (unbounded below)
  dual_infeasible_inaccurate,    // certificate within 10×eps_dual_inf
  max_iterations,                // max_iter reached
  time_limit,                    // time_limit reached
  non_convex,                    // P not symmetric PSD (KKT inertia wrong) or iterates diverged
};

// Lower-case name with underscores, e.g. "primal_infeasible".
std::string_view status_name(Status s);

// Outcome of an update of the problem data (hot path: no allocation, no exception).
enum class UpdateStatus {
  ok,
  not_set_up,          // setup() was not called
  dimension_mismatch,  // vector or matrix size differs from setup
  pattern_mismatch,    // sparsity pattern differs from the one given to setup
  invalid_bounds,      // l > u or NaN in a bound
  non_finite,          // NaN or inf in q or matrix values
};

std::string_view update_status_name(UpdateStatus s);

struct Result {
  Status status = Status::unsolved;
  Eigen::VectorXd x;              // (n) primal solution (NaN if infeasible)
  Eigen::VectorXd y;              // (m) multipliers of l ≤ Ax ≤ u: > 0 at u, < 0 at l (NaN if infeasible)
  Eigen::VectorXd z;              // (m) Ax projected on [l, u]
  Eigen::VectorXd prim_inf_cert;  // (m) δy with ‖δy‖∞ = 1 if primal infeasible, else NaN
  Eigen::VectorXd dual_inf_cert;  // (n) δx with ‖δx‖∞ = 1 if dual infeasible, else NaN
  double objective = 0.0;         // ½xᵀPx + qᵀx (no constant term)
  double duality_gap = 0.0;       // xᵀPx + qᵀx + S_C(y), the primal–dual objective gap
  int iterations = 0;             // ADMM iterations of the last solve()
  int rho_updates = 0;            // ρ refactorizations in the last solve()
  // Numeric KKT factorizations of the last solve(): the one of the data updates since the
  // previous solve() (0 or 1, however many updates) plus the ρ updates.
  int factorizations = 0;
  double rho = 0.0;               // ρ at the end of the last solve()
  double prim_res = 0.0;          // ‖Ax − z‖∞ (unscaled)
  double dual_res = 0.0;          // ‖Px + q + Aᵀy‖∞ (unscaled)
  bool polished = false;          // the polished solution was accepted
  double setup_ms = 0.0;          // ms, setup() (scaling, ordering, factorization)
  double update_ms = 0.0;         // ms, data updates since the previous solve() (their KKT factorization included)
  double solve_ms = 0.0;          // ms, ADMM loop of the last solve()
  double polish_ms = 0.0;         // ms, polishing of the last solve()
};

}  // namespace pinnpc::qp
