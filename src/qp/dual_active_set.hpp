#pragma once
// A dual active-set solver for small dense QPs with short constraint rows:
//
//   min ½ xᵀ H x + gᵀ x   s.t.  l ≤ C x ≤ u        (x ∈ ℝⁿ, H positive definite, C m × n)
//
// Goldfarb and Idnani's method (Math. Programming 27, 1983): each two-sided row r is two
// one-sided constraints nᵀ x ≥ b — its lower side (n = c_r, b = l_r), constraint 2 r, and its
// upper side (n = −c_r, b = −u_r), constraint 2 r + 1 (a side at ±kInfinity is absent). From the
// unconstrained minimum x = −H⁻¹ g it adds the most violated constraint at a time, keeping the
// iterate optimal for its active set (dual feasible) and dropping a constraint whose multiplier
// would turn negative. It holds J = L⁻ᵀ Q and the upper triangular R with Jᵀ N_A = [R; 0]
// (L Lᵀ = H, N_A the active normals): an addition rotates J's columns, a drop R's rows and J's
// columns (Givens), O(n²) each; one Cholesky per solve. The solution is exact to rounding: no
// tolerance but the violation's (below −(1e-10 + 1e-9 |b|) in the problem's units).
//
// Warm start: each row carries a key (its name across solves, e.g. its row in a fixed layout);
// a solve starts from the previous solve's active constraints that this problem has (matched by
// key and side), dropped to a dual-feasible start (the most negative multiplier first).
//
// Users: the MPC's condensed QP (mpc/condensed_qp.hpp, on its equilibrated problem) and the
// stance-force QP (control/stance_force_qp.hpp). setup() allocates; solve() does not allocate
// and does not throw.
#include <array>
#include <chrono>
#include <vector>

#include <Eigen/Core>

namespace pinnpc::qp {

// A row of C with at most three nonzeros (col, val: the first nnz entries) and its key,
// in [0, key_max) of setup().
struct ShortRow {
  int nnz = 0;
  std::array<int, 3> col{};
  std::array<double, 3> val{};
  int key = 0;
};

enum class ActiveSetStatus { solved, not_positive_definite, infeasible, iteration_limit, time_limit };

class DualActiveSet {
 public:
  // Allocates for n ≤ n_max variables and keys in [0, key_max).
  void setup(int n_max, int key_max);

  // Solves the QP with n variables (H: its top-left n × n block, lower triangle read; g: head(n))
  // and rows rows[0 … m), bounds l, u (head(m)). At most max_iter additions and drops after the
  // warm start; time_limit_s > 0 stops it once that many seconds have passed since `start`.
  // Anything but solved leaves no warm start for the next solve.
  ActiveSetStatus solve(int n, int m, const Eigen::MatrixXd& H, const Eigen::VectorXd& g,
                        const std::vector<ShortRow>& rows, const Eigen::VectorXd& l, const Eigen::VectorXd& u,
                        int max_iter, double time_limit_s = 0.0,
                        std::chrono::steady_clock::time_point start = {}) noexcept;

  // The last solve: x (head(n)); the row duals y_r = λ_upper,r − λ_lower,r (≥ 0 multipliers of
  // the two sides; the ADMM's sign convention: L(x, y) = f(x) + yᵀ C x) written into y.head(m).
  const Eigen::VectorXd& x() const noexcept { return x_; }
  void row_duals(int m, Eigen::VectorXd& y) const noexcept;
  // Additions and drops of the main loop (the warm start's re-additions not counted).
  int iterations() const noexcept { return iterations_; }
  // True when the solve started from ≥ 1 of the previous solve's active constraints.
  bool warm() const noexcept { return warm_; }
  int factorizations() const noexcept { return factorizations_; }
  int num_active() const noexcept { return q_; }
  // Forgets the last solve's active set (the next solve starts cold).
  void forget() noexcept { prev_count_ = 0; }

 private:
  using VecX = Eigen::VectorXd;
  double normal_dot(int con, const VecX& v) const noexcept;
  double bound(int con) const noexcept;
  bool project(int con) noexcept;    // d = Jᵀ n; true when n is independent of the active normals
  void direction(int con) noexcept;  // d = Jᵀ n, z = J₂ d₂, r = R⁻¹ d₁
  void solve_active() noexcept;      // x and the multipliers of the active set's plane
  void warm_start() noexcept;        // the last solve's active set, dual feasible
  void remember() noexcept;
  void add(int con) noexcept;
  void drop(int k) noexcept;         // k: position in the active set
  int most_violated() const noexcept;  // −1: none
  // Adds p after the partial steps (drops) it needs; false: infeasible, budget or time spent.
  bool satisfy(int p, int& steps, int max_iter, ActiveSetStatus& why) noexcept;
  bool out_of_time() const noexcept;

  // The problem of the current solve.
  int n_ = 0, m_ = 0;
  const VecX* g_ = nullptr;
  const std::vector<ShortRow>* rows_ = nullptr;
  const VecX* l_ = nullptr;
  const VecX* u_ = nullptr;
  double time_limit_s_ = 0.0;
  std::chrono::steady_clock::time_point start_{};
  // L (in K), J (n × n), R (upper triangular, q × q), the active constraints and their
  // multipliers, d = Jᵀ n, the primal step z and the multipliers' step r.
  Eigen::MatrixXd K_, J_, R_;
  VecX x_, d_, z_, r_, mult_;
  std::vector<int> act_;
  int q_ = 0;
  // The last solve's active constraints, 2 × key + side, and this solve's row of each key.
  std::vector<int> prev_, key_row_;
  int prev_count_ = 0;
  int iterations_ = 0, factorizations_ = 0;
  bool warm_ = false;
};

}  // namespace pinnpc::qp
