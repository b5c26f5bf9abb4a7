#pragma once
// The stance-force QP of the force-based controllers (acql's whole force distribution; the
// composite forces of opi-pinnpc): the foot forces that realize a desired wrench about the CoM
// within the friction pyramid.
//
// 12 variables F = [F_LF … F_RH] (N, world), 32 rows (20 without effort limits):
//   min ½ ‖A F − w‖²_S + ½ α ‖F‖² + ½ β ‖F − F_prev‖²
//   s.t. per stance foot: |f_x|, |f_y| ≤ μ f_z (pyramid, 4 rows), fz_min ≤ f_z ≤ fz_max;
//        per swing foot: every row = 0 (F = 0)
//        per foot (settings.effort_limits): |M_leg F_leg + τ0|_j ≤ (1 − ε) τ_max,j, j = HAA,
//        HFE, KFE, with the maps of efforts() (the motors' limits at the current configuration,
//        mpc/effort_limits.hpp; free while τ_max is infinite)
// Rows: force_row(leg) + r, r = 0..4: f_x − μ f_z ≤ 0, f_x + μ f_z ≥ 0, f_y − μ f_z ≤ 0,
// f_y + μ f_z ≥ 0, f_z ∈ [fz_min, fz_max] (swing: all = 0); effort_row(leg) + j, j = 0..2:
// (M_leg F_leg)_j ∈ [−(1 − ε) τ_max,j − τ0_j, (1 − ε) τ_max,j − τ0_j] (swing: without τ0), each
// row divided by its τ_max,j (in units of the motor's limit, as the MPC's rows).
// with A = [I … I; [r_1]× … [r_4]×] (6×12; r_i the contact point minus the CoM, world) and
// w = [f_des; τ_des]. P = AᵀSA + (α + β) I changes with r_i (values only; the pattern, the
// dense upper triangle, is fixed at setup), so each solve updates P, q and the bounds and
// warm-starts from the previous solution; the effort rows' values (M_leg) are written in place
// from efforts() at each solve.
//
// Solve (session 25): the dual active set of qp/dual_active_set.hpp on the stance feet's
// variables (3 per stance foot; the swing feet's forces are 0), exact to rounding and
// warm-started from the last solve's active rows (by their row in the layout above); where it
// fails (not positive definite, infeasible — effort rows no f_z ≥ fz_min can meet — or its
// limit) or with active_set_iterations = 0, the sparse OSQP-algorithm solver on all 12 variables
// as before, warm-started from its previous solution, to the tolerances of `qp`.
// Allocation-free and non-throwing after setup.
#include <array>
#include <vector>

#include "common/types.hpp"
#include "mpc/effort_limits.hpp"
#include "qp/dual_active_set.hpp"
#include "qp/solver.hpp"

