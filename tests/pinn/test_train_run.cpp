// `pinnpc train` and `eval-model` below the CLI: the training config (keys, errors, stored
// YAML), the train → model files → evaluation pipeline on a dataset that follows the SRB
// model exactly (so the SRB predictor with the true payload is the truth), and the window
// counting of the evaluation (pushes excluded).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/train_run.hpp"
#include "pinn_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;

namespace {

std::string write_text(const std::string& name, const std::string& text) {
  const std::string path = test_util::tmp_path(name);
  std::ofstream(path) << text;
  return path;
}

const char* kSmallConfig = R"(network: {hidden_layers: 2, hidden_width: 32, activation: silu}
loss: {physics_weight: 1.0, collocation_fraction: 0.5, t_max: 0.03}
adam: {epochs: 20, lr: 3.0e-3, batch_size: 256}
lbfgs: {iterations: 10, round: 5}
data:
  windows: [1, 3]
  stride: 1
  input: commanded
  hold: mean
  split: {validation: 0.15, test: 0.15, seed: 2}
physics: {gyroscopic: false, com_offset: true}
baseline: true
seed: 3
threads: 1
log_every: 5
)";

TEST(TrainConfig, ReadsAllKeysAndStoresThemAsYaml) {
  const std::string path = write_text("cfg.yaml", kSmallConfig);
  const TrainConfig c = load_train_config(path);
  EXPECT_EQ(c.trainer.hidden_layers, 2);
  EXPECT_EQ(c.trainer.activation, Activation::silu);
  EXPECT_EQ(c.trainer.adam_epochs, 20);
  EXPECT_EQ(c.pairs.window_samples, (std::vector<int>{1, 3}));
  EXPECT_EQ(c.pairs.stride, 1);
  EXPECT_EQ(c.split.seed, 2);
  EXPECT_DOUBLE_EQ(c.split.test, 0.15);
  EXPECT_TRUE(c.baseline);
  // The stored YAML reads back to the same config, and eval-model's view of it.
  const std::string stored = write_text("cfg_stored.yaml", to_yaml(c));
  EXPECT_EQ(to_yaml(load_train_config(stored)), to_yaml(c));
  PairSettings pairs;
  SplitSettings split;
  read_data_settings(to_yaml(c), "stored", pairs, split);
  EXPECT_EQ(pairs.window_samples, c.pairs.window_samples);
  EXPECT_EQ(pairs.input, PairInput::commanded);
  EXPECT_EQ(split.validation, c.split.validation);
  std::filesystem::remove(path);
  std::filesystem::remove(stored);
}

TEST(TrainConfig, ErrorsNameTheFileAndTheKey) {
  auto error_of = [](const std::string& text) {
    const std::string path = write_text("bad.yaml", text);
    std::string msg;
    try {
      load_train_config(path);
    } catch (const InputError& e) {
      msg = e.what();
    }
    std::filesystem::remove(path);
    return msg.empty() ? msg : msg.substr(msg.find(": ") + 2);  // without the temporary path
  };
  EXPECT_EQ(error_of("data: {windows: [3], strid: 2}"), "data.strid: unknown key");
  EXPECT_EQ(error_of("data: {windows: [3], input: forces}"), "data.input: expected commanded or measured, got 'forces'");
  EXPECT_EQ(error_of("data: {windows: [0.5]}"), "data.windows: expected window lengths in samples (integers >= 1), got 0.500000");
  EXPECT_EQ(error_of("data: {stride: 2}"), "data.windows: required key is missing");
  EXPECT_EQ(error_of("data: {windows: [3], split: {validation: 0.6, test: 0.5}}"),
            "data.split.test: expected validation + test < 1, got 1.1");
  EXPECT_EQ(error_of("data: {windows: [3]}\nphysics: {gyro: true}"), "physics.gyro: unknown key");
  EXPECT_EQ(error_of("data: {windows: [3]}\nadam: {epochs: -1}"), "adam.epochs: expected an integer >= 0, got -1");
  EXPECT_EQ(error_of("network: {hidden_layers: 2}"), "data: required key is missing");
  EXPECT_EQ(error_of("data: {windows: [3]}\nbaseline: maybe"), "baseline: expected true or false, got 'maybe'");
}

