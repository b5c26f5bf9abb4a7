#pragma once
// QP solver implementing OSQP's operator-splitting method (Stellato et al., Math. Prog. Comp.
// 2020): ADMM on the quasi-definite KKT system with over-relaxation, Ruiz equilibration,
// per-row ρ with adaptation, infeasibility detection, polishing and warm starts.
//
//   minimize ½xᵀPx + qᵀx  subject to  l ≤ Ax ≤ u,   P ∈ Sⁿ₊ (n×n), A ∈ R^{m×n}
//
// Use: setup() once (allocates, scales, orders, factors), then per step update_q /
// update_bounds / update_P_values / update_A_values and solve(). After setup, updates and
// solve() allocate nothing, do no I/O and never throw. Updates that change values of the KKT
// matrix (P, A, a row's constraint type) defer its numeric factorization to the next solve(),
// which factors once for all of them. Algorithm and settings: docs/qp.md.
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <vector>

#include "qp/ldl.hpp"
#include "qp/settings.hpp"

namespace pinnpc::qp {

using SparseMatrix = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class Solver {
 public:
  // Sets up the problem. P (n×n) is either its upper triangle or the full symmetric matrix
  // (a full P whose lower triangle differs from its upper is reported as non_convex by
  // solve()); A is m×n; q (n), l (m), u (m), with l ≤ u and ±inf (or |b| ≥ kInfinity) for
  // absent bounds. Throws pinnpc::InputError for bad settings or inconsistent data.
  // Non-convexity (wrong KKT inertia) is not an error here: solve() returns non_convex.
  void setup(const SparseMatrix& P, const Eigen::VectorXd& q, const SparseMatrix& A,
             const Eigen::VectorXd& l, const Eigen::VectorXd& u, const Settings& settings = {});

  // Runs ADMM (from the last iterates if settings.warm_start, else from zero).
  const Result& solve();

  // Data updates, same dimensions (and for matrices the same sparsity pattern as in setup).
  UpdateStatus update_q(const Eigen::VectorXd& q);
  UpdateStatus update_bounds(const Eigen::VectorXd& l, const Eigen::VectorXd& u);
  // New values of P (same pattern as given to setup): re-equilibrates and refactors.
  UpdateStatus update_P_values(const SparseMatrix& P);
  UpdateStatus update_A_values(const SparseMatrix& A);
  UpdateStatus update_P_A_values(const SparseMatrix& P, const SparseMatrix& A);

  // Sets the starting point of the next solve(): x (n) and y (m); z = Ax.
  UpdateStatus warm_start(const Eigen::VectorXd& x, const Eigen::VectorXd& y);
  // Sets the iterates to zero (the next solve starts cold; ρ keeps its adapted value).
  void cold_start();

  // Changes the settings that do not affect the factorization (tolerances, iteration
  // limits, polishing, warm_start, adaptive ρ interval). Throws InputError if invalid.
  void update_settings(const Settings& settings);

  const Result& result() const { return result_; }
  const Settings& settings() const { return settings_; }
  int n() const { return n_; }
  int m() const { return m_; }
  double rho() const { return rho_; }
  bool is_set_up() const { return set_up_; }
  // The KKT factorization as of setup() or the last solve(): updates that change KKT values
  // only mark it stale, and solve() factors once for all of them.
  const SparseLdl& kkt_factor() const { return ldl_; }

 private:
  // Problem as given (unscaled); P as its upper triangle.
  struct Csc {
    std::vector<int> p, i;
    std::vector<double> x;
  };
  // The parts of setup(), in order (OSQP's osqp_setup: validate, store, scale, KKT, factor).
  static void validate_data(const SparseMatrix& P, const Eigen::VectorXd& q, const SparseMatrix& A,
                            const Eigen::VectorXd& l, const Eigen::VectorXd& u);           // solver.cpp
  void store_data(const SparseMatrix& P, const Eigen::VectorXd& q, const SparseMatrix& A, const Eigen::VectorXd& l,
                  const Eigen::VectorXd& u);  // solver.cpp
  void scale_data();                  // scaling.cpp: allocates the scaled copies, then rescale()
  void form_kkt();                    // kkt.cpp: the KKT pattern and its symbolic factorization
  void init_rho_and_factor();         // kkt.cpp: ρ per row, KKT values, numeric factorization
  void allocate_iterates();           // solver.cpp: ADMM iterates, polish work, the result

  // solver.cpp: the parts of solve()
  void admm_iteration();              // one ADMM iteration: x, z, y and δx, δy
  bool check_and_adapt(int iter, bool& residuals_current);  // termination check, ρ adaptation
  void store_result();                // the unscaled solution or certificate into result_

  // scaling.cpp: Ruiz equilibration
  void rescale();                     // equilibration from the unscaled data
  void unscaled_column_norms();       // the first pass's column norms
  void ruiz_pass();                   // one equilibration pass with its cost scaling
  void apply_scaling();               // the unscaled values scaled by the D, E, c in force

  // kkt.cpp: ρ and the KKT matrix
  bool set_rho_vector();              // constraint types and ρ per row; true if types changed
  void assemble_kkt_values();         // ADMM KKT values from P̂, Â, σ, ρ
  void refactor();                    // numeric factorization + inertia check
  void update_rho(double rho_new);

  // updates.cpp: new matrix values (also setup's) and the rescaling after them
  bool load_P_values(const SparseMatrix& P, UpdateStatus& st);
  bool load_A_values(const SparseMatrix& A, UpdateStatus& st);
  void after_matrix_update();

  // termination.cpp: residuals, termination, infeasibility, the ρ estimate
  void compute_residuals();           // Ax, Px, Aᵀy, residuals, objective and gap
  bool check_termination(bool approximate);
  bool is_primal_infeasible(double eps);
  bool is_dual_infeasible(double eps);
  double rho_estimate() const;

  // polish.cpp
  void polish();

  bool set_up_ = false;
  Settings settings_;
  int n_ = 0, m_ = 0;

  // unscaled data
  Csc P0_, A0_;                      // P upper triangle, A
  std::vector<int> P_in_p_, P_in_i_;  // pattern of P as given to setup
  std::vector<int> P_in_to_upper_;    // entry of the given P → entry of P0_ (or -1)
  std::vector<int> P_in_mirror_;      // given lower entry → entry of P0_ holding its mirror (or -1)
  std::vector<int> A_in_p_, A_in_i_;
  bool P_symmetric_ = true;
  Eigen::VectorXd q0_, l0_, u0_;

  // scaled data
  Csc P_, A_;
  Eigen::VectorXd q_, l_, u_;
  Eigen::VectorXd D_, Dinv_, E_, Einv_;
  double c_ = 1.0, cinv_ = 1.0;
  long matrix_updates_ = 0;          // matrix value updates since setup()
  Eigen::VectorXd D_temp_, D_temp_A_, E_temp_, P_norm_, E_norm_;  // equilibration work
  Eigen::VectorXd D_old_, E_old_;

  // ρ
  double rho_ = 0.1;
  std::vector<signed char> constr_type_;  // -1 free, 0 inequality, 1 equality
  Eigen::VectorXd rho_vec_, rho_inv_vec_;

  // KKT (upper triangle, original order: x block 0..n-1, constraint block n..n+m-1)
  std::vector<int> Kp_, Ki_;
  std::vector<double> Kx_, Kx_pol_;
  std::vector<int> K_P_entry_;      // P̂ entry → KKT entry
  std::vector<int> K_diag_;         // diagonal KKT entry of each of the n + m columns
  std::vector<int> K_A_entry_;      // Â entry → KKT entry
  SparseLdl ldl_, ldl_pol_;
  bool kkt_ok_ = true;              // last factorization had the inertia of a convex problem
  bool kkt_dirty_ = false;          // Kx_ changed since the last factorization (updates defer it to solve())
  int factorizations_ = 0;          // numeric KKT factorizations since the last solve()

  // iterates (scaled)
  Eigen::VectorXd x_, x_prev_, z_, z_prev_, y_, xz_tilde_, delta_x_, delta_y_;
  Eigen::VectorXd Ax_, Px_, Aty_, tmp_n_, tmp_m_, Adelta_x_, Pdelta_x_, Atdelta_y_;
  double prim_res_ = 0.0, dual_res_ = 0.0, prim_res_scaled_ = 0.0, dual_res_scaled_ = 0.0;
  double obj_ = 0.0, gap_ = 0.0, xPx_ = 0.0, qx_ = 0.0, sc_ = 0.0;

  // polishing
  std::vector<signed char> active_;  // -1 lower, 0 inactive, +1 upper
  Eigen::VectorXd pol_rhs_, pol_sol_, pol_res_, pol_x_, pol_y_, pol_z_;

  Result result_;
  double update_ms_ = 0.0;
};

}  // namespace pinnpc::qp
