// pinnpc train | eval-model — the PINN: training on a dataset and its prediction errors
// against the data-only network and the SRB model (docs/pinn.md, docs/model.md).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "dynamics/srb_params.hpp"
#include "pinn/dataset.hpp"
#include "pinn/eval_run.hpp"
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
  auto mass = std::make_shared<std::vector<double>>();
  sub->add_option("--model", *model, "PINN model file (.h5)")->required();
  sub->add_option("--baseline", *baseline, "data-only model (default: MODEL's sibling .data-only.h5)");
  sub->add_option("--data", *data, "dataset (.h5)")->required();
  sub->add_option("--out", *out, "output directory (metrics.json, summary.csv, rollout_steps.csv)")->required();
  sub->add_option("--instances", *part, "which instances of the model's split: test | validation | train | all");
  sub->add_option("--step", *step, "prediction step, s (default 0.03, the MPC's)");
  sub->add_option("--rollout-steps", *steps, "steps of the open-loop rollout (default 10)");
  sub->add_option("--stride", *stride, "samples between successive starts (default 1)");
  sub->add_option("--payload-mass", *mass, "MIN MAX: only instances with a payload of MIN..MAX kg")->expected(2);
  set_command(sub, [=] {
    const pinn::PinnModel pinn = pinn::PinnModel::load(*model);
    pinn::ModelEvalOptions o;
    o.model = *model;
    o.baseline = baseline->empty() ? pinn::data_only_path(*model) : *baseline;
    o.data = *data;
    o.out = *out;
    o.instances = *part;
    o.step = *step;
    o.rollout_steps = *steps;
    o.stride = *stride;
    if (!mass->empty()) o.payload_mass_kg = {(*mass)[0], (*mass)[1]};
    OutputCheck()
        .input("--model", o.model)
        .input("--baseline", o.baseline)
        .input("--data", o.data)
        .dir("--out", o.out, {"metrics.json", "summary.csv", "rollout_steps.csv"})
        .check();
    const pinn::ModelEvalReport rep = pinn::evaluate_model(pinn, o);
    const pinn::EvalResult& r = rep.result;
    std::printf("eval-model: %zu %s instances, %lld one-step predictions, %lld rollouts of %d × %.3f s\n",
                rep.instances.size(), part->c_str(), static_cast<long long>(r.one_step_count),
                static_cast<long long>(r.rollout_count), *steps, r.T_s);
    std::printf("  %-16s %12s %12s %12s | %12s %12s %12s | %9s %9s\n", "RMSE", "1-step p m", "Θ rad", "v m/s",
                (rep.rollout_key + " p").c_str(), "Θ", "v", "B err v", "B err ω");
    for (int i = 0; i < pinn::kNumPredictors; ++i)
      std::printf("  %-16s %12.3e %12.3e %12.3e | %12.3e %12.3e %12.3e | %9.3f %9.3f\n", pinn::kPredictorNames[i],
                  r.one_step[i].position_m, r.one_step[i].orientation_rad, r.one_step[i].velocity_mps,
                  r.rollout[i].position_m, r.rollout[i].orientation_rad, r.rollout[i].velocity_mps,
                  r.force_response[i].v_rows, r.force_response[i].w_rows);
    if (rep.non_finite)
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
