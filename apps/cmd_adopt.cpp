// pinnpc adopt — a new robot from its MJCF: measured, calibrated, learned, tuned, evaluated, its
// results written into its robot map (docs/adopt.md).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "experiments/adopt/adopt.hpp"
#include "experiments/campaigns/process.hpp"

namespace pinnpc::cli {

namespace {

namespace fs = std::filesystem;

// A file of the checkout: as given if it exists from the working directory, else under the
// source tree this binary was built from.
std::string source_file(const std::string& path) {
  if (fs::exists(path)) return path;
  const fs::path in_source = fs::path(PINNPC_SOURCE_DIR) / path;
  return fs::exists(in_source) ? in_source.string() : path;
}

}  // namespace

void add_adopt_commands(CLI::App& app) {
  auto* sub = app.add_subcommand(
      "adopt", "Adopt a robot: measure, calibrate, generate data, train, tune and evaluate; results into its robot map");
  auto opts = std::make_shared<experiments::AdoptOptions>();
  auto out = std::make_shared<std::string>();
  auto shard = std::make_shared<std::string>("0/1");
  auto budget = std::make_shared<int>(0);
  auto no_progress = std::make_shared<bool>(false);
  auto no_video = std::make_shared<bool>(false);
  sub->add_option("--robot", opts->robot, "the robot's MJCF (its map <stem>.robot.yaml beside it is written)")->required();
  sub->add_option("--out", *out, "output directory (stages' files, runs/, metrics.json, report.md, report.html)");
  opts->jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  sub->add_option("--jobs", opts->jobs, "runs (and datagen threads) at a time (default: the hardware's concurrency)");
  sub->add_option("--budget", *budget, "tuning evaluations per controller (default 12; --quick 3)");
  sub->add_flag("--quick", opts->quick, "a small dataset, 60 epochs, budget 3, trots of 6 s");
  sub->add_option("--seeds", opts->seeds,
                  "evaluation seeds: seed K >= 2 trains the chosen PINN recipe with seed K and evaluates every "
                  "controller with kf and scenario seed K (default 1; docs/adopt.md \"Seeds\")");
  sub->add_option("--shard", *shard, "tune and evaluate controllers i, i+n, ... only (i/n; docs/adopt.md)");
  sub->add_option("--stop-after", opts->stop_after, "the last stage to run (survey, calibrate, bound, data, train, tune, evaluate)");
  sub->add_option("--python", opts->python, "Python 3 with matplotlib for the report (default /usr/bin/python3)");
  sub->add_flag("--no-video", *no_video, "no video in the report");
  sub->add_flag("--no-progress", *no_progress, "no progress lines on stderr");
  set_command(sub, [=] {
    if (out->empty()) throw InputError("", "--out", "expected an output directory, got none");
    experiments::AdoptOptions o = *opts;
    o.out = *out;
    o.budget = *budget > 0 ? *budget : (o.quick ? 3 : 12);
    if (*budget < 0) throw InputError("", "--budget", "expected a number of evaluations >= 1, got " + std::to_string(*budget));
    o.shard = parse_shard(*shard);
    o.pinnpc = experiments::self_executable();
#ifdef PINNPC_HAVE_TRAINER
    o.trainer_available = true;
#endif
    o.report_script = source_file("scripts/adopt_report.py");
    o.command = experiments::command_line(invocation());
    o.progress = !*no_progress;
    o.video = !*no_video;
    return experiments::adopt(o);
  });
}

}  // namespace pinnpc::cli
