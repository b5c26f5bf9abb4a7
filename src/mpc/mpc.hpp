#pragma once
// The MPC problem of the paper (eqs. 4–5) as a sparse QP for src/qp (docs/mpc.md):
//
//   min  Σ_{i=1..N} ‖x_i − x_ref,i‖²_Q + Σ_{j=0..N−1} ‖Δu_j‖²_R + α Σ_j ‖u_j‖²
//   s.t. x_{k+1} = A_k x_k + B_k u_k + c_k          (predictor, k = 0..N−1; x_0 given)
//        with c_k += dt/2 (I + A_k) [0; 0; d_v; d_ω] for a known additive acceleration
//        disturbance d = HorizonData::accel_disturbance (+ accel_residual[k] per step; when
//        non-zero): the zero-order hold of
//        a constant acceleration, exact for a model with A_k = I + A_c dt, A_c² = 0 (the convex
//        predictor), the trapezoidal rule on the step's transition matrix otherwise
//        u_j = u_{j−1} + Δu_j,  u_{−1} = u_prev     (the input applied since the last solve)
//        per foot and step: |f_x|, |f_y| ≤ μ f_z (pyramid), fz_min ≤ f_z ≤ fz_max in stance;
//                           f = 0 in swing (per the gait schedule)
//        |Δu_j| ≤ du_max while the foot stays in stance (free across a contact switch)
//        x_min ≤ x_i ≤ x_max                        (only if settings.state_bounds)
//        per foot and step k < E = min(settings.effort_steps, N): |M_leg f + τ0|_j ≤ (1 − ε) τ_max,j,
//                           j = HAA, HFE, KFE, with the maps of HorizonData::efforts held over
//                           the horizon (the motors' limits, mpc/effort_limits.hpp)
//
// Variables z = [δx_1 … δx_N, ũ_0 … ũ_{N−1}] (n = 24 N) with δx_i = x_i − x_ref,i and
// ũ_j = u_j / kForceUnit. In deviations the tracking cost has no linear term, so the solver's
// relative tolerances are not swamped by −2 Q x_ref (positions grow along the trot, yaw ≈ 3
// rad); in units of 100 N the forces are of order one like the deviations, which conditions
// the ADMM iteration. Δu is eliminated (Δu_j = u_j − u_{j−1}). The rows below are written in
// x and u; in the QP each force column is multiplied by kForceUnit (A, P, q accordingly) and
// force bounds divided by it.
// Rows (m = 44 N, + 12 N with state bounds, + 12 E effort rows), in this order:
//   dynamics     12 N   row 12 k + i:       δx_{k+1} − A_k δx_k − B_k u_k
//                                           = c_k + A_k x_ref,k − x_ref,k+1 (x_ref,0 := x_0)
//   forces       20 N   row 12 N + 20 k + 5 leg + r, r = 0..4:
//                       f_x − μ f_z ≤ 0, f_x + μ f_z ≥ 0, f_y − μ f_z ≤ 0, f_y + μ f_z ≥ 0,
//                       fz_min ≤ f_z ≤ fz_max (stance); every row = 0 (swing)
//   rates        12 N   row 32 N + 12 j + c: u_j − u_{j−1} (u_0 for j = 0, bounds shifted by u_prev)
//   states       12 N   row 44 N + 12 (i−1) + c: δx_i ∈ [x_min − x_ref,i, x_max − x_ref,i] (optional)
//   efforts      12 E   row 44 N (+ 12 N with states) + 12 k + 3 leg + j, k < E, j = 0..2 (HAA, HFE, KFE):
//                       (M_leg f_leg)_j ∈ [−(1 − ε) τ_max,j − τ0_j, (1 − ε) τ_max,j − τ0_j] (stance),
//                       ∈ ±(1 − ε) τ_max,j (swing, where f = 0); free for an infinite τ_max.
//                       Each row is divided by its τ_max,j (entries kForceUnit M / τ_max, bounds
//                       ±(1 − ε) − τ0/τ_max): in units of the motor's limit the rows are of order
//                       one, which kept ADMM at its iteration count (docs/mpc.md "Motor limits")
// The sparsity pattern (P, A) is fixed at setup from the predictor's ModelStructure whatever
// the contact schedule; solve() only writes values (update_A_values / update_bounds /
// update_q) and warm starts from the previous solution.
//
// Use: construct (allocates and sets the QP up), fill data(), then solve(x0, u_prev) at each
// MPC update. solve() allocates nothing, does no I/O and never throws.
#include <memory>
#include <string_view>
#include <vector>

