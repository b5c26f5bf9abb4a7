#include "pinn/trainer.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "common/error.hpp"
#include "common/text.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/trainer_internal.hpp"

namespace pinnpc::pinn {

using namespace training;

namespace {

// Caps the threads of the BLAS torch calls into. torch::set_num_threads sizes torch's own
// pool only; OpenBLAS (Debian's libopenblas0-pthread behind libblas.so.3) keeps one worker
// per core that busy-waits between calls, which on this 2-core machine took a core from the
// training (or from the other process): measured 15.8 s → 5.4 s wall for 30 epochs of the
// paper config next to another training, 5.4 → 4.6 s CPU alone (docs/pinn.md). Looked up at
// run time, so any BLAS (or none with this entry point) works.
void limit_blas_threads(int n) {
  using SetThreads = void (*)(int);
  for (const char* name : {"openblas_set_num_threads", "goto_set_num_threads"})
    if (auto fn = reinterpret_cast<SetThreads>(dlsym(RTLD_DEFAULT, name))) fn(n);
}

// ---- pairs → tensors ----------------------------------------------------------------

struct PairTensors {
  torch::Tensor x0, u, r_c, T, w, xT;  // double, rows = pairs
  torch::Tensor r_p;                   // identified payload CoM (torso frame), zeros if not given
  torch::Tensor stance;                // planned stance flags (0/1); undefined without contact inputs
  std::int64_t n = 0;
};

PairTensors to_tensors(const TrainingPairs& p, const std::string& name, bool need_r_p, bool need_stance) {
  const std::size_t n = p.size();
  if (n == 0) throw InputError("pairs", name, "expected at least one training pair, got 0");
  auto check = [&](const std::vector<double>& v, std::size_t cols, const char* field) {
    if (v.size() != n * cols)
      throw InputError("pairs", name + "." + field,
                       "expected " + std::to_string(n * cols) + " values, got " + std::to_string(v.size()));
    for (double x : v)
      if (!std::isfinite(x)) throw InputError("pairs", name + "." + field, "expected finite values, got " + format_general(x, 9));
  };
  check(p.x0, 12, "x0");
  check(p.u, 12, "u");
  check(p.r_c, 12, "r_c");
  check(p.T, 1, "T");
  check(p.w, 4, "w");
  check(p.xT, 12, "xT");
  if (need_r_p || !p.r_p.empty()) check(p.r_p, 3, "r_p");
  if (need_stance) check(p.stance, 4, "stance");
  for (double t : p.T)
    if (!(t > 0.0)) throw InputError("pairs", name + ".T", "expected window lengths > 0 s, got " + format_general(t, 9));
  const auto o = torch::TensorOptions().dtype(torch::kDouble);
  auto mk = [&](const std::vector<double>& v, std::int64_t cols) {
    return torch::from_blob(const_cast<double*>(v.data()), {static_cast<std::int64_t>(n), cols}, o).clone();
  };
  PairTensors t;
  t.n = static_cast<std::int64_t>(n);
  t.x0 = mk(p.x0, 12);
  t.u = mk(p.u, 12);
  t.r_c = mk(p.r_c, 12);
  t.T = mk(p.T, 1).squeeze(1);
  t.w = mk(p.w, 4);
  t.xT = mk(p.xT, 12);
  t.r_p = p.r_p.empty() ? torch::zeros({t.n, 3}, o) : mk(p.r_p, 3);
  if (need_stance) t.stance = mk(p.stance, 4);
  return t;
}

std::vector<double> to_vec(const torch::Tensor& t) {
  const auto c = t.to(torch::kDouble).contiguous();
  return {c.data_ptr<double>(), c.data_ptr<double>() + c.numel()};
}

// σ with a floor: a (near-)constant column gets σ = 1 so it passes through unscaled.
torch::Tensor safe_std(const torch::Tensor& x) {
  const auto sd = x.std(0, /*unbiased=*/false);
  const auto mean_abs = x.abs().mean(0);
  return torch::where(sd > 1e-9 * (1.0 + mean_abs), sd, torch::ones_like(sd));
}

std::vector<double> row_values(const HistoryRow& r) {
  return {double(r.epoch), double(r.phase), r.lr, r.train_data, r.train_physics, r.train_total,
          r.val_data, r.val_physics, r.val_total, r.seconds, r.val_rollout, r.val_force};
}

// The model file before training: options, the SRB and payload physics, and the
// normalization from the training split (double). The t feature is scaled for the collocation
// law U[0, t_max] so that data and physics points share it. The outputs are the rates of what
// the network predicts: of the whole change (direct form) or of what the SRB step leaves
// (residual form). sd_in: the input feature σ (for the collocation jitter).
ModelFile normalized_model(const TrainerSettings& settings, const dynamics::SrbParams& srb, const PairTensors& tr,
                           double t_max, const torch::Tensor& phi_tr64, const torch::Tensor& delta_tr64,
                           const torch::Tensor& srb_delta_tr64, torch::Tensor& sd_in) {
  const bool composite = settings.payload.model == dynamics::PayloadModel::composite;
  const bool residual = settings.form == ModelForm::residual;
  auto mu_in = phi_tr64.mean(0);
  sd_in = safe_std(phi_tr64);
  mu_in[feat::t] = 0.5 * t_max;
  sd_in[feat::t] = t_max / std::sqrt(12.0);
  const auto rates = (residual ? delta_tr64 - srb_delta_tr64 : delta_tr64) / tr.T.unsqueeze(1);
  ModelFile model;
  model.activation = settings.activation;
  model.form = settings.form;
  model.contact_inputs = settings.contact_inputs;
  model.force_inputs = settings.force_inputs;
  model.srb = srb;
  model.payload = settings.payload;
  model.t_max = t_max;
  model.t_min = tr.T.min().item<double>();
  if (composite) model.payload_offset_z = tr.r_p.select(1, 2).mean().item<double>();
  model.norm.input_mean = to_vec(mu_in);
  model.norm.input_std = to_vec(sd_in);
  model.norm.output_mean = to_vec(rates.mean(0));
  model.norm.output_std = to_vec(safe_std(rates));
  model.norm.data_scale = to_vec(safe_std(delta_tr64));
  return model;
}

// σ of the collocation jitter per feature (float; undefined without jitter): the features'
// σ times collocation_jitter (forces: plus collocation_jitter_forces); t and the stance flags
// are not jittered.
torch::Tensor jitter_sd_of(const TrainerSettings& settings, const torch::Tensor& sd_in) {
  torch::Tensor jitter_sd;
  if (settings.collocation_jitter > 0.0 || settings.collocation_jitter_forces > 0.0) {
    auto sd = sd_in * settings.collocation_jitter;
    sd.index_put_({Slice(feat::F, feat::F + 12)}, sd_in.index({Slice(feat::F, feat::F + 12)}) *
                                                      (settings.collocation_jitter + settings.collocation_jitter_forces));
    jitter_sd = sd.to(torch::kFloat32);
    jitter_sd[feat::t] = 0.0;
    if (settings.contact_inputs)
      jitter_sd.index_put_({Slice(feat::stance, feat::stance + kNumStanceFeatures)}, 0.0);  // flags stay 0/1
  }
  return jitter_sd;
}

// Model selection beyond the validation loss: the rollout and force-response metrics of the
// validation pairs, computed with the Eigen kernel on the current weights.
// Computed every selection_every epochs whatever the criterion (history columns val_rollout,
// val_force); the criterion decides which weights are kept. Throws InputError("pairs", "val")
// when a rollout criterion finds no validation chains.
std::optional<PairSelectionMetrics> selection_metrics(const TrainingPairs& val, const ModelFile& model,
                                                      const TrainerSettings& settings) {
  const bool select_by_metrics = settings.selection != SelectionCriterion::val_total;
  std::optional<PairSelectionMetrics> selection;
  selection.emplace(val, model, model.norm.data_scale, settings.selection_rollout_steps,
                    settings.selection_rollout_starts, settings.selection_force_points);
  if (select_by_metrics && settings.selection != SelectionCriterion::force_response && selection->chains() == 0)
    throw InputError("pairs", "val", "expected validation chains of " + std::to_string(settings.selection_rollout_steps) +
                                         " consecutive pairs for selection." + to_string(settings.selection) + ", got none");
  return selection;
}

// The payload ranges of the training pairs (mass, then p's min and max per axis).
void set_payload_ranges(ModelFile& model, const PairTensors& tr) {
  model.payload_mass_range = {tr.w.select(1, 0).min().item<double>(), tr.w.select(1, 0).max().item<double>()};
  for (int i = 0; i < 3; ++i) {
    model.payload_p_range[i] = tr.w.select(1, 1 + i).min().item<double>();
    model.payload_p_range[3 + i] = tr.w.select(1, 1 + i).max().item<double>();
  }
}

// The training record of a finished run but its duration: settings, source, the kept row, the
// history.
TrainingRecord training_record(const TrainerSettings& settings, const std::string& data_source, const Selector& selector,
                               std::int64_t lbfgs_done, std::int64_t train_pairs, std::int64_t val_pairs) {
  TrainingRecord rec;
  rec.config_yaml = to_yaml(settings);
  rec.data_source = data_source;
  rec.physics_weight = settings.physics_weight;
  rec.epochs_adam = settings.adam_epochs;
  rec.iterations_lbfgs = lbfgs_done;
  rec.best_epoch = selector.best_row();
  rec.train_pairs = train_pairs;
  rec.val_pairs = val_pairs;
  rec.losses = selector.best_losses();
  rec.history_columns = history_columns();
  for (const auto& row : selector.history()) {
    const auto v = row_values(row);
    rec.history.insert(rec.history.end(), v.begin(), v.end());
  }
  return rec;
}

}  // namespace

ModelFile train_pinn(const TrainingPairs& train, const TrainingPairs& val, const dynamics::SrbParams& srb,
                     const TrainerSettings& settings, const std::string& data_source, const ProgressFn& progress) {
  settings.validate();
  srb.validate("srb");
  const auto t_start = std::chrono::steady_clock::now();
  auto elapsed = [t_start] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };
  torch::set_num_threads(settings.threads);
  limit_blas_threads(settings.threads);
  torch::manual_seed(static_cast<std::uint64_t>(settings.seed));
  const double lambda = settings.physics_weight;

