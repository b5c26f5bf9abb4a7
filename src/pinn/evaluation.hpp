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
#include <array>
#include <cstdint>
#include <string>
#include <vector>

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

struct StateErrors {
  double position_m = 0.0;       // RMSE of ‖p̂ − p‖, m
  double orientation_rad = 0.0;  // RMSE of ‖wrap(Θ̂ − Θ)‖, rad
  double velocity_mps = 0.0;     // RMSE of ‖v̂ − v‖, m/s
};

struct EvalResult {
  double T_s = 0.0;                                   // s, step length
  std::array<StateErrors, kNumPredictors> one_step;   // per predictor (kPredictorNames order)
  std::array<StateErrors, kNumPredictors> rollout;    // over all steps of all rollouts
  // RMSE at each rollout step j = 1 … R (index j − 1), per predictor.
  std::array<std::vector<StateErrors>, kNumPredictors> rollout_by_step;
  std::int64_t one_step_count = 0;  // predictions per predictor
  std::int64_t rollout_count = 0;   // rollouts per predictor
};

// Evaluates on the listed instances (dataset indices). `srb` is the nominal SRB model of the
// SRB predictors and `payload` how the payload enters it (both the model file's). Throws
// InputError for bad settings or no usable start.
EvalResult evaluate_predictors(const DatasetReader& reader, const std::vector<std::int64_t>& instances,
                               const PinnModel& pinn, const PinnModel& data_only, const dynamics::SrbParams& srb,
                               const EvalSettings& settings, const dynamics::PayloadPhysics& payload = {});

}  // namespace pinnpc::pinn
