// pinnpc datagen | data merge | data check — the PINN's training dataset (docs/data.md).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "dynamics/srb_params.hpp"
#include "experiments/datagen/datagen.hpp"

namespace pinnpc::cli {

namespace {

void add_datagen(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "datagen", "Generate the training dataset (HDF5) of a datagen config; metrics JSON beside it");
  auto config = std::make_shared<std::string>();
  auto opts = std::make_shared<experiments::DatagenOptions>();
  auto shard = std::make_shared<std::string>("0/1");
  auto no_progress = std::make_shared<bool>(false);
  sub->add_option("--config", *config, "datagen config (YAML, see docs/data.md)")->required();
  sub->add_option("--out", opts->out, "dataset file to write (.h5)")->required();
  sub->add_option("--threads", opts->threads, "worker threads (default: the hardware's concurrency)");
  sub->add_option("--shard", *shard, "do instances i, i+n, i+2n, ... of the config (i/n, default 0/1)");
  sub->add_option("--metrics", opts->metrics_out, "metrics JSON to write (default: OUT with .metrics.json)");
  sub->add_flag("--no-progress", *no_progress, "no progress bar or lines on stderr");
  set_command(sub, [=] {
    const experiments::DatagenConfig c = experiments::load_datagen_config(*config);
    experiments::DatagenOptions o = *opts;
    o.shard = parse_shard(*shard);
    o.progress = !*no_progress;
    const experiments::DatagenResult r = experiments::generate_dataset(c, o);
    std::printf("datagen: %lld instances (%lld fallen attempts replaced) in %.1f s, %d threads, %.1fx real time per instance (median)\n",
                static_cast<long long>(r.instances), static_cast<long long>(r.replaced), r.wall_time_s,
                r.metrics["threads"].get<int>(), r.metrics["instance_realtime_factor"]["median"].get<double>());
    std::printf("datagen: wrote %s and %s\n", o.out.c_str(), experiments::metrics_path(o.out, o.metrics_out).c_str());
    return 0;
  });
}

void add_data_merge(CLI::App* data) {
  auto* sub = data->add_subcommand("merge", "Merge the shards of one datagen run into one dataset");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto metrics = std::make_shared<std::string>();
  sub->add_option("inputs", *inputs, "shard files (.h5) of one run")->required();
  sub->add_option("--out", *out, "merged dataset file to write (.h5)")->required();
  sub->add_option("--metrics", *metrics, "metrics JSON to write (default: OUT with .metrics.json)");
  set_command(sub, [=] {
    const auto j = experiments::merge_datasets(*inputs, *out, *metrics);
    std::printf("data merge: %zu files, %lld instances → %s\n", inputs->size(),
                static_cast<long long>(j["instances"].get<std::int64_t>()), out->c_str());
    return 0;
  });
}

void add_data_check(CLI::App* data) {
  auto* sub = data->add_subcommand(
      "check", "How well the SRB model explains the dataset's training pairs (per input source, hold, T)");
  auto dataset = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto windows = std::make_shared<std::vector<int>>(std::vector<int>{1, 3});
  auto gyroscopic = std::make_shared<bool>(false);
  auto robot = std::make_shared<std::string>();
  auto box = std::make_shared<std::vector<double>>();
  sub->add_option("dataset", *dataset, "dataset file (.h5)")->required();
  sub->add_option("--out", *out, "output directory (metrics.json)")->required();
  sub->add_option("--windows", *windows, "window lengths in samples (default 1 3)");
  sub->add_flag("--gyroscopic", *gyroscopic, "SRB model with the gyroscopic term (default: the paper's, without)");
  sub->add_option("--robot", *robot, "robot MJCF for the nominal parameters (default: the dataset's)");
  sub->add_option("--payload-box", *box,
                  "X Y Z (m): the composite model (robot + payload as one body, the payload a solid box of this "
                  "size with the identified mass) instead of the paper's")
      ->expected(3);
  set_command(sub, [=] {
    dynamics::PayloadPhysics payload;
    if (!box->empty()) {
      for (double v : *box)
        if (!(std::isfinite(v) && v >= 0.0))
          throw InputError("", "--payload-box", "expected three sizes >= 0 m, got " + std::to_string(v));
      payload.model = dynamics::PayloadModel::composite;
      payload.inertia_per_kg = dynamics::box_inertia_per_kg(Vec3((*box)[0], (*box)[1], (*box)[2]));
    }
    const auto j = experiments::check_dataset(*dataset, *out, *windows, *gyroscopic, *robot, payload);
    std::printf("data check: %s, %lld instances, model %s (payload %s); RMS error of the prediction | RMS change\n",
                dataset->c_str(), static_cast<long long>(j["instances"].get<std::int64_t>()),
                j["model"].get<std::string>().c_str(), j["payload_model"].get<std::string>().c_str());
    std::printf("  %-6s %-9s %-5s %8s %21s %21s\n", "T (s)", "input", "hold", "pairs", "v (m/s)", "omega (rad/s)");
    for (const auto& r : j["results"])
      std::printf("  %-6.2f %-9s %-5s %8lld %10.4f | %8.4f %10.4f | %8.4f\n", r["T_s"].get<double>(),
                  r["input"].get<std::string>().c_str(), r["hold"].get<std::string>().c_str(),
                  static_cast<long long>(r["pairs"].get<std::int64_t>()), r["rms_error"]["v_mps"].get<double>(),
                  r["rms_change"]["v_mps"].get<double>(), r["rms_error"]["omega_radps"].get<double>(),
                  r["rms_change"]["omega_radps"].get<double>());
    std::printf("data check: wrote %s/metrics.json\n", out->c_str());
    return 0;
  });
}

}  // namespace

void add_data_commands(CLI::App& app) {
  add_datagen(app);
  auto* data = app.add_subcommand("data", "Dataset tools: merge shards, check pairs against the SRB model");
  data->require_subcommand(1);
  add_data_merge(data);
  add_data_check(data);
}

}  // namespace pinnpc::cli