#include "mpc/condensed_qp.hpp"
#include "mpc/predictor.hpp"
#include "mpc/settings.hpp"
#include "qp/solver.hpp"

namespace pinnpc::mpc {

enum class MpcStatus {
  not_solved,         // no solve() yet
  solved,             // QP solved to the tolerances
  solved_inaccurate,  // QP solved to 10× the tolerances (iteration budget ran out)
  iteration_limit,    // the iteration budget ran out short of 10× the tolerances; the last ADMM
                      // iterate is the solution (MpcSettings::accept_iteration_limit)
  infeasible,         // the QP is (certified) primal infeasible
  failed,             // no usable solution (iteration or time limit, non-convexity)
  invalid_data,       // the horizon data or the predictor produced non-finite values
  time_limit,         // the QP's wall-time budget (MpcSettings::qp.time_limit) ran out short of
                      // 10× the tolerances: not applied (the controller falls back)
};

std::string_view mpc_status_name(MpcStatus s);
// True for the statuses whose solution may be applied.
inline bool usable(MpcStatus s) {
  return s == MpcStatus::solved || s == MpcStatus::solved_inaccurate || s == MpcStatus::iteration_limit;
}

// Where the time of the last solve() went (steady clock), ms, and its KKT factorizations.
struct MpcStepTimes {
  double linearize_ms = 0.0;  // ms, the predictor's N affine models
  double build_ms = 0.0;      // ms, writing the QP's A values, bounds and q
  double qp_update_ms = 0.0;  // ms, the solver's data updates (equilibration, KKT factorization)
  double qp_solve_ms = 0.0;   // ms, the ADMM iterations (ρ-update factorizations included)
  int qp_iterations = 0;      // ADMM iterations
  int factorizations = 0;     // numeric KKT factorizations (data update + ρ updates)
};

class QpLog;  // mpc/qp_log.hpp

class Mpc {
 public:
  static constexpr double kForceUnit = mpc::kForceUnit;  // N, unit of the QP's force variables ũ

  // Validates the settings (throws InputError), reads the predictor's structure and sets the
  // QP up. The predictor is shared (e.g. with the controller that updates its parameters).
  Mpc(const MpcSettings& settings, std::shared_ptr<const Predictor> predictor);

  const MpcSettings& settings() const { return settings_; }
  const Predictor& predictor() const { return *predictor_; }
  int horizon() const { return N_; }

  // The horizon data to fill before solve() (reference knots, contact points, schedule,
  // payload parameters).
  HorizonData& data() noexcept { return data_; }
  const HorizonData& data() const noexcept { return data_; }

  // Builds the QP from data() about the linearization points (below) and solves it.
  // x0 (12): current state; u_prev (12) N: the input applied since the last solve (u_{−1}).
  // Linearization points: x̄_0 = x0; for k ≥ 1, x̄_k = the previous solution's x_k, or
  // x_ref[k] before the first usable solution; ū_k = the previous solution's u_k, or u_prev.
  // On a status that is not usable() the previous solution is kept (inputs(), states()).
  MpcStatus solve(const State& x0, const Input& u_prev) noexcept;

