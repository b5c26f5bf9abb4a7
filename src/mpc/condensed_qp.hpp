#pragma once
// The MPC's QP condensed on the stance forces (docs/mpc.md "The condensed backend"), the
// structure-exploiting path of Mpc (MpcSettings::qp_backend = condensed).
//
// The sparse QP of mpc/mpc.hpp has the variables [δx_1 … δx_N, ũ_0 … ũ_{N−1}] and the dynamics
// as 12 N equality rows. Here the states are eliminated, δx = G v + h, and so are the forces of
// the swing feet (their rows force f = 0): the variables are v = the stance feet's forces ũ
// (units of kForceUnit = 100 N), 3 per stance foot and step (60 for N = 10 in a trot, 120 when
// standing). With
//
//   h_1 = b_0,  h_{k+1} = A_k h_k + b_k,   b_k = c_k + A_k x_ref,k − x_ref,k+1  (x_ref,0 := x_0)
//   G: block lower triangular, δx_{j+1} ← B̃_j (the stance columns of kForceUnit B_j),
//      δx_{k+1} ← A_k δx_k
//
// the QP is   min ½ vᵀ H v + gᵀ v   s.t.  l ≤ C v ≤ u
//
//   H = Gᵀ (2 Q̄) G + P_vv,  g = Gᵀ (2 Q̄) h + q_v   (P_vv, q_v: the sparse QP's force block)
//
// and its objective plus hᵀ Q̄ h is the sparse QP's ½ zᵀ P z + qᵀ z at the same point. C holds
// the rows of mpc/mpc.hpp that remain (≤ 3 entries each): per stance foot and step the four
// pyramid rows and f_z ∈ [fz_min, fz_max]; the rate rows of the feet in stance at j − 1 and j
// (finite du_max); the effort rows of the stance feet with a finite τ_max. Each row keeps the
// index of its row in the sparse QP (its dual there), which carries duals over from one solve
// to the next as the sparse solver's warm start does.
//
// Solvers: with MpcSettings::condensed_active_set_iterations > 0 (the controllers' default), a
// dual active-set method (Goldfarb–Idnani, qp/dual_active_set.hpp; exact to rounding, warm-started
// from the last solve's active constraints) first; where it fails (not PD, infeasible, its limit),
// or with 0, the ADMM of src/qp (OSQP's iteration, α over-relaxation, ρ per row, adaptive ρ) on
// the Ruiz-equilibrated dense problem; its linear system H + σI + Cᵀ diag(ρ) C (nv × nv) is
// factored once per solve (dense Cholesky; again when ρ adapts). After
// MpcSettings::condensed_admm_iterations without convergence, a Mehrotra predictor-corrector
// interior point continues from the ADMM iterate (≤ condensed_ipm_iterations; one Cholesky of
// H + Cᵀ W C per iteration). Termination: OSQP's primal, dual and gap tests (10× tolerances for
// solved_inaccurate) with the sparse QP's scales (‖2Q̄ δx‖, ‖P_vv v‖, ‖q_v‖, ‖Cᵀ y‖; zᵀPz, qᵀz)
// rather than the condensed g and H v, which carry the free response and cancel at the optimum.
// No infeasibility certificates: an infeasible QP ends at the iteration limit. State bounds are
// not supported (MpcSettings::validate rejects them with this backend). qp.time_limit (> 0)
// bounds the whole solve() (build, factorization, ADMM, interior point): CondensedStatus::time_limit.
//
// setup() allocates for the horizon; solve() allocates nothing, does no I/O, never throws.
#include <array>
#include <chrono>
#include <vector>

#include "mpc/predictor.hpp"
#include "mpc/settings.hpp"
#include "qp/dual_active_set.hpp"

