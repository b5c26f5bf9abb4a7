#include "pinn/train_run.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/text.hpp"
#include "common/yaml_util.hpp"

namespace pinnpc::pinn {

namespace {

std::string strip_h5(const std::string& path) {
  const std::string ext = ".h5";
  if (path.size() > ext.size() && path.compare(path.size() - ext.size(), ext.size(), ext) == 0)
    return path.substr(0, path.size() - ext.size());
  return path;
}

// The "expected …, got …" part of an error raised without a file.
std::string message_of(const InputError& e) {
  const std::string prefix = e.field().empty() ? "" : e.field() + ": ";
  return std::string(e.what()).substr(prefix.size());
}

void parse_data(const ConfigNode& data, PairSettings& pairs, SplitSettings& split) {
  if (data.has("windows")) {
    pairs.window_samples.clear();
    for (double v : data.get_doubles("windows")) {
      if (!(v >= 1.0 && v <= 1000.0 && std::floor(v) == v))
        data.fail("windows", "expected window lengths in samples (integers >= 1), got " + std::to_string(v));
      pairs.window_samples.push_back(static_cast<int>(v));
    }
    if (pairs.window_samples.empty()) data.fail("windows", "expected at least one window length, got none");
  }
  pairs.stride = data.get_int("stride", pairs.stride);
  if (pairs.stride < 1) data.fail("stride", "expected an integer >= 1, got " + std::to_string(pairs.stride));
  const std::string input = data.get_string("input", to_string(pairs.input));
  if (input == "commanded")
    pairs.input = PairInput::commanded;
  else if (input == "measured")
    pairs.input = PairInput::measured;
  else
    data.fail("input", "expected commanded or measured, got '" + input + "'");
  const std::string hold = data.get_string("hold", to_string(pairs.hold));
  if (hold == "mean")
    pairs.hold = PairHold::mean;
  else if (hold == "start")
    pairs.hold = PairHold::start;
  else
    data.fail("hold", "expected mean or start, got '" + hold + "'");
  pairs.exclude_pushes = data.get_bool("exclude_pushes", pairs.exclude_pushes);
  if (auto sp = data.child_opt("split")) {
    split.validation = sp->get_double("validation", split.validation);
    split.test = sp->get_double("test", split.test);
    split.seed = sp->get_int("seed", static_cast<int>(split.seed));
    split.train_payloads = sp->get_int("train_payloads", static_cast<int>(split.train_payloads));
    split.train_mass_max = sp->get_double("train_mass_max", split.train_mass_max);
    try {
      split.validate();
    } catch (const InputError& e) {
      throw InputError(data.file(), data.key_path(e.field()), message_of(e));
    }
    sp->finish();
  }
  data.finish();
}

void write_history_rows(std::ostringstream& csv, const std::string& name, const ModelFile& m) {
  const std::size_t cols = m.training.history_columns.size();
  csv.precision(10);
  for (std::size_t r = 0; cols && r < m.training.history.size() / cols; ++r) {
    csv << name;
    for (std::size_t c = 0; c < cols; ++c) {
      const double v = m.training.history[r * cols + c];
      csv << ',';
      if (std::isfinite(v)) csv << v;  // empty: not measured on this row (val_rollout, val_force)
    }
    csv << '\n';
  }
}

nlohmann::json summary(const ModelFile& m, const std::string& path) {
  const Losses& l = m.training.losses;
  return {{"file", path},
          {"physics_weight", m.training.physics_weight},
          {"payload_model", dynamics::to_string(m.payload.model)},
          {"form", model_form_name(m.form)},
          {"contact_inputs", m.contact_inputs},
          {"force_inputs", m.force_inputs},
          {"loss", {{"train_data", l.train_data}, {"train_physics", l.train_physics}, {"train_total", l.train_total},
                    {"val_data", l.val_data}, {"val_physics", l.val_physics}, {"val_total", l.val_total}}},
          {"epochs_adam", m.training.epochs_adam},
          {"iterations_lbfgs", m.training.iterations_lbfgs},
          {"best_epoch", m.training.best_epoch},
          {"seconds", m.training.seconds}};
}

}  // namespace

std::string data_only_path(const std::string& model_path) { return strip_h5(model_path) + ".data-only.h5"; }
std::string losses_csv_path(const std::string& model_path) { return strip_h5(model_path) + ".losses.csv"; }
std::string metrics_json_path(const std::string& model_path) { return strip_h5(model_path) + ".metrics.json"; }

TrainConfig load_train_config(const std::string& file) {
  const ConfigNode root = ConfigNode::load_file(file);
  TrainConfig c;
  c.file = file;
  c.trainer = read_trainer_settings(root);
  const ConfigNode data = root.child("data");
  if (!data.has("windows")) data.fail("windows", "required key is missing");
  parse_data(data, c.pairs, c.split);
  if (auto ph = root.child_opt("physics")) {
    c.gyroscopic = ph->get_bool("gyroscopic", c.gyroscopic);
    c.com_offset = ph->get_bool("com_offset", c.com_offset);
    const std::string pm = ph->get_string("payload_model", dynamics::to_string(c.payload_model));
    if (!dynamics::parse_payload_model(pm, c.payload_model))
      ph->fail("payload_model", "expected paper or composite, got '" + pm + "'");
    if (ph->has("payload_box")) {
      const auto box = ph->get_doubles("payload_box");
      if (box.size() != 3) ph->fail("payload_box", "expected 3 sizes [x, y, z] in m, got " + std::to_string(box.size()) + " values");
      for (int i = 0; i < 3; ++i) {
        if (!(std::isfinite(box[i]) && box[i] >= 0.0 && box[i] <= 10.0))
          ph->fail("payload_box", "expected sizes in [0, 10] m, got " + std::to_string(box[i]));
        c.payload_box(i) = box[i];
      }
    }
    ph->finish();
  }
  c.baseline = root.get_bool("baseline", c.baseline);
  root.finish();
  return c;
}

std::string to_yaml(const TrainConfig& c) {
  std::ostringstream y;
  y << to_yaml(c.trainer) << "data:\n  windows: [";
  for (std::size_t i = 0; i < c.pairs.window_samples.size(); ++i) y << (i ? ", " : "") << c.pairs.window_samples[i];
  y.precision(12);
  y << "]\n  stride: " << c.pairs.stride << "\n  input: " << to_string(c.pairs.input) << "\n  hold: "
    << to_string(c.pairs.hold) << "\n  exclude_pushes: " << (c.pairs.exclude_pushes ? "true" : "false")
    << "\n  split: {validation: " << c.split.validation << ", test: " << c.split.test << ", seed: " << c.split.seed
    << ", train_payloads: " << c.split.train_payloads
    << (c.split.train_mass_max > 0.0 ? ", train_mass_max: " + format_general(c.split.train_mass_max, 17) : std::string())
    << "}\nphysics: {gyroscopic: " << (c.gyroscopic ? "true" : "false")
    << ", com_offset: " << (c.com_offset ? "true" : "false") << ", payload_model: " << dynamics::to_string(c.payload_model)
    << ", payload_box: [" << c.payload_box.x() << ", " << c.payload_box.y() << ", " << c.payload_box.z()
    << "]}\nbaseline: " << (c.baseline ? "true" : "false")
    << "\n";
  return y.str();
}

void read_data_settings(const std::string& yaml, const std::string& source, PairSettings& pairs, SplitSettings& split) {
  const ConfigNode root = ConfigNode::from_string(yaml, source);
  parse_data(root.child("data"), pairs, split);
}

TrainRunResult run_training(const TrainConfig& config, const std::string& dataset, const dynamics::SrbParams& robot_srb,
                            const std::string& out_model,
                            const std::function<void(const std::string&, const HistoryRow&)>& progress) {
  const DatasetReader reader(dataset);
  const DatasetSplit split = split_instances(reader.summaries(), config.split);
  if (split.validation.empty())
    throw InputError(config.file, "data.split.validation",
                     "expected at least one validation instance, got none of " + std::to_string(reader.size()));
  const TrainingPairs train = read_pairs(reader, split.train, config.pairs);
  const TrainingPairs val = read_pairs(reader, split.validation, config.pairs);
  // The test split is never trained on, but it is the evaluation's (pinnpc eval-model): its
  // pairs are read and checked now, so that a bad test instance fails the training, not later.
  const TrainingPairs test = read_pairs(reader, split.test, config.pairs);
  if (train.size() == 0 || val.size() == 0)
    throw InputError(dataset, "", "expected training and validation pairs, got " + std::to_string(train.size()) +
                                      " and " + std::to_string(val.size()));

  dynamics::SrbParams srb = robot_srb;
  srb.gyroscopic = config.gyroscopic;
  if (!config.com_offset) srb.com_B.setZero();
  TrainConfig cfg = config;
  cfg.trainer.payload.model = config.payload_model;
  cfg.trainer.payload.inertia_per_kg = dynamics::box_inertia_per_kg(config.payload_box);

  TrainRunResult res;
  auto report = [&](const std::string& name) {
    return [&progress, name](const HistoryRow& r) {
      if (progress) progress(name, r);
    };
  };
  res.pinn = train_pinn(train, val, srb, cfg.trainer, dataset, report("pinn"));
  res.pinn.training.config_yaml = to_yaml(config);
  if (config.baseline) {
    TrainConfig c0 = cfg;
    c0.trainer.physics_weight = 0.0;
    c0.baseline = false;
    res.data_only = train_pinn(train, val, srb, c0.trainer, dataset, report("nn_data_only"));
    res.data_only.training.config_yaml = to_yaml(c0);
    res.has_data_only = true;
  }

  std::ostringstream csv;
  csv << "model";
  for (const auto& c : history_columns()) csv << ',' << c;
  csv << '\n';
  write_history_rows(csv, "pinn", res.pinn);
  if (res.has_data_only) write_history_rows(csv, "nn_data_only", res.data_only);

  nlohmann::json j;
  j["config"] = config.file;
  j["dataset"] = dataset;
  j["instances"] = {{"train", split.train.size()}, {"validation", split.validation.size()}, {"test", split.test.size()}};
  j["pairs"] = {{"train", train.size()}, {"validation", val.size()}, {"test", test.size()}};
  j["pinn"] = summary(res.pinn, out_model);
  if (res.has_data_only) j["nn_data_only"] = summary(res.data_only, data_only_path(out_model));
  j["losses_csv"] = losses_csv_path(out_model);
  res.metrics = j;
  // Every output or none (a full disk leaves none of them).
  const std::string metrics_text = j.dump(2) + "\n", csv_text = csv.str();
  std::vector<std::pair<std::filesystem::path, FileWriter>> files;
  files.emplace_back(out_model, [&](const std::filesystem::path& tmp) { write_model_to(tmp.string(), res.pinn); });
  if (res.has_data_only)
    files.emplace_back(data_only_path(out_model),
                       [&](const std::filesystem::path& tmp) { write_model_to(tmp.string(), res.data_only); });
  files.emplace_back(losses_csv_path(out_model), text_writer(csv_text));
  files.emplace_back(metrics_json_path(out_model), text_writer(metrics_text));
  write_files_atomic_with(files);
  return res;
}

}  // namespace pinnpc::pinn
