#include <cmath>
#include <limits>

#include "pinn/pinn_model.hpp"
#include "pinn/trainer_internal.hpp"

namespace pinnpc::pinn::training {

std::vector<torch::Tensor> clone_params(const ti::PinnNet& net) {
  std::vector<torch::Tensor> out;
  for (const auto& p : net->parameters()) out.push_back(p.detach().clone());
  return out;
}

void restore_params(ti::PinnNet& net, const std::vector<torch::Tensor>& saved) {
  torch::NoGradGuard ng;
  auto params = net->parameters();
  for (std::size_t i = 0; i < params.size(); ++i) params[i].copy_(saved[i]);
}

// Completes `row` with the validation losses (and, with select_now, the selection metrics),
// keeps the weights if they score best, reports it (force_report or every log_every rows).
void Selector::record(HistoryRow row, bool force_report, bool select_now) {
  const TrainerSettings& settings = in_.settings;
  const double lambda = in_.lambda;
  const EvalLosses v =
      evaluate(net_, in_.physics, va_.phi, va_.delta, va_.phi_c, va_.bodies_c, in_.sc, va_.srb_delta, va_.srb_c);
  row.epoch = static_cast<int>(history_.size());
  row.val_data = v.data;
  row.val_physics = v.physics;
  row.val_total = v.data + lambda * v.physics;
  row.train_total = row.train_data + lambda * row.train_physics;
  row.val_rollout = row.val_force = std::numeric_limits<double>::quiet_NaN();
  double score = row.val_total;
  if (select_now) {
    ModelFile current = model_;
    current.layers = net_->export_layers();
    const SelectionMetrics m = selection_->evaluate(PinnModel(std::move(current), "trainer"));
    row.val_rollout = m.rollout_ratio;
    row.val_force = m.force.mean();
  }
  if (settings.selection != SelectionCriterion::val_total) {
    switch (settings.selection) {
      case SelectionCriterion::rollout: score = row.val_rollout; break;
      case SelectionCriterion::force_response: score = row.val_force; break;
      case SelectionCriterion::combined: score = row.val_rollout + settings.selection_force_weight * row.val_force; break;
      case SelectionCriterion::val_total: break;
    }
    if (!std::isfinite(score)) score = std::numeric_limits<double>::infinity();  // not evaluated this row
  }
  row.seconds = elapsed_();
  if (score < best_val_ || (history_.empty() && best_val_ == std::numeric_limits<double>::infinity())) {
    best_val_ = score;
    best_ = clone_params(net_);
    best_row_ = row.epoch;
    best_losses_ = {row.train_data, row.train_physics, row.train_total, row.val_data, row.val_physics, row.val_total};
  }
  history_.push_back(row);
  if (progress_ && (force_report || row.epoch % settings.log_every == 0)) progress_(row);
}

}  // namespace pinnpc::pinn::training
