#pragma once
// The stance-force QP of the force-based controllers (acql's whole force distribution; the
// composite forces of opi-pinnpc): the foot forces that realize a desired wrench about the CoM
// within the friction pyramid.
//
// 12 variables F = [F_LF … F_RH] (N, world), 20 rows:
//   min ½ ‖A F − w‖²_S + ½ α ‖F‖² + ½ β ‖F − F_prev‖²
//   s.t. per stance foot: |f_x|, |f_y| ≤ μ f_z (pyramid, 4 rows), fz_min ≤ f_z ≤ fz_max;
//        per swing foot: every row = 0 (F = 0)
// with A = [I … I; [r_1]× … [r_4]×] (6×12; r_i the contact point minus the CoM, world) and
// w = [f_des; τ_des]. P = AᵀSA + (α + β) I changes with r_i (values only; the pattern, the
// dense upper triangle, is fixed at setup), so each solve updates P, q and the bounds and
// warm-starts from the previous solution. Allocation-free and non-throwing after setup.
#include <array>

#include "common/types.hpp"
#include "qp/solver.hpp"

namespace pinnpc::control {

// The default solver settings of the force QP: tolerances 1e-4 relative to forces of
// hundreds of N, termination checks every 5 iterations, warm start, no polishing.
qp::Settings default_stance_force_qp_settings();

struct StanceForceQpSettings {
  Vec3 force_weight = Vec3::Constant(1.0);    // S for f_x, f_y, f_z, 1/N², > 0
  Vec3 moment_weight = Vec3::Constant(20.0);  // S for τ_x, τ_y, τ_z, 1/(N·m)², > 0
  double regularization = 1e-4;               // α, 1/N², ≥ 0
  double smoothing = 0.0;                     // β, 1/N², ≥ 0 (tie to the previous forces)
  double mu = 0.6;                            // friction coefficient of the pyramid, in (0, 2]
  double fz_min = 10.0;                       // N, least normal force of a stance foot, ≥ 0
  double fz_max = 2500.0;                     // N, largest normal force, > fz_min
  qp::Settings qp = default_stance_force_qp_settings();  // solver settings (tolerances, iterations)
  // Throws InputError("stance force qp settings", "qp.<field>", "expected …, got …").
  void validate() const;
};

enum class ForceQpStatus { solved, inaccurate, failed };

class StanceForceQp {
 public:
  // Sets the QP up (allocates). Throws InputError on bad settings.
  explicit StanceForceQp(const StanceForceQpSettings& settings);
  // Solves for the stance set `stance`, lever arms r (12, m, world, contact point − CoM),
  // desired wrench w = [f (N); τ (N·m)] (world). On failed the previous solution is kept.
  ForceQpStatus solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
                      const Eigen::Matrix<double, 6, 1>& w) noexcept;
  const Input& forces() const noexcept { return F_; }  // N, world, the last usable solution
  void reset(const Input& F) noexcept;                  // sets F_prev (and the held forces)
  const qp::Solver& solver() const noexcept { return solver_; }
  const StanceForceQpSettings& settings() const noexcept { return settings_; }
  // The wrench matrix A (6×12) of the last solve.
  const Eigen::Matrix<double, 6, 12>& wrench_matrix() const noexcept { return A_; }

 private:
  StanceForceQpSettings settings_;
  qp::Solver solver_;
  qp::SparseMatrix P_, C_;
  Eigen::VectorXd q_, l_, u_;
  Eigen::Matrix<double, 6, 12> A_ = Eigen::Matrix<double, 6, 12>::Zero();
  Input F_ = Input::Zero();
};

}  // namespace pinnpc::control
