// pinnpc reproduce | reproduce merge — the paper's experiments as one resumable, shardable
// campaign and its report (docs/reproduce.md).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "experiments/campaigns/process.hpp"
#include "experiments/campaigns/reproduce.hpp"

namespace pinnpc::cli {

namespace {

namespace fs = std::filesystem;

// A file of the checkout, as given or under the source tree this was built from.
std::string repo_file(const std::string& path) { return checkout_file(path, PINNPC_SOURCE_DIR); }

experiments::ReportTools report_tools(const std::string& python, bool no_progress) {
  experiments::ReportTools t;
  t.python = python;
  t.script = repo_file("scripts/reproduce_report.py");
  t.command = experiments::command_line(invocation());
  t.progress = !no_progress;
  return t;
}

}  // namespace

void add_reproduce_commands(CLI::App& app) {
  auto* sub = app.add_subcommand("reproduce", "Run the paper's experiments (a campaign file) and write the report to --out");
  auto opts = std::make_shared<experiments::ReproduceOptions>();
  auto config = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>("0/1");
  auto quick = std::make_shared<bool>(false);
  auto python = std::make_shared<std::string>("/usr/bin/python3");
  auto no_progress = std::make_shared<bool>(false);
  sub->add_flag("--quick", *quick, "the CI-sized campaign, configs/reproduce/quick.yaml");
  sub->add_option("--config", *config, "campaign file (default configs/reproduce/paper.yaml; docs/reproduce.md)");
  sub->add_option("--out", *out, "output directory (runs/, figures/, report.md, report.html, metrics.json, video/)");
  opts->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sub->add_option("--jobs", opts->jobs, "runs at a time (default: the hardware's concurrency)");
  sub->add_option("--shard", *shard, "run runs i, i+n, i+2n, ... of the plan (i/n, 0 <= i < n, default 0/1)");
  sub->add_flag("--retrain", opts->retrain, "generate the dataset and train the PINN first (the campaign's retrain configs)");
  sub->add_option("--seeds", opts->seeds,
                  "runs per controller x case, seed K with the PINN STEM-seedK.h5 and scenario seed + K - 1 (default 1)");
  sub->add_option("--model", opts->model,
                  "PINN model for " + experiments::controller_name(experiments::ControllerId::opi_pinnpc) +
                      " controllers that name none (default: the robot map's pinn, else models/pinn/kirin-default.h5)");
  sub->add_option("--python", *python, "Python 3 with matplotlib and h5py for the report (default /usr/bin/python3)");
  sub->add_flag("--no-progress", *no_progress, "no progress line on stderr");
  auto* merge = sub->add_subcommand("merge", "Merge the runs of shard folders into --out and write the report");
  auto merge_opts = std::make_shared<experiments::MergeOptions>();
  auto merge_out = std::make_shared<std::string>();
  auto shard_dirs = std::make_shared<std::vector<std::string>>();
  merge->add_option("--out", *merge_out, "output directory")->required();
  merge->add_option("shards", *shard_dirs, "the shards' --out folders (none: --out holds every run already)");
  merge->add_option("--python", *python, "Python 3 with matplotlib and h5py for the report (default /usr/bin/python3)");
  sub->require_subcommand(0, 1);
  set_command(merge, [=] {
    experiments::MergeOptions o = *merge_opts;
    o.out = *merge_out;
    for (const std::string& d : *shard_dirs) o.shards.emplace_back(d);
    o.tools = report_tools(*python, true);
    return experiments::merge_campaign(o);
  });
  set_command(sub, [=] {
    if (merge->parsed()) return current_exit_code();
    if (out->empty()) throw InputError("", "--out", "expected an output directory, got none");
    if (*quick && !config->empty())
      throw InputError("", "--config", "expected either --quick or --config, got both");
    experiments::ReproduceOptions o = *opts;
    o.config = repo_file(*quick ? "configs/reproduce/quick.yaml" : config->empty() ? "configs/reproduce/paper.yaml" : *config);
    o.out = *out;
    o.shard = parse_shard(*shard);
    o.default_model = repo_file("models/pinn/kirin-default.h5");
    o.pinnpc = experiments::self_executable();
#ifdef PINNPC_HAVE_TRAINER
    o.trainer_available = true;
#endif
    o.tools = report_tools(*python, *no_progress);
    return experiments::reproduce(o);
  });
}

}  // namespace pinnpc::cli