  MpcStatus status() const noexcept { return status_; }
  // True once some solve() returned a usable status.
  bool has_solution() const noexcept { return has_solution_; }
  // u_k (12) N, k = 0..N−1, and the predicted x_k, k = 0..N (x_0 = the solve's x0), of the
  // last usable solution.
  const Input& input(int k) const { return u_sol_[k]; }
  const State& state(int k) const { return x_sol_[k]; }
  // The affine models of the last solve, k = 0..N−1.
  const AffineModel& model(int k) const { return models_[k]; }
  const qp::Result& qp_result() const { return solver_.result(); }
  const MpcStepTimes& step_times() const noexcept { return times_; }
  const qp::Solver& qp_solver() const { return solver_; }
  // The condensed backend (MpcSettings::qp_backend = condensed; set up only then).
  const CondensedQp& condensed_qp() const { return condensed_; }
  // Appends every solve's QP (its inputs and affine models, mpc/qp_log.hpp) and outcome to
  // `log` (not owned; nullptr: none, the default). Recording allocates as the log grows: a
  // diagnostic mode (pinnpc sim --record-qps), not the control loop's.
  void set_recorder(QpLog* log) noexcept { recorder_ = log; }

  // Layout of the QP (see the header comment).
  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }
  int x_index(int i) const { return 12 * (i - 1); }       // first column of δx_i, i = 1..N
  int u_index(int j) const { return 12 * N_ + 12 * j; }   // first column of u_j, j = 0..N−1
  int dynamics_row(int k) const { return 12 * k; }
  int force_row(int k, int leg) const { return 12 * N_ + 20 * k + 5 * leg; }
  int rate_row(int j) const { return 32 * N_ + 12 * j; }
  int state_row(int i) const { return 44 * N_ + 12 * (i - 1); }  // only with state bounds
  // Steps with effort rows (E), and the first of the three effort rows (HAA, HFE, KFE) of `leg`
  // at step k < E.
  int effort_steps() const { return E_; }
  int effort_row(int k, int leg) const { return 44 * N_ + (settings_.state_bounds ? 12 * N_ : 0) + 12 * k + 3 * leg; }
  // The QP data of the last solve (P upper triangle, constant; A; q; l; u) of the sparse
  // backend (with the condensed one: those of the setup).
  const qp::SparseMatrix& P() const { return P_; }
  const qp::SparseMatrix& A() const { return A_; }
  const VecX& q() const { return q_; }
  const VecX& lower() const { return l_; }
  const VecX& upper() const { return u_; }

 private:
  // The QP's sparsity pattern and first values, then the solver's setup: build_cost (P),
  // build_constraints (A's structural entries), index_values (where the per-solve values go).
  void build_pattern();
  void build_cost();
  void build_constraints();
  void index_values();
  void fill_bounds_and_cost(const State& x0, const Input& u_prev) noexcept;
  void write_model_values() noexcept;  // −A_k, −B_k·kForceUnit of models_ into A_
  void add_accel_disturbance(double dt) noexcept;  // data_.accel_disturbance (+ accel_residual[k]) into every c_k
  void write_effort_values() noexcept;  // kForceUnit·M_leg of data_.efforts into the effort rows
  MpcStatus solve_sparse(const State& x0, const Input& u_prev) noexcept;
  MpcStatus solve_condensed(const State& x0, const Input& u_prev) noexcept;

  MpcSettings settings_;
  std::shared_ptr<const Predictor> predictor_;
  int N_ = 0, n_ = 0, m_ = 0, E_ = 0;  // E_: steps with effort rows
  HorizonData data_;

  ModelStructure structure_;
  std::vector<std::pair<int, int>> a_entries_, b_entries_;  // (row, col) of the masks
  std::vector<int> a_value_, b_value_;  // value index in A_ of −A_k (k ≥ 1) and −B_k entries
  std::vector<int> effort_value_;       // value index in A_ of the effort rows' M entries

  qp::SparseMatrix P_, A_;
  VecX q_, l_, u_;
  VecX warm_x_, warm_y_;
  qp::Solver solver_;
  CondensedQp condensed_;
  bool condensed_warm_ = false;  // the condensed backend warm-starts from u_sol_
  QpLog* recorder_ = nullptr;

  std::vector<AffineModel> models_;
  std::vector<State> x_bar_, x_sol_;
  std::vector<Input> u_bar_, u_sol_;
  std::array<bool, kNumLegs> prev_stance_{};  // stance of step 0 at the previous solve
  bool has_solution_ = false;
  bool first_solve_ = true;
  MpcStatus status_ = MpcStatus::not_solved;
  MpcStepTimes times_;
};

}  // namespace pinnpc::mpc