namespace pinnpc::mpc {

// time_limit: qp.time_limit (s, > 0) ran out, from the start of solve(), short of 10× the
// tolerances (as the sparse solver's Status::time_limit).
enum class CondensedStatus { solved, solved_inaccurate, max_iterations, non_convex, invalid_data, time_limit };

struct CondensedResult {
  CondensedStatus status = CondensedStatus::max_iterations;
  int iterations = 0;        // ADMM + interior-point iterations + active-set additions and drops
  int ipm_iterations = 0;    // interior-point iterations (0: ADMM converged within its budget)
  int active_set_iterations = 0;  // the dual active-set solve's additions and drops (main loop;
                                  // the warm start's re-additions not counted)
  int active_set_warm = 0;        // 1: it started from the last solve's active set (≥ 1 constraint)
  bool active_set_fallback = false;  // the active-set solve ran and failed (not PD, infeasible, its
                                     // limit): ADMM and the interior point solved; a time limit
                                     // ends the solve instead (status time_limit)
  int factorizations = 0;   // dense Cholesky factorizations (1 + ρ updates)
  int num_variables = 0;    // nv (3 per stance foot and step)
  int num_rows = 0;         // rows of C
  double objective = 0.0;   // the sparse QP's objective ½ zᵀ P z + qᵀ z at the solution
  double prim_res = 0.0;    // ‖C v − z‖∞ (unscaled)
  double dual_res = 0.0;    // ‖H v + g + Cᵀ y‖∞ (unscaled)
  double build_ms = 0.0;    // ms: G, h, H, g, C and the equilibration
  double factor_ms = 0.0;   // ms: the first factorization
  double solve_ms = 0.0;    // ms: the ADMM iterations (ρ-update factorizations included)
};

// What a solve reads besides the affine models: the horizon data (x_ref, stance, efforts),
// x_0 (12), u_prev (12) N, the stance of step 0 at the previous solve (rate rows of j = 0;
// `first`: none before) and the linearization inputs ū_k (12) N of the proximal term.
struct CondensedInputs {
  const HorizonData* data = nullptr;
  const AffineModel* models = nullptr;  // N
  const Input* u_bar = nullptr;         // N
  State x0 = State::Zero();
  Input u_prev = Input::Zero();
  std::array<bool, kNumLegs> prev_stance{};
  bool first = true;
};

class CondensedQp {
 public:
  // Allocates for the settings' horizon and effort steps (validated settings).
  void setup(const MpcSettings& settings);

  // Builds the condensed QP and solves it, warm-started from the previous solution (the
  // forces of `u_warm` (N × 12, N) and the duals of the last solve), cold (u_warm and y = 0
  // on the first solve or after reset()).
  const CondensedResult& solve(const CondensedInputs& in, const Input* u_warm) noexcept;
  // Forgets the duals and ρ of the previous solves.
  void reset() noexcept;

  // The solution: u_j (12) N (zero on swing feet) and the predicted δx_i (12), i = 1..N.
  const Input& input(int j) const { return u_out_[j]; }
  const State& deviation(int i) const { return dx_out_[i - 1]; }
  const CondensedResult& result() const noexcept { return result_; }
  // The KKT residuals of the last solve on the unscaled condensed problem (tests): primal
  // ‖C v − Π(C v)‖∞ and dual ‖H v + g + Cᵀ y‖∞ of the returned point, complementarity
  // max_r |y_r| · dist(C v, the bound y_r points to).
  double kkt_primal() const noexcept;
  double kkt_dual() const noexcept;
  double kkt_complementarity() const noexcept;