  settings.payload.validate("settings: physics.payload");
  const bool composite = settings.payload.model == dynamics::PayloadModel::composite;
  const Physics physics{srb, settings.payload};
  const bool residual = settings.form == ModelForm::residual;
  const bool contact = settings.contact_inputs;
  const PairTensors tr = to_tensors(train, "train", composite, contact);
  const PairTensors va = to_tensors(val, "val", composite, contact);
  const double t_max = settings.t_max > 0.0 ? settings.t_max : tr.T.max().item<double>();

  const auto phi_tr64 = ti::features(tr.x0, tr.u, tr.r_c, tr.T, tr.w, tr.stance);
  const auto delta_tr64 = ti::heading_deltas(tr.x0, tr.xT);
  const auto srb_delta_tr64 = srb_deltas(physics, phi_tr64, tr.r_p, residual);
  torch::Tensor sd_in;
  ModelFile model = normalized_model(settings, srb, tr, t_max, phi_tr64, delta_tr64, srb_delta_tr64, sd_in);

  const auto f32 = torch::kFloat32;
  TrainInputs in{physics, settings, residual, lambda, t_max, tr.n};
  in.phi = phi_tr64.to(f32);
  in.delta = delta_tr64.to(f32);
  Selector::Validation vd;
  vd.phi = ti::features(va.x0, va.u, va.r_c, va.T, va.w, va.stance).to(f32);
  vd.delta = ti::heading_deltas(va.x0, va.xT).to(f32);
  in.srb_delta = residual ? srb_delta_tr64.to(f32) : torch::Tensor();
  vd.srb_delta = residual ? srb_deltas(physics, vd.phi, va.r_p, true) : torch::Tensor();
  auto row_weight = torch::ones({kNumOutputs}, torch::TensorOptions().dtype(f32));
  row_weight.index_put_({Slice(sx::v, kNumOutputs)}, settings.dynamics_weight);
  in.sc = Scales{torch::tensor(model.norm.data_scale).to(f32), torch::tensor(model.norm.output_std).to(f32), row_weight};
  in.jitter_sd = jitter_sd_of(settings, sd_in);

