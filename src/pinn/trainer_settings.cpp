#include "pinn/trainer.hpp"

#include <cmath>
#include <sstream>

#include "common/error.hpp"

namespace pinnpc::pinn {

void TrainerSettings::validate(const std::string& source) const {
  const SettingCheck require{source, "", 9};
  require(hidden_layers >= 1 && hidden_layers <= 16, "network.hidden_layers", "an integer in [1, 16]", hidden_layers);
  require(hidden_width >= 1 && hidden_width <= 4096, "network.hidden_width", "an integer in [1, 4096]", hidden_width);
  require(std::isfinite(physics_weight) && physics_weight >= 0.0, "loss.physics_weight", "a number >= 0",
          physics_weight);
  require(collocation_fraction > 0.0 && collocation_fraction <= 1.0, "loss.collocation_fraction",
          "a number in (0, 1]", collocation_fraction);
  require(std::isfinite(t_max) && t_max >= 0.0, "loss.t_max", "a time >= 0 s (0: from the pairs)", t_max);
  require(dynamics_weight >= 0.0 && dynamics_weight <= 1.0, "loss.dynamics_weight", "a number in [0, 1]",
          dynamics_weight);
  require(std::isfinite(collocation_jitter) && collocation_jitter >= 0.0, "loss.collocation_jitter",
          "a number >= 0", collocation_jitter);
  require(std::isfinite(collocation_jitter_forces) && collocation_jitter_forces >= 0.0,
          "loss.collocation_jitter_forces", "a number >= 0", collocation_jitter_forces);
  require(adam_epochs >= 0, "adam.epochs", "an integer >= 0", adam_epochs);
  require(std::isfinite(adam_lr) && adam_lr > 0.0, "adam.lr", "a number > 0", adam_lr);
  require(std::isfinite(adam_lr_final) && adam_lr_final > 0.0, "adam.lr_final", "a number > 0", adam_lr_final);
  require(batch_size >= 1, "adam.batch_size", "an integer >= 1", batch_size);
  require(lbfgs_iterations >= 0, "lbfgs.iterations", "an integer >= 0", lbfgs_iterations);
  require(lbfgs_round >= 1, "lbfgs.round", "an integer >= 1", lbfgs_round);
  require(lbfgs_history >= 1, "lbfgs.history", "an integer >= 1", lbfgs_history);
  require(lbfgs_max_pairs >= 0, "lbfgs.max_pairs", "an integer >= 0 (0: all)", lbfgs_max_pairs);
  require(adam_epochs + lbfgs_iterations > 0, "adam.epochs", "Adam epochs or L-BFGS iterations > 0",
          adam_epochs);
  require(threads >= 1 && threads <= 2, "threads", "1 or 2 (the machine is shared)", threads);
  require(log_every >= 1, "log_every", "an integer >= 1", log_every);
  if (!force_inputs && form != ModelForm::residual)
    throw InputError(source, "network.inputs.forces", "expected true with the direct form (the network is then the "
                                                      "whole force response), got false");
  require(selection_every >= 1, "selection.every", "an integer >= 1", selection_every);
  require(selection_rollout_steps >= 1 && selection_rollout_steps <= 1000, "selection.rollout_steps",
          "an integer in [1, 1000]", selection_rollout_steps);
  require(selection_rollout_starts >= 1, "selection.rollout_starts", "an integer >= 1", selection_rollout_starts);
  require(selection_force_points >= 1, "selection.force_points", "an integer >= 1", selection_force_points);
  require(std::isfinite(selection_force_weight) && selection_force_weight >= 0.0, "selection.force_weight",
          "a number >= 0", selection_force_weight);
}

const char* to_string(SelectionCriterion c) {
  switch (c) {
    case SelectionCriterion::val_total: return "val_total";
    case SelectionCriterion::rollout: return "rollout";
    case SelectionCriterion::force_response: return "force_response";
    case SelectionCriterion::combined: return "combined";
  }
  return "val_total";
}

bool parse_selection_criterion(const std::string& name, SelectionCriterion& out) {
  for (SelectionCriterion c : {SelectionCriterion::val_total, SelectionCriterion::rollout,
                               SelectionCriterion::force_response, SelectionCriterion::combined}) {
    if (name == to_string(c)) {
      out = c;
      return true;
    }
  }
  return false;
}

TrainerSettings read_trainer_settings(const ConfigNode& root) {
  TrainerSettings s;
  if (auto n = root.child_opt("network")) {
    s.hidden_layers = n->get_int("hidden_layers", s.hidden_layers);
    s.hidden_width = n->get_int("hidden_width", s.hidden_width);
    const std::string act = n->get_string("activation", activation_name(s.activation));
    if (!parse_activation(act, s.activation)) n->fail("activation", "expected relu, tanh or silu, got '" + act + "'");
    const std::string form = n->get_string("form", model_form_name(s.form));
    if (!parse_model_form(form, s.form)) n->fail("form", "expected direct or residual, got '" + form + "'");
    if (auto in = n->child_opt("inputs")) {
      s.contact_inputs = in->get_bool("contact", s.contact_inputs);
      s.force_inputs = in->get_bool("forces", s.force_inputs);
      in->finish();
    }
    n->finish();
  }
  if (auto n = root.child_opt("selection")) {
    const std::string c = n->get_string("criterion", to_string(s.selection));
    if (!parse_selection_criterion(c, s.selection))
      n->fail("criterion", "expected val_total, rollout, force_response or combined, got '" + c + "'");
    s.selection_every = n->get_int("every", s.selection_every);
    s.selection_rollout_steps = n->get_int("rollout_steps", s.selection_rollout_steps);
    s.selection_rollout_starts = n->get_int("rollout_starts", s.selection_rollout_starts);
    s.selection_force_points = n->get_int("force_points", s.selection_force_points);
    s.selection_force_weight = n->get_double("force_weight", s.selection_force_weight);
    n->finish();
  }
  if (auto n = root.child_opt("loss")) {
    s.physics_weight = n->get_double("physics_weight", s.physics_weight);
    s.dynamics_weight = n->get_double("dynamics_weight", s.dynamics_weight);
    s.collocation_fraction = n->get_double("collocation_fraction", s.collocation_fraction);
    s.t_max = n->get_double("t_max", s.t_max);
    s.collocation_jitter = n->get_double("collocation_jitter", s.collocation_jitter);
    s.collocation_jitter_forces = n->get_double("collocation_jitter_forces", s.collocation_jitter_forces);
    n->finish();
  }
  if (auto n = root.child_opt("adam")) {
    s.adam_epochs = n->get_int("epochs", s.adam_epochs);
    s.adam_lr = n->get_double("lr", s.adam_lr);
    s.adam_lr_final = n->get_double("lr_final", s.adam_lr);
    s.batch_size = n->get_int("batch_size", s.batch_size);
    n->finish();
  }
  if (auto n = root.child_opt("lbfgs")) {
    s.lbfgs_iterations = n->get_int("iterations", s.lbfgs_iterations);
    s.lbfgs_round = n->get_int("round", s.lbfgs_round);
    s.lbfgs_history = n->get_int("history", s.lbfgs_history);
    s.lbfgs_max_pairs = n->get_int("max_pairs", s.lbfgs_max_pairs);
    n->finish();
  }
  s.seed = root.get_int("seed", s.seed);
  s.threads = root.get_int("threads", s.threads);
  s.log_every = root.get_int("log_every", s.log_every);
  s.validate(root.file());
  return s;
}

std::string to_yaml(const TrainerSettings& s) {
  std::ostringstream y;
  y.precision(12);
  y << "network: {hidden_layers: " << s.hidden_layers << ", hidden_width: " << s.hidden_width
    << ", activation: " << activation_name(s.activation) << ", form: " << model_form_name(s.form)
    << ", inputs: {contact: " << (s.contact_inputs ? "true" : "false")
    << ", forces: " << (s.force_inputs ? "true" : "false") << "}}\n"
    << "selection: {criterion: " << to_string(s.selection) << ", every: " << s.selection_every
    << ", rollout_steps: " << s.selection_rollout_steps << ", rollout_starts: " << s.selection_rollout_starts
    << ", force_points: " << s.selection_force_points << ", force_weight: " << s.selection_force_weight << "}\n"
    << "loss: {physics_weight: " << s.physics_weight << ", dynamics_weight: " << s.dynamics_weight
    << ", collocation_fraction: " << s.collocation_fraction
    << ", t_max: " << s.t_max << ", collocation_jitter: " << s.collocation_jitter
    << ", collocation_jitter_forces: " << s.collocation_jitter_forces << "}\n"
    << "adam: {epochs: " << s.adam_epochs << ", lr: " << s.adam_lr << ", lr_final: " << s.adam_lr_final
    << ", batch_size: " << s.batch_size << "}\n"
    << "lbfgs: {iterations: " << s.lbfgs_iterations << ", round: " << s.lbfgs_round << ", history: " << s.lbfgs_history
    << ", max_pairs: " << s.lbfgs_max_pairs << "}\n"
    << "seed: " << s.seed << "\nthreads: " << s.threads << "\nlog_every: " << s.log_every << "\n";
  return y.str();
}

std::vector<std::string> history_columns() {
  return {"epoch", "phase", "lr", "train_data", "train_physics", "train_total",
          "val_data", "val_physics", "val_total", "seconds", "val_rollout", "val_force"};
}

}  // namespace pinnpc::pinn