 private:
  using Row = qp::ShortRow;  // key: the row's index in the sparse QP (mpc/mpc.hpp's layout)
  void build(const CondensedInputs& in) noexcept;
  void build_prediction(const CondensedInputs& in) noexcept;
  void build_cost(const CondensedInputs& in) noexcept;
  void build_rows(const CondensedInputs& in) noexcept;
  void add_row(int slot, double lo, double hi, int c0, double v0, int c1 = -1, double v1 = 0.0, int c2 = -1,
               double v2 = 0.0) noexcept;
  void equilibrate() noexcept;
  // The force block's diagonal entry of step j, axis a (the sparse QP's P_uu: Δu differences,
  // α‖u‖², the proximal term), in the condensed units.
  double force_diagonal(int j, int a) const noexcept;
  bool factor() noexcept;
  void warm(const CondensedInputs& in, const Input* u_warm) noexcept;
  void iterate() noexcept;
  // Unscaled residuals and their tolerances at the current iterates; true when solved.
  bool converged(double tol_scale) noexcept;
  void update_rho() noexcept;
  // The interior-point solve from the current ADMM iterate (Mehrotra predictor-corrector on
  // the scaled problem, at most `max_iter` iterations); true when converged(1) holds.
  // Stops early (time_out_) once the deadline passes.
  bool interior_point(int max_iter) noexcept;
  // qp.time_limit: true (and time_out_ set) once it has run out since solve_start_.
  bool out_of_time() noexcept;
  void ipm_start() noexcept;
  bool ipm_factor(double& mu) noexcept;  // residuals, μ and the factored K; false if not PD
  void ipm_direction(bool affine, double sigma_mu) noexcept;
  double ipm_step() const noexcept;
  // The dual active-set solve (qp/dual_active_set.hpp) of the scaled problem: true with x_, y_,
  // z_ at its optimum, false (not PD, infeasible, `max_iter` steps, time limit: time_out_) otherwise.
  bool active_set(int max_iter) noexcept;
  // The sparse QP's termination scales at the current iterate: ‖P z‖∞ = max(‖2Q̄ δx‖∞,
  // ‖P_vv v‖∞), ‖q‖∞ = ‖q_v‖∞, zᵀ P z and qᵀ z (z = [δx; v], δx = G v + h).
  struct SparseScales {
    double pz_inf = 0.0, q_inf = 0.0, zPz = 0.0, qz = 0.0;
  };
  SparseScales sparse_scales() noexcept;
  void finish() noexcept;
  // finish(), the duals kept for the next warm start, solve_ms from t_solve.
  const CondensedResult& finish_solve(std::chrono::steady_clock::time_point t_solve) noexcept;

  MpcSettings s_;
  int N_ = 0, E_ = 0, n_max_ = 0, m_max_ = 0;
  int nv_ = 0, m_ = 0;
  std::array<int, kMaxHorizon + 1> step_col_{};             // first variable of step j; [N] = nv
  std::array<std::array<int, kNumLegs>, kMaxHorizon> col_{};  // first variable of (j, leg), −1 in swing
  // Prediction and cost (unscaled): G (12N × n_max), h (12N), H (n_max²), g.
  Eigen::MatrixXd G_, W_, H_, K_;
  VecX h_, g_, qv_;  // qv_: the force block's linear term q_v (within g_)
  double obj_const_ = 0.0;  // hᵀ Q̄ h
  std::vector<Row> rows_;
  VecX l_, u_;
  // Scaling: x̂ = D⁻¹ v, ŷ = c E⁻¹ y.
  VecX D_, E_row_, col_norm_;
  double c_ = 1.0;
  Eigen::MatrixXd Hs_;  // scaled H
  VecX gs_, ls_, us_;
  std::vector<Row> rows_s_;
  // ADMM iterates (scaled) and work vectors.
  VecX x_, z_, y_, xt_, zt_, rhs_, rho_, rho_inv_, w_;
  double rho_base_ = 0.1;  // ρ of the inequality rows (persists across solves)
  // Residual norms of the last check (scaled problem, for ρ adaptation).
  double rp_s_ = 0.0, rd_s_ = 0.0, np_s_ = 1.0, nd_s_ = 1.0;
  // Interior point, per row (scaled): slacks and multipliers of its upper (û − c x̂ ≥ 0) and
  // lower (c x̂ − l̂ ≥ 0) sides (finite bounds only), their steps, the affine steps' product.
  struct IpmRow {
    bool up = false, lo = false;
    double su = 0.0, sl = 0.0, lu = 0.0, ll = 0.0, rpu = 0.0, rpl = 0.0;
    double dsu = 0.0, dsl = 0.0, dlu = 0.0, dll = 0.0, cor_u = 0.0, cor_l = 0.0;
  };
  std::vector<IpmRow> ipm_;
  std::chrono::steady_clock::time_point solve_start_{};
  bool time_out_ = false;
  VecX rd_, dx_;
  int ipm_pairs_ = 0;
  // Dual active set (its own factorization and warm start, keyed by sparse row).
  qp::DualActiveSet as_;
  VecX y_slot_;  // duals by sparse row (unscaled), for the warm start
  bool have_duals_ = false;
  std::vector<Input> u_out_;
  std::vector<State> dx_out_;
  VecX v_, yv_;  // the solution (unscaled) and its duals
  CondensedResult result_;
};

}  // namespace pinnpc::mpc
