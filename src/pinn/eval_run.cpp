#include "pinn/eval_run.hpp"

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/text.hpp"
#include "pinn/dataset.hpp"
#include "pinn/train_run.hpp"

namespace pinnpc::pinn {

namespace {

namespace fs = std::filesystem;

// The instances `part` names of the model's split of the dataset.
std::vector<std::int64_t> select_instances(const DatasetReader& reader, const SplitSettings& split,
                                           const ModelEvalOptions& o) {
  const DatasetSplit parts = split_instances(reader.summaries(), split);
  std::vector<std::int64_t> instances;
  if (o.instances == "test") {
    instances = parts.test;
  } else if (o.instances == "validation") {
    instances = parts.validation;
  } else if (o.instances == "train") {
    instances = parts.train;
  } else if (o.instances == "all") {
    for (const auto& s : reader.summaries()) instances.push_back(s.index);
  } else {
    throw InputError("--instances", "", "expected test, validation, train or all, got '" + o.instances + "'");
  }
  const auto [lo, hi] = o.payload_mass_kg;
  if (!(lo <= hi) || std::isnan(lo))
    throw InputError("--payload-mass", "", "expected MIN <= MAX in kg, got " + format_general(lo, 9) + " " +
                                               format_general(hi, 9));
  std::erase_if(instances, [&](std::int64_t index) {
    for (const auto& s : reader.summaries())
      if (s.index == index) return s.payload_mass_kg < lo || s.payload_mass_kg > hi;
    return true;
  });
  if (instances.empty())
    throw InputError(o.data, "", "expected " + o.instances + " instances in the model's split" +
                                     (std::isinf(hi) && lo == 0.0 ? "" : " with a payload in --payload-mass") +
                                     ", got none");
  return instances;
}

// The evaluation's settings: the step in samples (checked against the sample rate and the
// model's t_max), the rollout, and the pairs' input and hold as in training.
EvalSettings eval_settings(const PinnModel& pinn, const DatasetReader& reader, const PairSettings& pairs,
                           const ModelEvalOptions& o) {
  EvalSettings es;
  const double k = o.step * reader.header().sample_rate_hz;
  if (!(k >= 0.5) || std::abs(k - std::round(k)) > 1e-9)
    throw InputError("--step", "", "expected a multiple of the sample period " +
                                       format_value(1.0 / reader.header().sample_rate_hz) + " s, got " +
                                       format_value(o.step));
  // The model predicts windows up to its t_max only (its physics was trained there).
  if (o.step > pinn.t_max() + 1e-12)
    throw InputError("--step", "", "expected a step of at most the model's t_max " + format_value(pinn.t_max()) +
                                       " s (" + o.model + "), got " + format_value(o.step));
  es.step_samples = static_cast<int>(std::lround(k));
  es.rollout_steps = o.rollout_steps;
  es.stride = o.stride;
  es.input = pairs.input;
  es.hold = pairs.hold;
  es.exclude_pushes = pairs.exclude_pushes;
  return es;
}

nlohmann::json errors_json(const StateErrors& e) {
  return {{"position_m", e.position_m},
          {"orientation_rad", e.orientation_rad},
          {"velocity_mps", e.velocity_mps},
          {"angular_velocity_radps", e.angular_velocity_radps},
          {"state_mse_si", e.state_mse_si}};
}

std::string metrics_json(const PinnModel& pinn, const ModelEvalOptions& o, const ModelEvalReport& rep) {
  const EvalResult& r = rep.result;
  nlohmann::json one, roll, force;
  for (int i = 0; i < kNumPredictors; ++i) {
    one[kPredictorNames[i]] = errors_json(r.one_step[i]);
    roll[kPredictorNames[i]] = errors_json(r.rollout[i]);
    force[kPredictorNames[i]] = {{"v_rows", r.force_response[i].v_rows}, {"w_rows", r.force_response[i].w_rows}};
  }
  nlohmann::json j = {{"one_step", one},
                            {rep.rollout_key, roll},
                            {"force_response", force},
                            {"force_response_reference", "srb_true"},
                            {"form", model_form_name(pinn.file().form)},
                            {"contact_inputs", pinn.file().contact_inputs},
                            {"force_inputs", pinn.file().force_inputs},
                            {"T_s", r.T_s},
                            {"rollout_steps", o.rollout_steps},
                            {"one_step_predictions", r.one_step_count},
                            {"rollouts", r.rollout_count},
                            {"instances", rep.instances},
                            {"model", o.model},
                            {"baseline", o.baseline},
                            {"srb_payload_model", dynamics::to_string(pinn.file().payload.model)},
                            {"dataset", o.data}};
  if (o.payload_mass_kg[0] > 0.0 || std::isfinite(o.payload_mass_kg[1]))
    j["payload_mass_kg"] = {o.payload_mass_kg[0], std::isfinite(o.payload_mass_kg[1]) ? nlohmann::json(o.payload_mass_kg[1]) : nlohmann::json()};
  return j.dump(2) + "\n";
}

// summary.csv and rollout_steps.csv. A figure that is not finite (a predictor whose output
// overflowed, e.g. a model with finite but huge weights) is an empty field, as it is null in
// metrics.json; `non_finite` records that one was.
void csv_texts(const ModelEvalReport& rep, std::string& summary_csv, std::string& steps_csv, bool& non_finite) {
  const EvalResult& r = rep.result;
  const auto num = [&non_finite](double v) {
    if (!std::isfinite(v)) {
      non_finite = true;
      return std::string();
    }
    return format_general(v, 10);
  };
  std::ostringstream summary, by_step;
  by_step.precision(10);
  summary << "metric,predictor,position_m,orientation_rad,velocity_mps,force_v_rows,force_w_rows\n";
  by_step << "step,time_s,predictor,position_m,orientation_rad,velocity_mps\n";
  for (int i = 0; i < kNumPredictors; ++i) {
    const auto& a = r.one_step[i];
    const auto& b = r.rollout[i];
    const auto& f = r.force_response[i];
    summary << "one_step," << kPredictorNames[i] << ',' << num(a.position_m) << ',' << num(a.orientation_rad) << ','
            << num(a.velocity_mps) << ',' << num(f.v_rows) << ',' << num(f.w_rows) << '\n';
    summary << rep.rollout_key << ',' << kPredictorNames[i] << ',' << num(b.position_m) << ','
            << num(b.orientation_rad) << ',' << num(b.velocity_mps) << ",,\n";
    for (std::size_t s = 0; s < r.rollout_by_step[i].size(); ++s) {
      const auto& e = r.rollout_by_step[i][s];
      by_step << s + 1 << ',' << (s + 1) * r.T_s << ',' << kPredictorNames[i] << ',' << num(e.position_m) << ','
              << num(e.orientation_rad) << ',' << num(e.velocity_mps) << '\n';
    }
  }
  summary_csv = summary.str();
  steps_csv = by_step.str();
}

}  // namespace

ModelEvalReport evaluate_model(const PinnModel& pinn, const ModelEvalOptions& o) {
  if (!fs::exists(o.baseline))
    throw InputError(o.model, "", "expected the data-only baseline '" + o.baseline +
                                      "' beside it (train with baseline: true) or --baseline FILE");
  const PinnModel data_only = PinnModel::load(o.baseline);
  PairSettings pairs;
  SplitSettings split;
  read_data_settings(pinn.file().training.config_yaml, o.model + ": training/config_yaml", pairs, split);

  const DatasetReader reader(o.data);
  ModelEvalReport rep;
  rep.instances = select_instances(reader, split, o);
  const EvalSettings es = eval_settings(pinn, reader, pairs, o);
  rep.result = evaluate_predictors(reader, rep.instances, pinn, data_only, pinn.file().srb, es, pinn.file().payload);
  rep.rollout_key = "rollout" + std::to_string(o.rollout_steps);

  const std::string metrics = metrics_json(pinn, o, rep);
  std::string summary, by_step;
  csv_texts(rep, summary, by_step, rep.non_finite);
  write_files_atomic({{fs::path(o.out) / "summary.csv", summary},
                      {fs::path(o.out) / "rollout_steps.csv", by_step},
                      {fs::path(o.out) / "metrics.json", metrics}});
  return rep;
}

}  // namespace pinnpc::pinn
