#pragma once
// `pinnpc eval-model`: prediction errors of the PINN and its baselines on recorded
// trajectories (docs/pinn.md). For each instance, from every start sample s (stride) whose
// window is clear of pushes:
//   one step:  x̂(s + k) from x(s) over T = k / sample_rate (k = step_samples; 0.03 s at
//              100 Hz, the MPC's step), compared with the record x(s + k);
//   rollout:   R open-loop steps x̂_{j+1} = Φ(x̂_j, u_j, r_c(s + jk), T, ω(s)), u_j the forces
//              held over [s + jk, s + (j+1)k), each x̂_j compared with x(s + jk).
// Predictors: the PINN, the data-only network, and one RK4 step of the SRB model per step
// with no payload (ω = 0), the identified payload ω̂ and the true payload ω. The payload
// enters the SRB predictors as it entered the PINN's physics loss (`payload`, the model
// file's): paper — through ω = [m_p, p]; composite — as the composite rigid body of the robot
// and the identified (or true) payload mass and CoM.
// Errors per prediction: ‖p̂ − p‖ (m), ‖wrap(Θ̂ − Θ)‖ (rad), ‖v̂ − v‖ (m/s); reported as
// RMSE = sqrt(mean ‖e‖²) over predictions (rollout: over all starts and steps).
// Force response (at every one-step point): B = ∂x(T)/∂u of each predictor against B_ref of the
// SRB-RK4 with the true payload (srb_true; the rigid body the robot would be with its payload
// known), as relative Frobenius errors of B's v rows and ω rows over the stance feet's columns
// (the recorded planned stance), pooled over points: sqrt(Σ‖ΔB‖²_F / Σ‖B_ref‖²_F).
// Models with contact inputs get the recorded planned stance, residual composite models the
// instance's identified payload CoM (StepContext).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dynamics/srb_model.hpp"
#include "dynamics/srb_params.hpp"
#include "pinn/dataset.hpp"
#include "pinn/pinn_model.hpp"

namespace pinnpc::pinn {

struct EvalSettings {
  int step_samples = 3;                    // samples per prediction step, ≥ 1 (T = step_samples / sample rate)
  int rollout_steps = 10;                  // steps of the open-loop rollout, ≥ 1
  int stride = 1;                          // samples between successive starts, ≥ 1
  PairInput input = PairInput::commanded;  // which recorded forces u is (as in training)
  PairHold hold = PairHold::mean;          // how u is held over a step (as in training)
  bool exclude_pushes = true;              // skip starts whose window overlaps a push
  // Throws InputError("", "<field>", "expected …, got …").
  void validate() const;
};

inline constexpr int kNumPredictors = 5;
inline constexpr std::array<const char*, kNumPredictors> kPredictorNames = {"pinn", "nn_data_only", "srb_nominal",
                                                                            "srb_identified", "srb_true"};

// Relative Frobenius errors of B = ∂x(T)/∂u against a reference (pooled over points).
struct ForceResponseErrors {
  double v_rows = 0.0;  // rows v (3) over the stance feet's columns
  double w_rows = 0.0;  // rows ω (3) over the stance feet's columns
  double mean() const { return 0.5 * (v_rows + w_rows); }
};

// Accumulates ‖ΔB‖² and ‖B_ref‖² over the v and ω rows and the stance feet's columns.
class ForceResponseAccumulator {
 public:
  void add(const Mat12& B, const Mat12& B_ref, const std::array<bool, kNumLegs>& stance);
  ForceResponseErrors result() const;  // zeros before the first point
  std::int64_t points() const { return n_; }