TEST(TrainRun, TrainsWritesAndEvaluatesOnAnSrbDataset) {
  const dynamics::SrbModel srb(test_util::kirin_like_srb());
  const std::string data = test_util::tmp_path("srb_dataset.h5");
  test_util::write_srb_dataset(data, srb, 8, 5);
  const std::string cfg = write_text("run.yaml", kSmallConfig);
  const std::string out = test_util::tmp_path("run_model.h5");
  int reports = 0;
  const TrainRunResult r = run_training(load_train_config(cfg), data, srb.params(), out,
                                        [&](const std::string&, const HistoryRow&) { ++reports; });
  EXPECT_GT(reports, 0);
  ASSERT_TRUE(r.has_data_only);
  EXPECT_EQ(r.pinn.training.physics_weight, 1.0);
  EXPECT_EQ(r.data_only.training.physics_weight, 0.0);

  // Files beside the model: the data-only model, the loss curves, the metrics.
  const PinnModel pinn = PinnModel::load(out);
  const PinnModel data_only = PinnModel::load(data_only_path(out));
  std::ifstream csv(losses_csv_path(out));
  std::string header, line;
  std::getline(csv, header);
  EXPECT_EQ(header, "model,epoch,phase,lr,train_data,train_physics,train_total,val_data,val_physics,val_total,seconds,"
                    "val_rollout,val_force");
  int rows_pinn = 0, rows_data = 0;
  while (std::getline(csv, line)) (line.rfind("pinn,", 0) == 0 ? rows_pinn : rows_data)++;
  EXPECT_EQ(rows_pinn, static_cast<int>(r.pinn.training.history.size() / r.pinn.training.history_columns.size()));
  EXPECT_EQ(rows_data, static_cast<int>(r.data_only.training.history.size() / r.data_only.training.history_columns.size()));
  EXPECT_GE(rows_pinn, 21);
  std::ifstream mj(metrics_json_path(out));
  const auto metrics = nlohmann::json::parse(mj);
  EXPECT_EQ(metrics["instances"]["test"].get<int>() + metrics["instances"]["validation"].get<int>() +
                metrics["instances"]["train"].get<int>(),
            8);
  EXPECT_EQ(metrics["pinn"]["loss"]["val_total"].get<double>(), r.pinn.training.losses.val_total);
  EXPECT_EQ(metrics["nn_data_only"]["physics_weight"].get<double>(), 0.0);

  // Evaluation on all instances: the windows clear of the push of instance 0 are counted.
  PairSettings pairs;
  SplitSettings split;
  read_data_settings(pinn.file().training.config_yaml, out, pairs, split);
  EXPECT_EQ(pairs.window_samples, (std::vector<int>{1, 3}));
  const DatasetReader reader(data);
  std::vector<std::int64_t> all;
  for (const auto& s : reader.summaries()) all.push_back(s.index);
  const EvalResult e = evaluate_predictors(reader, all, pinn, data_only, pinn.file().srb, EvalSettings{});
  EXPECT_DOUBLE_EQ(e.T_s, 0.03);
  // 147 one-step starts of 150 samples per instance; 12 overlap the push [0.5, 0.6) s.
  EXPECT_EQ(e.one_step_count, 8 * 147 - 12);
  // 120 rollout starts (30 samples) per instance; 39 overlap the push.
  EXPECT_EQ(e.rollout_count, 8 * 120 - 39);
  ASSERT_EQ(e.rollout_by_step[4].size(), 10u);

  // On the windows aligned with the force changes (stride 3) the data is the SRB model with
  // the true payload and a constant force: one RK4 step of 0.03 s against 30 of 1 ms
  // (truncation ≈ 1e-7 m/s measured).
  EvalSettings aligned;
  aligned.stride = 3;
  const EvalResult a = evaluate_predictors(reader, all, pinn, data_only, pinn.file().srb, aligned);
  EXPECT_EQ(a.one_step_count, 8 * 49 - 4);
  EXPECT_EQ(a.rollout_count, 8 * 40 - 13);
  const StateErrors& t = a.one_step[4];
  const StateErrors& id = a.one_step[3];
  const StateErrors& nom = a.one_step[2];
  EXPECT_LT(t.position_m, 1e-7);
  EXPECT_LT(t.velocity_mps, 1e-6);
  EXPECT_LT(t.orientation_rad, 1e-6);
  EXPECT_LT(a.rollout[4].position_m, 1e-5);
  // 1.5 kg of identification error (≈ 4e-3 m/s per step), and no payload at all, show.
  EXPECT_GT(id.velocity_mps, 1e-3);
  EXPECT_GT(nom.velocity_mps, 10.0 * id.velocity_mps);
  // The SI state MSE is the mean squared error over the 12 components: (Σ RMSE² of the four
  // 3-vectors) / 12; the nominal model's error is mostly its velocity (and ω), so the MSE lies
  // between v²/12 and that plus the angular velocity's share.
  for (const StateErrors* s : {&t, &id, &nom}) {
    const double sum = s->position_m * s->position_m + s->orientation_rad * s->orientation_rad +
                       s->velocity_mps * s->velocity_mps + s->angular_velocity_radps * s->angular_velocity_radps;
    EXPECT_NEAR(s->state_mse_si, sum / 12.0, 1e-12 * (1.0 + sum));
  }
  EXPECT_LT(t.angular_velocity_radps, 1e-5);
  EXPECT_GT(nom.state_mse_si, 100.0 * t.state_mse_si);
  EXPECT_GE(nom.state_mse_si, nom.velocity_mps * nom.velocity_mps / 12.0);
  // Force response against srb_true (the reference: 0): the identified mass 1.5 kg off shows
  // in B's v rows (≈ 1.5 / (m + m_p) ≈ 1–2 %), the nominal model without the payload far more.
  EXPECT_EQ(a.force_response[4].v_rows, 0.0);
  EXPECT_EQ(a.force_response[4].w_rows, 0.0);
  EXPECT_GT(a.force_response[3].v_rows, 5e-3);
  EXPECT_LT(a.force_response[3].v_rows, 3e-2);
  EXPECT_GT(a.force_response[2].v_rows, 10.0 * a.force_response[3].v_rows);
  EXPECT_TRUE(std::isfinite(a.force_response[0].w_rows) && a.force_response[0].w_rows > 0.0);
  // Errors grow along the open-loop rollout.
  EXPECT_GT(a.rollout_by_step[2].back().position_m, 5.0 * a.rollout_by_step[2].front().position_m);
  for (const auto& v : {a.one_step[0], a.one_step[1], a.rollout[0], a.rollout[1]})
    EXPECT_TRUE(std::isfinite(v.position_m) && std::isfinite(v.orientation_rad) && std::isfinite(v.velocity_mps));

  for (const auto& p : {data, cfg, out, data_only_path(out), losses_csv_path(out), metrics_json_path(out)})
    std::filesystem::remove(p);
}

}  // namespace
