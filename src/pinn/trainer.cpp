#include "pinn/trainer.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>

#include "common/error.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/pinn_model.hpp"
#include "pinn/torch_pinn.hpp"

namespace pinnpc::pinn {

namespace {

using torch::indexing::Slice;
namespace ti = torch_impl;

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

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

void require(bool ok, const std::string& source, const std::string& key, const std::string& expected, double got) {
  if (!ok) throw InputError(source, key, "expected " + expected + ", got " + num(got));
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
      if (!std::isfinite(x)) throw InputError("pairs", name + "." + field, "expected finite values, got " + num(x));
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
    if (!(t > 0.0)) throw InputError("pairs", name + ".T", "expected window lengths > 0 s, got " + num(t));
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

// ---- losses -----------------------------------------------------------------------

struct Scales {
  torch::Tensor data_scale, output_std;  // (12) float
  torch::Tensor row_weight;              // (12) weights of the physics rows: 1 for ṗ, Θ̇; dynamics_weight for v̇, ω̇
};

// Σ of squared normalized residuals (sums, not means, so that chunks add up). srb_delta: the
// SRB term Δ_H^SRB(T) of the residual form (undefined: direct form).
torch::Tensor data_sq_sum(ti::PinnNet& net, const torch::Tensor& phi, const torch::Tensor& delta, const Scales& sc,
                          const torch::Tensor& srb_delta) {
  const auto t = phi.select(1, feat::t).unsqueeze(1);
  auto pred = t * net->rate(phi);
  if (srb_delta.defined()) pred = pred + srb_delta;
  return ((pred - delta) / sc.data_scale).square().sum();
}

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

// The bodies of collocation points φ_c whose payload CoMs are r_p_c.
PointBodies bodies_of(const Physics& ph, const torch::Tensor& phi_c, const torch::Tensor& r_p_c) {
  if (ph.payload.model != dynamics::PayloadModel::composite) return {};
  torch::NoGradGuard ng;
  return {true, ti::composite_rows(ph.srb, ph.payload, phi_c.index({Slice(), Slice(feat::m_p, feat::m_p + 1)}), r_p_c)};
}

PointBodies select(const PointBodies& b, const torch::Tensor& idx) {
  return b.composite ? PointBodies{true, ti::select_rows(b.body, idx)} : PointBodies{};
}

// The residual form's SRB term at points φ (float) whose payload CoMs are r_p: Δ_H^SRB(t) and
// dΔ_H^SRB/dt, computed in double without gradients (the term does not depend on the weights),
// the derivative by a central difference of h = 1e-6 s (truncation O(h²) ≈ 1e-12 of the
// rates, rounding ≈ 1e-10). Returned in φ's dtype.
struct SrbTerm {
  torch::Tensor delta, ddelta;  // B × 12 each; undefined: direct form
};

SrbTerm srb_term(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool with_dt) {
  torch::NoGradGuard ng;
  const auto phi64 = phi.to(torch::kDouble);
  ti::BodyRows body;
  if (ph.payload.model == dynamics::PayloadModel::composite)
    body = ti::composite_rows(ph.srb, ph.payload, phi64.index({Slice(), Slice(feat::m_p, feat::m_p + 1)}).clamp_min(0.0),
                              r_p.to(torch::kDouble));
  const auto t = phi64.select(1, feat::t);
  SrbTerm out;
  out.delta = ti::srb_rk4_delta(ph.srb, phi64, t, body).to(phi.scalar_type());
  if (with_dt) {
    constexpr double h = 1e-6;
    out.ddelta = ((ti::srb_rk4_delta(ph.srb, phi64, t + h, body) - ti::srb_rk4_delta(ph.srb, phi64, t - h, body)) /
                  (2.0 * h))
                     .to(phi.scalar_type());
  }
  return out;
}

// The SRB term of a whole set, in chunks (residual form; undefined otherwise).
torch::Tensor srb_deltas(const Physics& ph, const torch::Tensor& phi, const torch::Tensor& r_p, bool residual) {
  if (!residual) return {};
  constexpr std::int64_t kChunk = 16384;
  std::vector<torch::Tensor> parts;
  for (std::int64_t i = 0; i < phi.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi.size(0)));
    parts.push_back(srb_term(ph, phi.index({s}), r_p.index({s}), false).delta);
  }
  return torch::cat(parts, 0);
}

torch::Tensor physics_sq_sum(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi_c, const PointBodies& bodies,
                             const Scales& sc, const SrbTerm& srb = {}) {
  auto [delta, ddelta] = net->delta_and_dt(phi_c);
  if (srb.delta.defined()) {
    delta = delta + srb.delta;
    ddelta = ddelta + srb.ddelta;
  }
  const auto f = bodies.composite ? ti::heading_f_body(ph.srb, phi_c, delta, bodies.body) : ti::heading_f(ph.srb, phi_c, delta);
  return (((ddelta - f) / sc.output_std).square() * sc.row_weight).sum();
}

// Features with the t column replaced by collocation times.
torch::Tensor with_times(const torch::Tensor& phi, const torch::Tensor& t) {
  auto c = phi.clone();
  c.index_put_({Slice(), feat::t}, t);
  return c;
}

// Collocation inputs: the pairs' features, optionally jittered by Gaussian noise of
// `jitter_sd` (37, zero for t) per feature, with times drawn from U[0, t_max].
torch::Tensor collocation(const torch::Tensor& phi, const torch::Tensor& jitter_sd, double t_max) {
  auto c = with_times(phi, torch::rand({phi.size(0)}, phi.options()) * t_max);
  if (jitter_sd.defined()) {
    c += torch::randn_like(c) * jitter_sd;
    c.index_put_({Slice(), feat::m_p}, c.select(1, feat::m_p).clamp_min(0.0));  // a payload has mass ≥ 0
  }
  return c;
}

struct EvalLosses {
  double data = 0.0, physics = 0.0;
};

// Rows of a tensor that may be undefined (then undefined).
torch::Tensor rows_of(const torch::Tensor& t, const Slice& s) { return t.defined() ? t.index({s}) : t; }
torch::Tensor rows_of(const torch::Tensor& t, const torch::Tensor& idx) { return t.defined() ? t.index_select(0, idx) : t; }
SrbTerm rows_of(const SrbTerm& t, const Slice& s) { return {rows_of(t.delta, s), rows_of(t.ddelta, s)}; }

// Mean losses over a whole set, in chunks, without gradients. srb_delta / srb_c: the SRB
// terms of the data and collocation points (residual form; undefined otherwise).
EvalLosses evaluate(ti::PinnNet& net, const Physics& ph, const torch::Tensor& phi, const torch::Tensor& delta,
                    const torch::Tensor& phi_c, const PointBodies& bodies_c, const Scales& sc,
                    const torch::Tensor& srb_delta, const SrbTerm& srb_c) {
  torch::NoGradGuard ng;
  constexpr std::int64_t kChunk = 16384;
  double d = 0.0, p = 0.0;
  for (std::int64_t i = 0; i < phi.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi.size(0)));
    d += data_sq_sum(net, phi.index({s}), delta.index({s}), sc, rows_of(srb_delta, s)).item<double>();
  }
  for (std::int64_t i = 0; i < phi_c.size(0); i += kChunk) {
    const auto s = Slice(i, std::min(i + kChunk, phi_c.size(0)));
    const auto rows = torch::arange(i, std::min(i + kChunk, phi_c.size(0)), torch::TensorOptions().dtype(torch::kLong));
    p += physics_sq_sum(net, ph, phi_c.index({s}), select(bodies_c, rows), sc, rows_of(srb_c, s)).item<double>();
  }
  return {d / (12.0 * phi.size(0)), p / (12.0 * phi_c.size(0))};
}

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

