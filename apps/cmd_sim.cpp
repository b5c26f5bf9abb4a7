// pinnpc sim — run one scenario: simulator + controller, log.csv and metrics.json, optionally
// an MP4 video of the run (--video, docs/outputs.md "Video").
#include <cstdio>
#include <filesystem>

#include "apps/commands.hpp"
#include "common/file_util.hpp"
#include "experiments/scenario/metrics.hpp"
#include "experiments/scenario/runner.hpp"
#include "experiments/scenario/scenario.hpp"

namespace pinnpc::cli {

void add_sim_commands(CLI::App& app) {
  auto* sub = app.add_subcommand("sim", "Run a scenario (YAML) and write log.csv and metrics.json to --out");
  auto scenario = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto opts = std::make_shared<experiments::RunOptions>();
  sub->add_option("--scenario", *scenario, "scenario file (see docs/scenarios.md)")->required();
  sub->add_option("--out", *out, "output directory")->required();
  sub->add_option("--log-rate", opts->log_rate_hz, "log.csv rows per second (≤ 1000)");
  sub->add_option("--video", opts->video_path,
                  "also render the run to this MP4 (H.264, 640x360, 30 fps of simulated time; needs ffmpeg and EGL)");
  sub->add_option("--record-qps", opts->record_qps_path,
                  "also write every QP the MPC solves to this HDF5 file (cmpc, opi-pinnpc, l1-mpc; docs/mpc.md)");
  set_command(sub, [=] {
    const experiments::Scenario sc = experiments::load_scenario(*scenario);
    OutputCheck check;
    check.input("--scenario", *scenario).input("robot", sc.robot).dir("--out", *out, {"log.csv", "metrics.json"});
    if (!opts->video_path.empty()) check.file("--video", opts->video_path);
    if (!opts->record_qps_path.empty()) check.file("--record-qps", opts->record_qps_path);
    check.check();
    experiments::RunOptions o = *opts;
    o.out_dir = *out;
    const experiments::RunResult r = experiments::run_scenario(sc, o);
    std::printf("sim: %s, %s: fell %s, rmse position %.4f m, orientation %.4f rad, %.1fx real time\n",
                sc.file.c_str(), sc.controller.name.c_str(), r.fell ? "yes" : "no",
                r.metrics["rmse_position_m"].get<double>(), r.metrics["rmse_orientation_rad"].get<double>(),
                r.metrics["realtime_factor"].get<double>());
    std::printf("sim: wrote %s/log.csv and %s/metrics.json\n", out->c_str(), out->c_str());
    const std::string warning = experiments::motor_saturation_warning(r.metrics);
    if (!warning.empty()) std::fprintf(stderr, "sim: %s\n", warning.c_str());
    if (!o.record_qps_path.empty())
      std::printf("sim: wrote %s (%d QPs)\n", o.record_qps_path.c_str(), r.metrics["qp_log"]["solves"].get<int>());
    if (!o.video_path.empty())
      std::printf("sim: wrote %s (%ld frames)\n", o.video_path.c_str(), r.metrics["video"]["frames"].get<long>());
    return 0;
  });
}

}  // namespace pinnpc::cli
