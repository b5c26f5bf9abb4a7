// pinnpc train | eval-model — the PINN: training on a dataset and its prediction errors
// against the data-only network and the SRB model (docs/pinn.md, docs/model.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "dynamics/srb_params.hpp"
#include "pinn/dataset.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/pinn_model.hpp"
#include "pinn/train_run.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::cli {

namespace {

namespace fs = std::filesystem;

// The nominal SRB parameters of the dataset's robot (its MJCF, relative to the repo root).
dynamics::SrbParams robot_srb(const std::string& dataset) {
  const pinn::DatasetReader reader(dataset);
  const std::string robot = reader.header().robot;
  if (!fs::exists(robot))
    throw InputError(dataset, "robot",
                     "expected the robot model '" + robot + "' to exist (run from the repository root)");
  const sim::Simulator s(robot);
  return dynamics::srb_params_from_robot(s.description());
}

nlohmann::json errors_json(const pinn::StateErrors& e) {
  return {{"position_m", e.position_m}, {"orientation_rad", e.orientation_rad}, {"velocity_mps", e.velocity_mps}};
}

void add_train(CLI::App& app) {
  auto* sub = app.add_subcommand("train", "Train the PINN (and its data-only baseline) on a dataset");
  auto config = std::make_shared<std::string>();
  auto data = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto no_baseline = std::make_shared<bool>(false);
  sub->add_option("--config", *config, "training config (YAML, configs/pinn/*.yaml, docs/pinn.md)")->required();
  sub->add_option("--data", *data, "dataset (.h5, pinnpc datagen)")->required();
  sub->add_option("--out", *out, "model file to write (.h5); M.data-only.h5, M.losses.csv, M.metrics.json beside it")
      ->required();
  sub->add_flag("--no-baseline", *no_baseline, "do not train the data-only network (overrides `baseline`)");
  auto seed = std::make_shared<long long>(0);
  auto* seed_opt = sub->add_option("--seed", *seed, "training seed: weights, shuffling, collocation (overrides `seed`; the "
                                                    "data split keeps data.split.seed)");
  set_command(sub, [=] {
    pinn::TrainConfig c = pinn::load_train_config(*config);
    if (*no_baseline) c.baseline = false;
    if (seed_opt->count() > 0) {
      if (*seed < 0 || *seed > 2147483647)
        throw InputError("", "--seed", "expected a seed in [0, 2147483647], got " + std::to_string(*seed));
      c.trainer.seed = static_cast<int>(*seed);
    }
    OutputCheck check;
    check.input("--config", *config).input("--data", *data).file("--out", *out);
    if (c.baseline) check.file("--out", pinn::data_only_path(*out));
    check.file("--out", pinn::losses_csv_path(*out)).file("--out", pinn::metrics_json_path(*out)).check();
    const dynamics::SrbParams srb = robot_srb(*data);
    const auto r = pinn::run_training(c, *data, srb, *out, [](const std::string& name, const pinn::HistoryRow& h) {
      std::fprintf(stderr,
                   "train %s: %s %5d  train %.3e (data %.3e, physics %.3e)  val %.3e (data %.3e, physics %.3e)  %.0f s\n",
                   name.c_str(), h.phase == 0 ? "adam " : "lbfgs", h.epoch, h.train_total, h.train_data,
                   h.train_physics, h.val_total, h.val_data, h.val_physics, h.seconds);
    });
    auto line = [](const char* name, const pinn::ModelFile& m) {
      const auto& l = m.training.losses;
      std::printf("train: %s: best row %lld: train loss %.3e (data %.3e, physics %.3e), val %.3e (data %.3e, physics "
                  "%.3e), %.0f s\n",
                  name, static_cast<long long>(m.training.best_epoch), l.train_total, l.train_data, l.train_physics,
                  l.val_total, l.val_data, l.val_physics, m.training.seconds);
    };
    line("pinn", r.pinn);
    if (r.has_data_only) line("nn_data_only", r.data_only);
    std::printf("train: wrote %s%s, %s and %s\n", out->c_str(),
                r.has_data_only ? (", " + pinn::data_only_path(*out)).c_str() : "",
                pinn::losses_csv_path(*out).c_str(), pinn::metrics_json_path(*out).c_str());
    return 0;
  });
}

void add_eval(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "eval-model", "One-step and open-loop rollout errors of the PINN, the data-only network and the SRB model");
  auto model = std::make_shared<std::string>();
  auto baseline = std::make_shared<std::string>();
  auto data = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto part = std::make_shared<std::string>("test");
  auto step = std::make_shared<double>(0.03);
  auto steps = std::make_shared<int>(10);
  auto stride = std::make_shared<int>(1);
  sub->add_option("--model", *model, "PINN model file (.h5)")->required();
  sub->add_option("--baseline", *baseline, "data-only model (default: MODEL's sibling .data-only.h5)");
  sub->add_option("--data", *data, "dataset (.h5)")->required();
  sub->add_option("--out", *out, "output directory (metrics.json, summary.csv, rollout_steps.csv)")->required();
  sub->add_option("--instances", *part, "which instances of the model's split: test | validation | train | all");
  sub->add_option("--step", *step, "prediction step, s (default 0.03, the MPC's)");
  sub->add_option("--rollout-steps", *steps, "steps of the open-loop rollout (default 10)");
  sub->add_option("--stride", *stride, "samples between successive starts (default 1)");
  set_command(sub, [=] {
    const pinn::PinnModel pinn = pinn::PinnModel::load(*model);
    const std::string base = baseline->empty() ? pinn::data_only_path(*model) : *baseline;
    OutputCheck()
        .input("--model", *model)
        .input("--baseline", base)
        .input("--data", *data)
        .dir("--out", *out, {"metrics.json", "summary.csv", "rollout_steps.csv"})
        .check();
    if (!fs::exists(base))
      throw InputError(*model, "", "expected the data-only baseline '" + base +
                                       "' beside it (train with baseline: true) or --baseline FILE");
    const pinn::PinnModel data_only = pinn::PinnModel::load(base);
    pinn::PairSettings pairs;
    pinn::SplitSettings split;
    pinn::read_data_settings(pinn.file().training.config_yaml, *model + ": training/config_yaml", pairs, split);

    const pinn::DatasetReader reader(*data);
    const pinn::DatasetSplit parts = pinn::split_instances(reader.summaries(), split);
    std::vector<std::int64_t> instances;
    if (*part == "test") {
      instances = parts.test;
    } else if (*part == "validation") {
      instances = parts.validation;
    } else if (*part == "train") {
      instances = parts.train;
    } else if (*part == "all") {
      for (const auto& s : reader.summaries()) instances.push_back(s.index);
    } else {
      throw InputError("--instances", "", "expected test, validation, train or all, got '" + *part + "'");
    }
    if (instances.empty()) throw InputError(*data, "", "expected " + *part + " instances in the model's split, got none");

    pinn::EvalSettings es;
    const double k = *step * reader.header().sample_rate_hz;
    if (!(k >= 0.5) || std::abs(k - std::round(k)) > 1e-9)
      throw InputError("--step", "", "expected a multiple of the sample period " +
                                         format_value(1.0 / reader.header().sample_rate_hz) + " s, got " +
                                         format_value(*step));
    // The model predicts windows up to its t_max only (its physics was trained there).
    if (*step > pinn.t_max() + 1e-12)
      throw InputError("--step", "", "expected a step of at most the model's t_max " + format_value(pinn.t_max()) +
                                         " s (" + *model + "), got " + format_value(*step));
    es.step_samples = static_cast<int>(std::lround(k));
    es.rollout_steps = *steps;
    es.stride = *stride;
    es.input = pairs.input;
    es.hold = pairs.hold;
    es.exclude_pushes = pairs.exclude_pushes;
    const pinn::EvalResult r = pinn::evaluate_predictors(reader, instances, pinn, data_only, pinn.file().srb, es, pinn.file().payload);

    nlohmann::json one, roll, force;
    for (int i = 0; i < pinn::kNumPredictors; ++i) {
      one[pinn::kPredictorNames[i]] = errors_json(r.one_step[i]);
      roll[pinn::kPredictorNames[i]] = errors_json(r.rollout[i]);
      force[pinn::kPredictorNames[i]] = {{"v_rows", r.force_response[i].v_rows},
                                         {"w_rows", r.force_response[i].w_rows}};
    }
    const std::string rollout_key = "rollout" + std::to_string(*steps);
    nlohmann::json j = {{"one_step", one},
                        {rollout_key, roll},
                        {"force_response", force},
                        {"force_response_reference", "srb_true"},
                        {"form", pinn::model_form_name(pinn.file().form)},
                        {"contact_inputs", pinn.file().contact_inputs},
                        {"force_inputs", pinn.file().force_inputs},
                        {"T_s", r.T_s},
                        {"rollout_steps", *steps},
                        {"one_step_predictions", r.one_step_count},
                        {"rollouts", r.rollout_count},
                        {"instances", instances},
                        {"model", *model},
                        {"baseline", base},
                        {"srb_payload_model", dynamics::to_string(pinn.file().payload.model)},
                        {"dataset", *data}};
    // A figure that is not finite (a predictor whose output overflowed, e.g. a model with
    // finite but huge weights) is an empty CSV field, as it is null in metrics.json.
    bool non_finite = false;
    const auto num = [&non_finite](double v) {
      if (!std::isfinite(v)) {
        non_finite = true;
        return std::string();
      }
      std::ostringstream s;
      s.precision(10);
      s << v;
      return s.str();
    };
    std::ostringstream summary, by_step;
    by_step.precision(10);
    summary << "metric,predictor,position_m,orientation_rad,velocity_mps,force_v_rows,force_w_rows\n";
    by_step << "step,time_s,predictor,position_m,orientation_rad,velocity_mps\n";
    for (int i = 0; i < pinn::kNumPredictors; ++i) {
      const auto& a = r.one_step[i];
      const auto& b = r.rollout[i];
      const auto& f = r.force_response[i];
      summary << "one_step," << pinn::kPredictorNames[i] << ',' << num(a.position_m) << ',' << num(a.orientation_rad)
              << ',' << num(a.velocity_mps) << ',' << num(f.v_rows) << ',' << num(f.w_rows) << '\n';
      summary << rollout_key << ',' << pinn::kPredictorNames[i] << ',' << num(b.position_m) << ','
              << num(b.orientation_rad) << ',' << num(b.velocity_mps) << ",,\n";
      for (std::size_t s = 0; s < r.rollout_by_step[i].size(); ++s) {
        const auto& e = r.rollout_by_step[i][s];
        by_step << s + 1 << ',' << (s + 1) * r.T_s << ',' << pinn::kPredictorNames[i] << ',' << num(e.position_m)
                << ',' << num(e.orientation_rad) << ',' << num(e.velocity_mps) << '\n';
      }
    }
    write_files_atomic({{fs::path(*out) / "summary.csv", summary.str()},
                        {fs::path(*out) / "rollout_steps.csv", by_step.str()},
                        {fs::path(*out) / "metrics.json", j.dump(2) + "\n"}});

    std::printf("eval-model: %zu %s instances, %lld one-step predictions, %lld rollouts of %d × %.3f s\n",
                instances.size(), part->c_str(), static_cast<long long>(r.one_step_count),
                static_cast<long long>(r.rollout_count), *steps, r.T_s);
    std::printf("  %-16s %12s %12s %12s | %12s %12s %12s | %9s %9s\n", "RMSE", "1-step p m", "Θ rad", "v m/s",
                (rollout_key + " p").c_str(), "Θ", "v", "B err v", "B err ω");
    for (int i = 0; i < pinn::kNumPredictors; ++i)
      std::printf("  %-16s %12.3e %12.3e %12.3e | %12.3e %12.3e %12.3e | %9.3f %9.3f\n", pinn::kPredictorNames[i],
                  r.one_step[i].position_m, r.one_step[i].orientation_rad, r.one_step[i].velocity_mps,
                  r.rollout[i].position_m, r.rollout[i].orientation_rad, r.rollout[i].velocity_mps,
                  r.force_response[i].v_rows, r.force_response[i].w_rows);
    if (non_finite)
      std::printf("eval-model: some errors are not finite (a prediction overflowed): null in metrics.json, "
                  "empty in the CSVs\n");
    std::printf("eval-model: wrote %s/metrics.json, summary.csv, rollout_steps.csv (figure: python3 "
                "scripts/plot_losses.py --eval %s)\n",
                out->c_str(), out->c_str());
    return 0;
  });
}

}  // namespace

void add_train_commands(CLI::App& app) {
  add_train(app);
  add_eval(app);
}

}  // namespace pinnpc::cli