 private:
  double dv_ = 0.0, rv_ = 0.0, dw_ = 0.0, rw_ = 0.0;
  std::int64_t n_ = 0;
};

struct StateErrors {
  double position_m = 0.0;       // RMSE of ‖p̂ − p‖, m
  double orientation_rad = 0.0;  // RMSE of ‖wrap(Θ̂ − Θ)‖, rad
  double velocity_mps = 0.0;     // RMSE of ‖v̂ − v‖, m/s
  double angular_velocity_radps = 0.0;  // RMSE of ‖ω̂ − ω‖ (world), rad/s
  // Mean over the 12 state components [p, Θ, v, ω] of the squared error in SI units (m, rad,
  // m/s, rad/s; Θ wrapped): a state MSE as the paper states its loss, without normalization.
  double state_mse_si = 0.0;
};

struct EvalResult {
  double T_s = 0.0;                                   // s, step length
  std::array<StateErrors, kNumPredictors> one_step;   // per predictor (kPredictorNames order)
  std::array<StateErrors, kNumPredictors> rollout;    // over all steps of all rollouts
  // RMSE at each rollout step j = 1 … R (index j − 1), per predictor.
  std::array<std::vector<StateErrors>, kNumPredictors> rollout_by_step;
  // B's errors against srb_true's at the one-step points, per predictor (srb_true: 0).
  std::array<ForceResponseErrors, kNumPredictors> force_response;
  std::int64_t one_step_count = 0;  // predictions per predictor
  std::int64_t rollout_count = 0;   // rollouts per predictor
};

// Evaluates on the listed instances (dataset indices). `srb` is the nominal SRB model of the
// SRB predictors and `payload` how the payload enters it (both the model file's). Throws
// InputError for bad settings or no usable start.
EvalResult evaluate_predictors(const DatasetReader& reader, const std::vector<std::int64_t>& instances,
                               const PinnModel& pinn, const PinnModel& data_only, const dynamics::SrbParams& srb,
                               const EvalSettings& settings, const dynamics::PayloadPhysics& payload = {});

// The trainer's model-selection metrics on a fixed set of pairs (its validation pairs; docs/pinn.md
// "Model selection"). Built once; evaluate() is called for the weights of an epoch.
//   rollout: open-loop rollouts of `rollout_steps` consecutive pairs (the next pair starts at the
//            previous one's recorded end: same instance and T, x₀ = the previous x(T); ω̂ and r̂_p
//            held from the chain's start, each step's u, r_c and stance its pair's), error
//            Σ_i ((x̂_i − x_i) / scale_i)² over the 12 components (Euler angles wrapped),
//            averaged over all steps of at most `rollout_starts` evenly spaced chains, as a ratio
//            to the same of the SRB-RK4 of `physics` with the identified payload (< 1: better
//            than the rigid body it is regularized with);
//   force:   ForceResponseErrors of B at (x₀, u, r_c, T, ω̂) of at most `force_points` evenly
//            spaced pairs against the SRB-RK4 of `physics` with the pairs' true payload
//            (w_true, r_p_true; the identified one where the truth is absent).
struct SelectionMetrics {
  double rollout_ratio = 0.0;    // rollout error / the SRB's (NaN: no chain of that length)
  ForceResponseErrors force;
};

class PairSelectionMetrics {
 public:
  // `physics`: the model file whose srb and payload are the SRB reference; `scale` (12): the
  // error scale per component (the model's data_scale). Throws InputError("pairs", …) for
  // inconsistent pairs.
  PairSelectionMetrics(const TrainingPairs& pairs, const ModelFile& physics, const std::vector<double>& scale,
                       int rollout_steps, int rollout_starts, int force_points);
  SelectionMetrics evaluate(const PinnModel& model) const;
  std::size_t chains() const { return starts_.size(); }

 private:
  double rollout_error(const PinnModel* model) const;  // nullptr: the SRB reference

  const TrainingPairs& pairs_;
  ModelFile physics_;
  std::vector<double> scale_;
  int steps_;
  std::vector<std::size_t> starts_;  // chain starts (pair indices)
  std::vector<std::size_t> force_idx_;
  std::vector<Mat12> B_ref_;          // reference B at force_idx_
  double srb_rollout_ = 0.0;
};

// The step context of pair i (stance flags, identified payload CoM; defaults where absent).
StepContext pair_context(const TrainingPairs& pairs, std::size_t i);

// How well a physics model explains training pairs: the RMS over the pairs of the error of
// the model's prediction (one RK4 step over T with the pair's u, r_c and ω̂ held) against the
// label x(T), per state block, beside the RMS change of that block over the windows (the
// error of predicting no change).
struct PairResidual {
  std::size_t pairs = 0;
  Vec4 rms_error = Vec4::Zero();   // of ‖x̂(T) − x(T)‖ per block [p m, Θ rad, v m/s, ω rad/s]
  Vec4 rms_change = Vec4::Zero();  // of ‖x(T) − x₀‖ per block, same units
};
// `payload` composite: each pair's prediction uses the composite body of `model`'s robot and
// the pair's m̂_p = w[0] at r_p (needs TrainingPairs::r_p); paper: `model` with ω̂ = w.
PairResidual pair_model_residual(const TrainingPairs& pairs, const dynamics::SrbModel& model,
                                 const dynamics::PayloadPhysics& payload = {});

}  // namespace pinnpc::pinn
