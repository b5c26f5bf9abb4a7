#pragma once
// Online adaptation of the MPC's prediction model (docs/pinn.md "Online adaptation"): a residual
// acceleration d = Wᵀ φ(z) on the model's [v̇; ω̇] (world frame, m/s² and rad/s²), learned while
// the robot walks by recursive least squares with exponential forgetting from the model's measured
// one-step prediction error. The offline model (the PINN, or the rigid body) is left as it is; the
// MPC adds d to every step of its horizon (mpc::HorizonData::accel_disturbance, the zero-order
// hold of mpc/mpc.hpp).
//
// Features (F random Fourier features of a Gaussian kernel with length scale ℓ in z, plus a
// constant; Rahimi & Recht 2007):
//   φ(z) = [1, √(2/F) cos(ω_i · z / ℓ + b_i)]_{i=1..F},   ω_i ~ N(0, I), b_i ~ U[0, 2π) from `seed`
//   z (16) = [v_B / 0.5 m/s (3), ω_B / 1 rad/s (3), roll / 0.1, pitch / 0.1,
//             F_z of LF, RF, LH, RH / (m g) (4), stance of LF, RF, LH, RH (0 | 1) (4)]
// with v_B, ω_B the base's velocities in the yaw frame (heading-invariant), m g the robot's and
// payload's weight. F = 0 leaves the constant alone: a disturbance observer with memory λ.
//
// One update per MPC step j (interval Δ_j from the previous one): the model's prediction x̂_j from
// the previous step's state with the forces applied over the interval (the caller computes it),
//   y = ([v_j; ω_j] − [v̂_j; ω̂_j]) / Δ_j                       (the model's residual acceleration)
//   e = clip(y − Wᵀ φ_{j−1}, ± innovation_clip)               (touchdown spikes bounded)
//   k = P φ / (λ + φᵀ P φ),  W += k eᵀ,  P = (P − k φᵀ P) / λ
// Safeguards (the closed loop must stay stable when the data are poor):
//   - no forgetting while trace(P) > trace_max (no covariance wind-up without excitation);
//   - d's linear and angular parts clamped to the norms max_linear, max_angular;
//   - the monitor: exponentially weighted mean squares (memory λ) of the model's error y and of
//     the adapted one y − d_applied; when after `warmup` updates the adapted is larger than
//     `reset_ratio` × the model's, W and P are reset (counted) — adaptation never makes the
//     prediction worse for long;
//   - d = 0 until `warmup` updates since the last reset.
// Allocation-free after construction; one update is O(F²). One object serves one thread.
#include <array>

#include "common/types.hpp"

namespace pinnpc::mpc {

struct OnlineResidualSettings {
  int features = 48;              // F random Fourier features (+ the constant), in [0, 256]
  double length_scale = 1.5;      // ℓ, in z's normalized units, > 0
  double forgetting = 0.995;      // λ per update, in [0.9, 1] (0.995 at 100 Hz: a memory of ≈ 2 s)
  double prior_variance = 1.0;    // P₀ = this × I, > 0
  double trace_max = 1e4;         // no forgetting while trace(P) exceeds it, > 0
  double innovation_clip = 20.0;  // m/s², rad/s²: each component of e clipped to ±this, > 0
  double max_linear = 3.0;        // m/s², the bound of ‖d_v‖, ≥ 0
  double max_angular = 15.0;      // rad/s², the bound of ‖d_ω‖, ≥ 0
  int warmup = 20;                // updates before d is applied and the monitor may reset, ≥ 0
  double reset_ratio = 1.5;       // the monitor's threshold on the mean squares' ratio, > 1
  unsigned seed = 1;              // the features' draw
  // Throws InputError("online residual", field, …).
  void validate() const;
};

// What the features are computed from (one instant).
struct ResidualInput {
  State x = State::Zero();                 // the state [p, Θ (roll, pitch, yaw), v_W, ω_W]
  Input F_W = Input::Zero();               // N, world: the forces on the feet (the applied ones)
  std::array<bool, kNumLegs> stance{};     // in contact (planned)
  double weight_N = 1.0;                   // N, (m_robot + m̂_p) g, > 0
};

class OnlineResidual {
 public:
  static constexpr int kInputs = 16;

  explicit OnlineResidual(const OnlineResidualSettings& settings);

  // Forgets everything learned (W = 0, P = P₀, the monitor's means): at a trot start, a payload
  // change, or by the monitor.
  void reset() noexcept;

  // One update from the model's prediction error: `before` the previous MPC step's input (its
  // features), `applied` the residual the MPC then used (residual(before) at that time), `x_meas`
  // the state now, `x_pred` the model's prediction of it from `before.x` with the forces applied
  // over the interval (without d), `interval_s` > 0 the time between the two.
  void update(const ResidualInput& before, const Vec6& applied, const State& x_meas, const State& x_pred,
              double interval_s) noexcept;

  // d(z) = Wᵀ φ(z), clamped; zero during the warm-up.
  Vec6 residual(const ResidualInput& in) const noexcept;

  int updates() const noexcept { return updates_; }    // since construction
  int resets() const noexcept { return resets_; }      // by the monitor
  // The monitor's mean squares of the model's residual and of the adapted one (m²/s⁴ and
  // rad²/s⁴ summed over the 6 components).
  double model_mean_square() const noexcept { return ms_model_; }
  double adapted_mean_square() const noexcept { return ms_adapted_; }
  const OnlineResidualSettings& settings() const noexcept { return settings_; }

 private:
  void features(const ResidualInput& in, Eigen::VectorXd& phi) const noexcept;
  Vec6 raw(const Eigen::VectorXd& phi) const noexcept;
  void clear() noexcept;

  OnlineResidualSettings settings_;
  int n_ = 1;               // features with the constant
  Eigen::MatrixXd omega_;   // (F × 16) ω_i / ℓ as rows
  Eigen::VectorXd bias_;    // (F) b_i
  Eigen::MatrixXd W_;       // (n × 6)
  Eigen::MatrixXd P_;       // (n × n), symmetric
  mutable Eigen::VectorXd phi_;  // (n) workspace of residual()
  Eigen::VectorXd phi_before_, Pphi_;  // (n) workspaces of update()
  int updates_ = 0, since_reset_ = 0, resets_ = 0;
  double ms_model_ = 0.0, ms_adapted_ = 0.0;
};

}  // namespace pinnpc::mpc
