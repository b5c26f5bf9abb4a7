#pragma once
// `pinnpc train`: a training config (configs/pinn/*.yaml, docs/pinn.md) applied to a dataset
// (pinn/dataset.hpp): pairs of the training and validation instances, the PINN and, if asked,
// the same network trained without the physics loss (the `nn_data_only` baseline), written
// as model files with their loss curves (CSV) and a metrics JSON. Library pinnpc_trainer
// (this header does not include torch).
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/srb_params.hpp"
#include "pinn/dataset.hpp"
#include "pinn/trainer.hpp"

namespace pinnpc::pinn {

struct TrainConfig {
  std::string file;             // the config file it was read from
  TrainerSettings trainer;      // network, loss, adam, lbfgs, seed, threads, log_every
  PairSettings pairs;           // data.windows, data.stride, data.input, data.hold, data.exclude_pushes
  SplitSettings split;          // data.split: the dataset's split by payload (test never trained on)
  bool gyroscopic = false;      // physics.gyroscopic: −ω × I_W ω in the physics loss (paper: false)
  bool com_offset = true;       // physics.com_offset: the robot's CoM offset in the physics (false: base origin = CoM)
  // physics.payload_model: paper (the paper's SRB; payload inertia neglected) | composite
  // (robot + payload as one rigid body); physics.payload_box: m, the payload's size, whose
  // solid-box inertia per kg scales with the identified mass (composite; [0, 0, 0]: point mass).
  dynamics::PayloadModel payload_model = dynamics::PayloadModel::paper;
  Vec3 payload_box = Vec3::Zero();
  bool baseline = true;         // also train the data-only network (physics_weight 0)
};

// Reads and validates a training config; throws InputError(file, "<dotted key>", …) for a
// bad value or an unknown key.
TrainConfig load_train_config(const std::string& file);
// The whole config as YAML (stored in the model files; eval-model reads data.* back from it).
std::string to_yaml(const TrainConfig& c);
// data.* of a stored config (model file attribute training/config_yaml). Throws InputError(source, …).
void read_data_settings(const std::string& yaml, const std::string& source, PairSettings& pairs, SplitSettings& split);

// The data-only model's path for a model path: "M.h5" → "M.data-only.h5".
std::string data_only_path(const std::string& model_path);
// The loss curves' and metrics' paths beside a model: "M.losses.csv", "M.metrics.json".
std::string losses_csv_path(const std::string& model_path);
std::string metrics_json_path(const std::string& model_path);

struct TrainRunResult {
  ModelFile pinn;
  bool has_data_only = false;
  ModelFile data_only;
  nlohmann::json metrics;  // what metrics_json_path(out) holds
};

// Trains on `dataset` with `robot_srb` (the robot's nominal SRB parameters; the config's
// physics options are applied to them) and writes, atomically: `out_model`, its data-only
// sibling (if config.baseline), the loss curves CSV and the metrics JSON. `progress`
// receives each reported history row with the name of the network ("pinn" | "nn_data_only").
TrainRunResult run_training(const TrainConfig& config, const std::string& dataset, const dynamics::SrbParams& robot_srb,
                            const std::string& out_model,
                            const std::function<void(const std::string&, const HistoryRow&)>& progress = {});

}  // namespace pinnpc::pinn
