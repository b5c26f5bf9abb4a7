#pragma once
// The PINN trainer (library pinnpc_trainer, the only code that links libtorch; this header
// does not include torch). Trains Φ (pinn/layout.hpp) on TrainingPairs with
//
//   loss = data + λ · physics                                    (docs/pinn.md)
//   data    = mean_{pairs, i} ((Δ̂_H,i(T) − Δ_H,i) / data_scale_i)²
//   physics = mean_{collocation, i} c_i ((dΔ̂_H,i/dt − f_H,i(x̂(t), u, r_c, ω̂)) / output_std_i)²
//             (c_i = 1 for the kinematic rows ṗ, Θ̇ and dynamics_weight for v̇, ω̇)
//
// with the initial condition x(0) = x₀ built into the network, collocation times
// t ~ U[0, t_max] drawn afresh each epoch, Adam then L-BFGS, mini-batches, a validation
// loss each epoch and the best-validation weights kept. Seeded and reproducible for a
// given number of threads.
#include <functional>
#include <string>
#include <vector>

#include "common/yaml_util.hpp"
#include "dynamics/srb_params.hpp"
#include "pinn/layout.hpp"
#include "pinn/model_file.hpp"
#include "pinn/training_pairs.hpp"

namespace pinnpc::pinn {

// Which weights the trainer keeps (docs/pinn.md "Model selection"): those of the epoch (or
// L-BFGS round) with the lowest
//   val_total       validation total loss data + λ physics (the paper's; the default);
//   rollout         validation rollout error relative to the SRB's (PairSelectionMetrics);
//   force_response  mean of the relative errors of B's v and ω rows against the rigid body;
//   combined        rollout + force_weight · force_response.
enum class SelectionCriterion { val_total, rollout, force_response, combined };
const char* to_string(SelectionCriterion c);
bool parse_selection_criterion(const std::string& name, SelectionCriterion& out);

struct TrainerSettings {
  int hidden_layers = 4;                     // number of hidden layers, ≥ 1 (paper: 4)
  int hidden_width = 96;                     // neurons per hidden layer, ≥ 1 (paper: 96)
  Activation activation = Activation::relu;  // hidden activation (paper: ReLU)
  ModelForm form = ModelForm::direct;        // direct (the paper's) | residual on one SRB RK4 step (layout.hpp)
  bool contact_inputs = false;               // the 4 planned stance flags as inputs (pairs need `stance`)
  bool force_inputs = true;                  // false: the network ignores the forces (residual form only):
                                             // ∂x/∂u is the SRB step's (ModelFile::force_inputs)
  SelectionCriterion selection = SelectionCriterion::val_total;  // which weights are kept
  int selection_every = 10;                  // epochs between evaluations of the rollout / force metrics
                                             // (and every L-BFGS round), ≥ 1; with those criteria
                                             // weights can be kept only then
  int selection_rollout_steps = 10;          // steps of the selection rollouts, ≥ 1
  int selection_rollout_starts = 500;        // at most this many rollout chains (evenly spaced), ≥ 1
  int selection_force_points = 500;          // at most this many points for the B error, ≥ 1
  double selection_force_weight = 1.0;       // ≥ 0: weight of the force error in `combined`
  double physics_weight = 1.0;               // λ ≥ 0; 0 trains the data-only network
  double dynamics_weight = 1.0;              // in [0, 1]: weight of the physics rows v̇, ω̇ (SRB dynamics)
                                             // against ṗ = v, Θ̇ = E⁻¹ω (exact kinematics); 1: the paper's MSE
  double collocation_fraction = 0.25;        // physics points per data pair of a batch, in (0, 1]
  double t_max = 0.0;                        // s, collocation range [0, t_max]; 0: the largest T of the pairs
  double collocation_jitter = 0.0;           // ≥ 0: collocation inputs are the batch's pairs' plus Gaussian
                                             // noise of this many input σ per feature (0: the pairs' own)
  // ≥ 0: Gaussian noise of this many input σ on the collocation points' foot forces only
  // (added to collocation_jitter's): physics points off the recorded forces, where the data
  // (closed-loop: forces follow the state) says nothing about the response to the forces.
  double collocation_jitter_forces = 0.0;
  int adam_epochs = 5000;                    // Adam epochs (passes over the training pairs), ≥ 0
  double adam_lr = 1e-3;                     // Adam learning rate at the first epoch (paper: 1e-3)
  double adam_lr_final = 1e-3;               // learning rate at the last epoch (geometric decay), > 0
  int batch_size = 4096;                     // data pairs per mini-batch, ≥ 1
  int lbfgs_iterations = 200;                // L-BFGS iterations after Adam (full batch), ≥ 0
  int lbfgs_round = 20;                      // L-BFGS iterations per history row / validation, ≥ 1
  int lbfgs_history = 50;                    // L-BFGS memory (pairs of vectors), ≥ 1
  int lbfgs_max_pairs = 0;                   // pairs in the L-BFGS objective (0: all training pairs)
  int seed = 1;                              // seeds weights, shuffling and collocation points
  int threads = 2;                           // torch intra-op threads, in [1, 2] on the shared machine
  int log_every = 100;                       // progress callback period in epochs, ≥ 1
  // How the physics loss treats the payload (set from the config's physics section by
  // train_run; paper: the paper's SRB, composite: robot + payload as one rigid body, which
  // needs TrainingPairs::r_p).
  dynamics::PayloadPhysics payload;

  // Throws InputError(source, "<key>", "expected …, got …") for the first bad field.
  void validate(const std::string& source = "TrainerSettings") const;
};

// Reads the keys `network`, `loss`, `adam`, `lbfgs`, `seed`, `threads`, `log_every` of a
// trainer config (configs/pinn/*.yaml; missing keys keep the defaults above), validates,
// and rejects unknown keys inside those sections. The caller finishes the root node.
TrainerSettings read_trainer_settings(const ConfigNode& root);
// The settings as YAML (stored in the model file).
std::string to_yaml(const TrainerSettings& s);

// One row of the loss history (Adam epoch or L-BFGS round), normalized losses.
struct HistoryRow {
  int epoch = 0;        // row index (Adam epochs first, then L-BFGS rounds)
  int phase = 0;        // 0: Adam, 1: L-BFGS
  double lr = 0.0;      // Adam learning rate (0 for L-BFGS)
  double train_data = 0.0, train_physics = 0.0, train_total = 0.0;
  double val_data = 0.0, val_physics = 0.0, val_total = 0.0;
  double seconds = 0.0;  // since the start of training
  // Selection metrics of the validation pairs (NaN when not computed this row): rollout error
  // relative to the SRB's, mean relative error of B's v and ω rows (PairSelectionMetrics).
  double val_rollout = 0.0, val_force = 0.0;
};
// Column names of TrainingRecord::history, in the order of HistoryRow.
std::vector<std::string> history_columns();

using ProgressFn = std::function<void(const HistoryRow&)>;

// Trains on `train`, validates on `val` (both non-empty; T in (0, ∞); `stance` required with
// contact inputs, `r_p` with the composite payload). Returns the model
// with the best-validation weights, the normalization, ranges, `srb`, and the training
// record (history, losses, time). Throws InputError("pairs", …) for empty or non-finite
// pairs. `progress` is called every log_every epochs and at the end of each phase.
ModelFile train_pinn(const TrainingPairs& train, const TrainingPairs& val, const dynamics::SrbParams& srb,
                     const TrainerSettings& settings, const std::string& data_source,
                     const ProgressFn& progress = {});

}  // namespace pinnpc::pinn