std::vector<double> row_values(const HistoryRow& r) {
  return {double(r.epoch), double(r.phase), r.lr, r.train_data, r.train_physics, r.train_total,
          r.val_data, r.val_physics, r.val_total, r.seconds, r.val_rollout, r.val_force};
}

}  // namespace

void TrainerSettings::validate(const std::string& source) const {
  require(hidden_layers >= 1 && hidden_layers <= 16, source, "network.hidden_layers", "an integer in [1, 16]", hidden_layers);
  require(hidden_width >= 1 && hidden_width <= 4096, source, "network.hidden_width", "an integer in [1, 4096]", hidden_width);
  require(std::isfinite(physics_weight) && physics_weight >= 0.0, source, "loss.physics_weight", "a number >= 0",
          physics_weight);
  require(collocation_fraction > 0.0 && collocation_fraction <= 1.0, source, "loss.collocation_fraction",
          "a number in (0, 1]", collocation_fraction);
  require(std::isfinite(t_max) && t_max >= 0.0, source, "loss.t_max", "a time >= 0 s (0: from the pairs)", t_max);
  require(dynamics_weight >= 0.0 && dynamics_weight <= 1.0, source, "loss.dynamics_weight", "a number in [0, 1]",
          dynamics_weight);
  require(std::isfinite(collocation_jitter) && collocation_jitter >= 0.0, source, "loss.collocation_jitter",
          "a number >= 0", collocation_jitter);
  require(std::isfinite(collocation_jitter_forces) && collocation_jitter_forces >= 0.0, source,
          "loss.collocation_jitter_forces", "a number >= 0", collocation_jitter_forces);
  require(adam_epochs >= 0, source, "adam.epochs", "an integer >= 0", adam_epochs);
  require(std::isfinite(adam_lr) && adam_lr > 0.0, source, "adam.lr", "a number > 0", adam_lr);
  require(std::isfinite(adam_lr_final) && adam_lr_final > 0.0, source, "adam.lr_final", "a number > 0", adam_lr_final);
  require(batch_size >= 1, source, "adam.batch_size", "an integer >= 1", batch_size);
  require(lbfgs_iterations >= 0, source, "lbfgs.iterations", "an integer >= 0", lbfgs_iterations);
  require(lbfgs_round >= 1, source, "lbfgs.round", "an integer >= 1", lbfgs_round);
  require(lbfgs_history >= 1, source, "lbfgs.history", "an integer >= 1", lbfgs_history);
  require(lbfgs_max_pairs >= 0, source, "lbfgs.max_pairs", "an integer >= 0 (0: all)", lbfgs_max_pairs);
  require(adam_epochs + lbfgs_iterations > 0, source, "adam.epochs", "Adam epochs or L-BFGS iterations > 0",
          adam_epochs);
  require(threads >= 1 && threads <= 2, source, "threads", "1 or 2 (the machine is shared)", threads);
  require(log_every >= 1, source, "log_every", "an integer >= 1", log_every);
  if (!force_inputs && form != ModelForm::residual)
    throw InputError(source, "network.inputs.forces", "expected true with the direct form (the network is then the "
                                                      "whole force response), got false");
  require(selection_every >= 1, source, "selection.every", "an integer >= 1", selection_every);
  require(selection_rollout_steps >= 1 && selection_rollout_steps <= 1000, source, "selection.rollout_steps",
          "an integer in [1, 1000]", selection_rollout_steps);
  require(selection_rollout_starts >= 1, source, "selection.rollout_starts", "an integer >= 1", selection_rollout_starts);
  require(selection_force_points >= 1, source, "selection.force_points", "an integer >= 1", selection_force_points);
  require(std::isfinite(selection_force_weight) && selection_force_weight >= 0.0, source, "selection.force_weight",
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

namespace {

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

// The validation side: losses on the validation pairs (and fixed collocation points), the
// selection metrics, the kept (best) weights and the history rows.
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
  void record(HistoryRow row, bool force_report, bool select_now) {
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
// one history row per epoch.
void adam_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector) {
  const TrainerSettings& settings = in.settings;
  const double lambda = in.lambda;
  torch::optim::Adam adam(net->parameters(), torch::optim::AdamOptions(settings.adam_lr));
  const std::int64_t B = settings.batch_size;
  for (int e = 0; e < settings.adam_epochs; ++e) {
    const double frac = settings.adam_epochs > 1 ? double(e) / (settings.adam_epochs - 1) : 0.0;
    const double lr = settings.adam_lr * std::pow(settings.adam_lr_final / settings.adam_lr, frac);
    static_cast<torch::optim::AdamOptions&>(adam.param_groups()[0].options()).lr(lr);
    const auto perm = torch::randperm(in.n, torch::TensorOptions().dtype(torch::kLong));
    double sum_d = 0.0, sum_p = 0.0;
    std::int64_t n_d = 0, n_p = 0;
    for (std::int64_t i = 0; i < in.n; i += B) {
      const auto idx = perm.index({Slice(i, std::min(i + B, in.n))});
      const auto phi_b = in.phi.index_select(0, idx);
      const std::int64_t nb = idx.size(0);
      const std::int64_t nc = std::max<std::int64_t>(1, std::llround(settings.collocation_fraction * nb));
      const auto phi_c = collocation(phi_b.index({Slice(0, nc)}), in.jitter_sd, in.t_max);
      const auto idx_c = idx.index({Slice(0, nc)});
      const PointBodies bodies_c = in.jitter_sd.defined() ? bodies_of(in.physics, phi_c, in.r_p.index_select(0, idx_c))
                                                          : select(in.bodies, idx_c);
      adam.zero_grad();
      const SrbTerm srb_c =
          in.residual ? srb_term(in.physics, phi_c, in.r_p.index_select(0, idx_c), true) : SrbTerm{};
      const auto ld =
          data_sq_sum(net, phi_b, in.delta.index_select(0, idx), in.sc, rows_of(in.srb_delta, idx)) / double(12 * nb);
      torch::Tensor lp;
      if (lambda > 0.0) {
        lp = physics_sq_sum(net, in.physics, phi_c, bodies_c, in.sc, srb_c) / double(12 * nc);
        (ld + lambda * lp).backward();
      } else {
        ld.backward();
        torch::NoGradGuard ng;
        lp = physics_sq_sum(net, in.physics, phi_c, bodies_c, in.sc, srb_c) / double(12 * nc);
      }
      adam.step();
      sum_d += ld.item<double>() * nb;
      sum_p += lp.item<double>() * nc;
      n_d += nb;
      n_p += nc;
    }
    HistoryRow row;
    row.phase = 0;
    row.lr = lr;
    row.train_data = sum_d / n_d;
    row.train_physics = sum_p / n_p;
    selector.record(row, e + 1 == settings.adam_epochs,
                    (e + 1) % settings.selection_every == 0 || e + 1 == settings.adam_epochs);
  }
}

// L-BFGS, full batch on a fixed set of collocation points, from the best Adam weights, in
// rounds of lbfgs_round iterations (one history row each). Returns the iterations done.
std::int64_t lbfgs_phase(const TrainInputs& in, ti::PinnNet& net, Selector& selector) {
  const TrainerSettings& settings = in.settings;
  const double lambda = in.lambda;
  std::int64_t lbfgs_done = 0;
  auto idx = torch::randperm(in.n, torch::TensorOptions().dtype(torch::kLong));
  if (settings.lbfgs_max_pairs > 0 && settings.lbfgs_max_pairs < in.n) idx = idx.index({Slice(0, settings.lbfgs_max_pairs)});
  const auto phi_l = in.phi.index_select(0, idx);
  const auto delta_l = in.delta.index_select(0, idx);
  const auto srb_delta_l = rows_of(in.srb_delta, idx);
  const std::int64_t nl = phi_l.size(0);
  const std::int64_t ncl = std::max<std::int64_t>(1, std::llround(settings.collocation_fraction * nl));
  const auto phi_lc = collocation(phi_l.index({Slice(0, ncl)}), in.jitter_sd, in.t_max);
  const auto idx_lc = idx.index({Slice(0, ncl)});
  const PointBodies bodies_lc = in.jitter_sd.defined() ? bodies_of(in.physics, phi_lc, in.r_p.index_select(0, idx_lc))
                                                       : select(in.bodies, idx_lc);
  const SrbTerm srb_lc = in.residual ? srb_term(in.physics, phi_lc, in.r_p.index_select(0, idx_lc), true) : SrbTerm{};
  if (settings.adam_epochs > 0) restore_params(net, selector.best());
  torch::optim::LBFGS lbfgs(net->parameters(), torch::optim::LBFGSOptions(1.0)
                                                   .max_iter(settings.lbfgs_round)
                                                   .history_size(settings.lbfgs_history)
                                                   .tolerance_grad(1e-12)
                                                   .tolerance_change(1e-15)
                                                   .line_search_fn("strong_wolfe"));
  double last_d = 0.0, last_p = 0.0;
  auto closure = [&]() -> torch::Tensor {
    lbfgs.zero_grad();
    constexpr std::int64_t kChunk = 16384;
    double d = 0.0, p = 0.0;
    for (std::int64_t i = 0; i < nl; i += kChunk) {
      const auto s = Slice(i, std::min(i + kChunk, nl));
      const auto ld =
          data_sq_sum(net, phi_l.index({s}), delta_l.index({s}), in.sc, rows_of(srb_delta_l, s)) / double(12 * nl);
      ld.backward();
      d += ld.item<double>();
    }
    for (std::int64_t i = 0; i < ncl; i += kChunk) {
      const auto s = Slice(i, std::min(i + kChunk, ncl));
      const auto rows = torch::arange(i, std::min(i + kChunk, ncl), torch::TensorOptions().dtype(torch::kLong));
      auto lp = physics_sq_sum(net, in.physics, phi_lc.index({s}), select(bodies_lc, rows), in.sc, rows_of(srb_lc, s)) /
                double(12 * ncl);
      if (lambda > 0.0) {
        (lambda * lp).backward();
      } else {
        lp = lp.detach();
      }
      p += lp.item<double>();
    }
    last_d = d;
    last_p = p;
    return torch::tensor(d + lambda * p, torch::TensorOptions().dtype(torch::kDouble));
  };
  const int rounds = (settings.lbfgs_iterations + settings.lbfgs_round - 1) / settings.lbfgs_round;
  for (int r = 0; r < rounds; ++r) {
    const int iters = std::min(settings.lbfgs_round, settings.lbfgs_iterations - r * settings.lbfgs_round);
    static_cast<torch::optim::LBFGSOptions&>(lbfgs.param_groups()[0].options()).max_iter(iters).max_eval(iters * 5 / 4 + 1);
    const std::int64_t before = lbfgs_done;
    lbfgs.step(closure);
    for (const auto& kv : lbfgs.state())
      lbfgs_done = static_cast<const torch::optim::LBFGSParamState&>(*kv.second).n_iter();
    closure();  // losses at the weights the round ended with
    HistoryRow row;
    row.phase = 1;
    row.train_data = last_d;
    row.train_physics = last_p;
    const bool stalled = lbfgs_done == before;
    selector.record(row, true, true);
    if (stalled) break;  // converged to the tolerances: further rounds would not move
  }
  return lbfgs_done;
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

  // Model selection beyond the validation loss: the rollout and force-response metrics of the
  // validation pairs, computed with the Eigen kernel on the current weights.
  // Computed every selection_every epochs whatever the criterion (history columns val_rollout,
  // val_force); the criterion decides which weights are kept.
  const bool select_by_metrics = settings.selection != SelectionCriterion::val_total;
  std::optional<PairSelectionMetrics> selection;
  selection.emplace(val, model, model.norm.data_scale, settings.selection_rollout_steps,
                    settings.selection_rollout_starts, settings.selection_force_points);
  if (select_by_metrics && settings.selection != SelectionCriterion::force_response && selection->chains() == 0)
    throw InputError("pairs", "val", "expected validation chains of " + std::to_string(settings.selection_rollout_steps) +
                                         " consecutive pairs for selection." + to_string(settings.selection) + ", got none");
  // Composite bodies of every training pair and validation point, once (they depend on the
  // inputs only; recomputed per batch when collocation jitter moves m̂_p).
  in.bodies = bodies_of(physics, in.phi, in.r_p);
  vd.bodies_c = bodies_of(physics, vd.phi_c, va.r_p.to(f32));

  Selector selector(net, in, std::move(vd), model, selection, progress, elapsed);
  adam_phase(in, net, selector);
  const std::int64_t lbfgs_done = settings.lbfgs_iterations > 0 ? lbfgs_phase(in, net, selector) : 0;

  restore_params(net, selector.best());
  model.layers = net->export_layers();
  model.payload_mass_range = {tr.w.select(1, 0).min().item<double>(), tr.w.select(1, 0).max().item<double>()};
  for (int i = 0; i < 3; ++i) {
    model.payload_p_range[i] = tr.w.select(1, 1 + i).min().item<double>();
    model.payload_p_range[3 + i] = tr.w.select(1, 1 + i).max().item<double>();
  }
  TrainingRecord& rec = model.training;
  rec.config_yaml = to_yaml(settings);
  rec.data_source = data_source;
  rec.physics_weight = lambda;
  rec.epochs_adam = settings.adam_epochs;
  rec.iterations_lbfgs = lbfgs_done;
  rec.best_epoch = selector.best_row();
  rec.seconds = elapsed();
  rec.train_pairs = tr.n;
  rec.val_pairs = va.n;
  rec.losses = selector.best_losses();
  rec.history_columns = history_columns();
  for (const auto& row : selector.history()) {
    const auto v = row_values(row);
    rec.history.insert(rec.history.end(), v.begin(), v.end());
  }
  model.validate("trainer");
  return model;
}

}  // namespace pinnpc::pinn
