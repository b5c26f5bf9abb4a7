#pragma once
// Internal to pinnpc_trainer: the parts of train_pinn (trainer.hpp) shared by its phases. It
// includes torch: only the trainer's own .cpp files include it.
//
//   trainer_settings.cpp   TrainerSettings: validation, the config reader, YAML (no torch)
//   trainer.cpp            train_pinn: pairs to tensors, normalization, the phases, the record
//   trainer_losses.cpp     the data and physics losses, collocation points, the SRB term
//   trainer_adam.cpp       the Adam phase
//   trainer_lbfgs.cpp      the L-BFGS phase
//   trainer_selection.cpp  Selector: validation losses, selection metrics, the best weights
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "pinn/evaluation.hpp"
#include "pinn/torch_pinn.hpp"
#include "pinn/trainer.hpp"

namespace pinnpc::pinn::training {

using torch::indexing::Slice;
namespace ti = torch_impl;

// ---- losses (trainer_losses.cpp) ----------------------------------------------------

struct Scales {
  torch::Tensor data_scale, output_std;  // (12) float
  torch::Tensor row_weight;              // (12) weights of the physics rows: 1 for ṗ, Θ̇; dynamics_weight for v̇, ω̇
};

// The physics model of the loss: the robot's SRB and how the payload enters it.
struct Physics {
  const dynamics::SrbParams& srb;
  const dynamics::PayloadPhysics& payload;
};

// The physics points' bodies: composite rows (composite payload model) or none (paper).
struct PointBodies {
  bool composite = false;
  ti::BodyRows body;
};

// The residual form's SRB term at points φ: Δ_H^SRB(t) and dΔ_H^SRB/dt (srb_term).
struct SrbTerm {
  torch::Tensor delta, ddelta;  // B × 12 each; undefined: direct form
};

struct EvalLosses {
  double data = 0.0, physics = 0.0;
};

// Σ of squared normalized residuals (sums, not means, so that chunks add up). srb_delta: the
// SRB term Δ_H^SRB(T) of the residual form (undefined: direct form).
torch::Tensor data_sq_sum(ti::PinnNet& net, const torch::Tensor& phi, const torch::Tensor& delta, const Scales& sc,
                          const torch::Tensor& srb_delta);
// Σ of the squared normalized physics residuals at collocation points φ_c, rows weighted.
torch::Tensor physics_sq_sum(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi_c, const PointBodies& bodies,
                             const Scales& sc, const SrbTerm& srb = {});
// The bodies of collocation points φ_c whose payload CoMs are r_p_c.
PointBodies bodies_of(const Physics& ph, const torch::Tensor& phi_c, const torch::Tensor& r_p_c);
// The rows idx of b.
PointBodies select(const PointBodies& b, const torch::Tensor& idx);
// The residual form's SRB term at points φ (float) whose payload CoMs are r_p: Δ_H^SRB(t) and,
// with with_dt, dΔ_H^SRB/dt, computed in double without gradients, in φ's dtype.
SrbTerm srb_term(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool with_dt);
// The SRB term of a whole set, in chunks (residual form; undefined otherwise).
torch::Tensor srb_deltas(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool residual);
// Features with the t column replaced by collocation times.
torch::Tensor with_times(const torch::Tensor& phi, const torch::Tensor& t);
// Collocation inputs: the pairs' features, optionally jittered by Gaussian noise of
// `jitter_sd` (37, zero for t) per feature, with times drawn from U[0, t_max].
torch::Tensor collocation(const torch::Tensor& phi, const torch::Tensor& jitter_sd, double t_max);
// Rows of a tensor that may be undefined (then undefined).
torch::Tensor rows_of(const torch::Tensor& t, const Slice& s);
torch::Tensor rows_of(const torch::Tensor& t, const torch::Tensor& idx);
SrbTerm rows_of(const SrbTerm& t, const Slice& s);
// Mean losses over a whole set, in chunks, without gradients. srb_delta / srb_c: the SRB
// terms of the data and collocation points (residual form; undefined otherwise).
EvalLosses evaluate(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi, const torch::Tensor& delta,
                    const torch::Tensor& phi_c, const PointBodies& bodies_c, const Scales& sc,
                    const torch::Tensor& srb_delta, const SrbTerm& srb_c);

// ---- the phases ---------------------------------------------------------------------

// What both optimizers train on: the training split (float), its bodies, the loss scales.
struct TrainInputs {
  const Physics& physics;
  const TrainerSettings& settings;
  bool residual = false;
  double lambda = 0.0, t_max = 0.0;
  std::int64_t n = 0;
  torch::Tensor phi, delta, srb_delta, r_p, jitter_sd;
  PointBodies bodies;
  Scales sc;
};

// The physics points of a set of training pairs (trainer_losses.cpp): collocation inputs from
// the first collocation_fraction of the pairs `idx` (phi_rows: their features), their bodies
// and, in the residual form, their SRB term.
struct CollocationPoints {
  std::int64_t n = 0;
  torch::Tensor phi;
  PointBodies bodies;
  SrbTerm srb;
};
CollocationPoints collocation_points(const TrainInputs& in, const torch::Tensor& phi_rows, const torch::Tensor& idx);

// A copy of the network's parameters, and their restoration.
std::vector<torch::Tensor> clone_params(const ti::PinnNet& net);
void restore_params(ti::PinnNet& net, const std::vector<torch::Tensor>& saved);

// The validation side (trainer_selection.cpp): losses on the validation pairs (and fixed
// collocation points), the selection metrics, the kept (best) weights and the history rows.
class Selector {
 public:
  struct Validation {
    torch::Tensor phi, delta, phi_c, srb_delta;
    PointBodies bodies_c;
    SrbTerm srb_c;
  };

  Selector(ti::PinnNet& net, const TrainInputs& in, Validation va, const ModelFile& model,
           std::optional<PairSelectionMetrics>& selection, const ProgressFn& progress, std::function<double()> elapsed)
      : net_(net), in_(in), va_(std::move(va)), model_(model), selection_(selection), progress_(progress),
        elapsed_(std::move(elapsed)), best_(clone_params(net)) {}

  // Completes `row` with the validation losses (and, with select_now, the selection metrics),
  // keeps the weights if they score best, reports it (force_report or every log_every rows).
  void record(HistoryRow row, bool force_report, bool select_now);

  const std::vector<torch::Tensor>& best() const { return best_; }
  int best_row() const { return best_row_; }
  const Losses& best_losses() const { return best_losses_; }
  const std::vector<HistoryRow>& history() const { return history_; }

 private:
  ti::PinnNet& net_;
  const TrainInputs& in_;
  const Validation va_;
  const ModelFile& model_;
  std::optional<PairSelectionMetrics>& selection_;
  const ProgressFn& progress_;
  std::function<double()> elapsed_;
  std::vector<HistoryRow> history_;
  std::vector<torch::Tensor> best_;
  double best_val_ = std::numeric_limits<double>::infinity();
  int best_row_ = 0;
  Losses best_losses_;
};

// Adam over shuffled mini-batches, the learning rate decaying geometrically to adam_lr_final;
// one history row per epoch (trainer_adam.cpp).
void adam_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector);
// L-BFGS, full batch on a fixed set of collocation points, from the best Adam weights, in
// rounds of lbfgs_round iterations (one history row each). Returns the iterations done
// (trainer_lbfgs.cpp).
std::int64_t lbfgs_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector);

}  // namespace pinnpc::pinn::training