  ti::PinnNet net(settings.hidden_layers, settings.hidden_width, settings.activation, model.norm, f32,
                  model.num_features(), settings.force_inputs);
  // Fixed collocation points of the validation physics loss (comparable across epochs).
  vd.phi_c = with_times(vd.phi, torch::rand({va.n}, torch::TensorOptions().dtype(f32)) * t_max);
  vd.srb_c = residual ? srb_term(physics, vd.phi_c, va.r_p, true) : SrbTerm{};
  in.r_p = tr.r_p.to(f32);

  std::optional<PairSelectionMetrics> selection = selection_metrics(val, model, settings);
  // Composite bodies of every training pair and validation point, once (they depend on the
  // inputs only; recomputed per batch when collocation jitter moves m̂_p).
  in.bodies = bodies_of(physics, in.phi, in.r_p);
  vd.bodies_c = bodies_of(physics, vd.phi_c, va.r_p.to(f32));

  Selector selector(net, in, std::move(vd), model, selection, progress, elapsed);
  adam_phase(in, net, selector);
  const std::int64_t lbfgs_done = settings.lbfgs_iterations > 0 ? lbfgs_phase(in, net, selector) : 0;

  restore_params(net, selector.best());
  model.layers = net->export_layers();
  set_payload_ranges(model, tr);
  model.training = training_record(settings, data_source, selector, lbfgs_done, tr.n, va.n);
  model.training.seconds = elapsed();
  model.validate("trainer");
  return model;
}

}  // namespace pinnpc::pinn