namespace pinnpc::control {

// The default solver settings of the force QP: tolerances 1e-4 relative to forces of
// hundreds of N, termination checks every 5 iterations, warm start, no polishing.
qp::Settings default_stance_force_qp_settings();

struct StanceForceQpSettings {
  Vec3 force_weight = Vec3::Constant(1.0);    // S for f_x, f_y, f_z, 1/N², > 0
  Vec3 moment_weight = Vec3::Constant(20.0);  // S for τ_x, τ_y, τ_z, 1/(N·m)², > 0
  double regularization = 1e-4;               // α, 1/N², ≥ 0 (with β = 0 too, H = AᵀSA + 1e-9 I is
                                              // near singular: the active set may fail, the ADMM then runs)
  double smoothing = 0.0;                     // β, 1/N², ≥ 0 (tie to the previous forces)
  double mu = 0.6;                            // friction coefficient of the pyramid, in (0, 2]
  double fz_min = 10.0;                       // N, least normal force of a stance foot, ≥ 0
  double fz_max = 2500.0;                     // N, largest normal force, > fz_min
  bool effort_limits = true;                  // add the motors' effort rows (pattern fixed at setup)
  double effort_margin = 0.05;                // share of each motor's limit the effort rows keep free, in [0, 1)
  int active_set_iterations = 200;            // the active set's additions and drops; 0: ADMM only
  qp::Settings qp = default_stance_force_qp_settings();  // the ADMM fallback's settings (tolerances, iterations)
  // Throws InputError("stance force qp settings", "qp.<field>", "expected …, got …").
  void validate() const;
};

enum class ForceQpStatus { solved, inaccurate, failed };

class StanceForceQp;
// The telemetry's force_qp_path of a solve that returned `st` (control/controller.hpp).
int force_qp_path(ForceQpStatus st, const StanceForceQp& qp) noexcept;

class StanceForceQp {
 public:
  // Sets the QP up (allocates). Throws InputError on bad settings.
  explicit StanceForceQp(const StanceForceQpSettings& settings);
  // The effort maps and motor limits the next solve() bounds the forces by (default: no limit).
  mpc::LegEffortLimits& efforts() noexcept { return efforts_; }
  const mpc::LegEffortLimits& efforts() const noexcept { return efforts_; }
  // Solves for the stance set `stance`, lever arms r (12, m, world, contact point − CoM),
  // desired wrench w = [f (N); τ (N·m)] (world), within the rows above. On failed the previous
  // solution is kept.
  ForceQpStatus solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
                      const Eigen::Matrix<double, 6, 1>& w) noexcept;
  const Input& forces() const noexcept { return F_; }  // N, world, the last usable solution
  void reset(const Input& F) noexcept;                  // sets F_prev (and the held forces)
  const qp::Solver& solver() const noexcept { return solver_; }  // the ADMM fallback
  // The row duals of the last usable solve (num_constraints(), the ADMM's sign: y > 0 at an
  // upper bound, y < 0 at a lower one; 0 on swing feet's rows when the active set solved).
  const Eigen::VectorXd& duals() const noexcept { return y_; }
  bool solved_by_active_set() const noexcept { return by_active_set_; }  // the last usable solve
  int active_set_fallbacks() const noexcept { return fallbacks_; }      // solves the ADMM took over
  const StanceForceQpSettings& settings() const noexcept { return settings_; }
  // Layout: the first of the five force rows and of the three effort rows of `leg`.
  static constexpr int force_row(int leg) { return 5 * leg; }
  static constexpr int effort_row(int leg) { return 5 * kNumLegs + 3 * leg; }
  int num_constraints() const noexcept { return static_cast<int>(l_.size()); }
  // The constraint matrix and bounds of the last solve.
  const qp::SparseMatrix& constraints() const noexcept { return C_; }
  const Eigen::VectorXd& lower() const noexcept { return l_; }
  const Eigen::VectorXd& upper() const noexcept { return u_; }
  // The wrench matrix A (6×12) of the last solve.
  const Eigen::Matrix<double, 6, 12>& wrench_matrix() const noexcept { return A_; }

 private:
  StanceForceQpSettings settings_;
  qp::Solver solver_;
  qp::SparseMatrix P_, C_;
  Eigen::VectorXd q_, l_, u_;
  Eigen::Matrix<double, 6, 12> A_ = Eigen::Matrix<double, 6, 12>::Zero();
  Input F_ = Input::Zero();
  void write_effort_rows(const std::array<bool, kNumLegs>& stance) noexcept;  // M values and bounds
  // The active-set path: the stance feet's QP from Pd_, q_ and the rows; true when solved.
  bool solve_active_set(const std::array<bool, kNumLegs>& stance) noexcept;
  bool solve_admm(const std::array<bool, kNumLegs>& stance) noexcept;
  Mat12 Pd_ = Mat12::Zero();  // P (full, symmetric) of the current solve
  qp::DualActiveSet as_;
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_, ls_, us_, ys_, y_, x_warm_;
  std::vector<qp::ShortRow> rows_;
  std::array<int, kNumLegs> col_{};  // first variable of a stance foot in the active-set QP, −1 in swing
  bool by_active_set_ = false;
  int fallbacks_ = 0;
  mpc::LegEffortLimits efforts_;
  std::array<int, 9 * kNumLegs> effort_value_{};  // value index in C_ of M_leg(j, a)
};

}  // namespace pinnpc::control
