// pinnpc trials — a seeded randomized campaign of pinnpc sim runs (docs/trials.md).
#include <algorithm>
#include <memory>
#include <string>
#include <thread>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "experiments/campaigns/process.hpp"
#include "experiments/campaigns/trials.hpp"

namespace pinnpc::cli {

void add_trials_commands(CLI::App& app) {
  auto* sub = app.add_subcommand("trials", "Run a seeded randomized campaign (a trials config) and write trials.csv and metrics.json to --out");
  auto opts = std::make_shared<experiments::TrialsOptions>();
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>("0/1");
  auto no_progress = std::make_shared<bool>(false);
  sub->add_option("--config", *config, "trials config (docs/trials.md)");
  sub->add_option("--out", *out, "output directory (runs/, trials.csv, metrics.json)");
  opts->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sub->add_option("--jobs", opts->jobs, "runs at a time (default: the hardware's concurrency)");
  sub->add_option("--shard", *shard, "run trials i, i+n, i+2n, ... (i/n, 0 <= i < n, default 0/1)");
  sub->add_flag("--no-progress", *no_progress, "no progress line on stderr");
  set_command(sub, [=] {
    if (config->empty()) throw InputError("", "--config", "expected a trials config file, got none");
    if (out->empty()) throw InputError("", "--out", "expected an output directory, got none");
    experiments::TrialsOptions o = *opts;
    o.config = *config;
    o.out = *out;
    o.shard = parse_shard(*shard);
    o.pinnpc = experiments::self_executable();
    o.progress = !*no_progress;
    return experiments::run_trials(o);
  });
}

}  // namespace pinnpc::cli
