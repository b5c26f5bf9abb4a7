#pragma once
// The L1 adaptive augmentation of l1-mpc (docs/l1-mpc.md): a state predictor, the
// piecewise-constant adaptation law and the low-pass filter C(s), on the six velocity states
// z = [v (3) m/s, ω (3) rad/s] (world) of the base, whose derivatives a lumped uncertainty
// σ = [σ_v m/s², σ_ω rad/s²] (a 6-vector of acceleration disturbances: an unknown payload's
// weight and torque, unmodelled inertia, the legs' dynamics) enters matched:
//
//   plant (sampled, zero-order hold)  z_{j+1} = z_j + T (a_nom,j + σ_j)
//   state predictor                   dẑ/dt = A_s (ẑ − z) + a_nom + σ̂,  A_s = −diag(a) Hurwitz,
//                                     sampled with its nominal part as the plant's (T a_nom) and
//                                     its error part exact (dz̃/dt = A_s z̃ + σ̂, σ̂ held):
//                                     ẑ_{j+1} = z_j + T a_nom,j + e^{A_s T} z̃_j + Φ(T) σ̂_j
//   adaptation (piecewise constant)   σ̂_j = −Φ(T)⁻¹ e^{A_s T} z̃_j,  z̃_j = ẑ_j − z_j,
//                                     Φ(T) = A_s⁻¹ (e^{A_s T} − I)
//   control correction                u_ad = −C(s) σ̂,  C(s) = ω_c / (s + ω_c) per axis
//                                     (zero-order-hold discretization), sigma_filtered() = C(s) σ̂
//
// a_nom,j is the nominal model's acceleration under the input applied over sample j (for
// l1-mpc the MPC's own convex SRB model and the held MPC forces). The law makes the prediction
// error deadbeat: z̃_{j+1} = −T σ_j, so that σ̂_{j+1} = κ σ_j exactly, κ = a T / (e^{a T} − 1)
// = 1 − a T / 2 + O((aT)²) per axis, for any σ sequence (derivation in docs/l1-mpc.md); the
// poles a only scale the estimate, ω_c sets the bandwidth of the compensation.
//
// Use per sample j: update(z_j) (the law and the filter), then the controller applies its
// input (u_ad = −sigma_filtered()), then propagate(a_nom,j). Fixed-size, allocation-free and
// non-throwing after construction.
#include "common/types.hpp"

namespace pinnpc::control {

struct L1AdaptationSettings {
  double sample_time = 0.001;  // T, s, > 0: the period of update()/propagate() (the control tick)
  // a (6) 1/s, each > 0: the poles of the state predictor, A_s = −diag(a), axes [v (3), ω (3)].
  Vec6 predictor_poles = Vec6::Constant(10.0);
  // ω_c (6) rad/s, each > 0: the cut-off frequencies of the low-pass filter C(s), axes as above.
  // Horizontal axes low: l1-mpc's horizontal loop loses phase margin when their correction acts
  // near its crossover (docs/l1-mpc.md "The cut-offs").
  Vec6 cutoff = (Vec6() << 2.0, 2.0, 20.0, 20.0, 20.0, 20.0).finished();

  // Throws InputError("l1 adaptation settings", field, "expected …, got …") for the first bad
  // field (vector fields as "cutoff[i]").
  void validate() const;
};

class L1Adaptation {
 public:
  // Validates the settings (throws InputError) and precomputes the per-axis coefficients.
  explicit L1Adaptation(const L1AdaptationSettings& settings = {});

  const L1AdaptationSettings& settings() const noexcept { return settings_; }
  // Starts at the measured z (6): ẑ = z, σ̂ = 0, and the filter's output sigma0 (6).
  void reset(const Vec6& z, const Vec6& sigma0 = Vec6::Zero()) noexcept;
  // The adaptation law and the filter at a sample with the measured z (6) [v m/s, ω rad/s].
  // A non-finite z is skipped (σ̂ and the filter held); the predictor then restarts at the next
  // finite sample (ẑ = z, σ̂ = 0 there, the filter's state kept).
  void update(const Vec6& z) noexcept;
  // The state predictor to the next sample: a_nom (6) [v̇ m/s², ω̇ rad/s²] the nominal model's
  // acceleration under the input applied until then. A non-finite a_nom restarts the predictor.
  void propagate(const Vec6& a_nom) noexcept;

  // σ̂ (6) [m/s², rad/s²]: the latest estimate of the lumped acceleration disturbance.
  const Vec6& sigma_hat() const noexcept { return sigma_hat_; }
  // C(s) σ̂ (6) [m/s², rad/s²]: the filtered estimate the controller compensates (u_ad = −it).
  const Vec6& sigma_filtered() const noexcept { return sigma_f_; }
  // z̃ = ẑ − z (6) at the last update() [m/s, rad/s].
  const Vec6& prediction_error() const noexcept { return z_err_; }
  // The per-axis scale κ of the estimate (header comment): σ̂_{j+1} = κ σ_j.
  const Vec6& estimate_scale() const noexcept { return kappa_; }

 private:
  L1AdaptationSettings settings_;
  Vec6 e_{}, phi_{}, law_{}, beta_{}, kappa_{};  // e^{−aT}, Φ = (1 − e^{−aT})/a, −e/Φ, 1 − e^{−ω_c T}, κ
  Vec6 z_ = Vec6::Zero();        // z_j of the last update
  Vec6 z_hat_ = Vec6::Zero();    // ẑ: the prediction of the next sample (after propagate)
  Vec6 z_err_ = Vec6::Zero();    // z̃_j
  Vec6 sigma_hat_ = Vec6::Zero();
  Vec6 sigma_f_ = Vec6::Zero();
  bool predicted_ = false;       // ẑ holds a prediction of the coming sample
  bool sampled_ = false;         // update() took a finite sample since the last propagate()
};

}  // namespace pinnpc::control
