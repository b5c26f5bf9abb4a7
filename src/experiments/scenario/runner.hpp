#pragma once
// The scenario runner: simulator + controller at 1 kHz, scenario events, logging and
// the metrics of docs/design.md ("metrics.json of pinnpc sim").
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "closed_loop/loop.hpp"
#include "experiments/scenario/scenario.hpp"
#include "sim/video_recorder.hpp"

namespace pinnpc::experiments {

struct RunOptions {
  std::string out_dir;          // where log.csv and metrics.json go; empty: write nothing
  double log_rate_hz = 200.0;   // rows per second in log.csv (≤ 1000, the control rate)
  // When the run counts as a fall; its reference_height_m is replaced by the scenario's
  // reference.height (the defaults: below half the reference height, |roll| or |pitch| > 0.8 rad).
  closed_loop::FallCriteria fall;
  // Where the run's video goes (an .mp4; docs/outputs.md "Video"); empty: no video, and the
  // loop runs exactly as without this option (one test of an empty pointer per tick).
  std::string video_path;
  sim::VideoSettings video;     // camera, size, fps, quality of the video
  // Where the MPC's QPs go (mpc/qp_log.hpp, HDF5; docs/mpc.md "Closed-loop QP log"); empty:
  // none. Only for a controller with an MPC (cmpc, opi-pinnpc, l1-mpc; InputError otherwise).
  // Recording copies each QP's data in the MPC step (it allocates as the log grows).
  std::string record_qps_path;
  void validate() const;
};

// The columns of a run's log (log.csv, docs/outputs.md): t, tracking, the truth state, its
// reference, the efforts, commanded and true foot forces, contacts, planned stance, the payload
// estimate and truth, the MPC's time, the estimator's position and velocity, the true offset.
inline constexpr int kLogColumns = 1 + 1 + 12 + 12 + 12 + 12 + 12 + 4 + 4 + 1 + 3 + 1 + 1 + 6 + 3;
using LogRow = std::array<double, kLogColumns>;
// The names of the kLogColumns columns, in order (log.csv's header).
const std::vector<std::string>& log_columns();

struct RunResult {
  nlohmann::json metrics;       // what metrics.json holds
  // The log in memory: the rows log.csv holds (one per 1 / RunOptions::log_rate_hz of simulated
  // time, full double precision; log.csv prints them with 9 significant digits), also when
  // nothing is written (out_dir empty: the Python package's pinnpc.run, docs/python.md).
  std::vector<LogRow> log;
  bool fell = false;
  double sim_time = 0.0;        // s simulated
  double wall_time = 0.0;       // s of wall clock for the loop
};

// Runs the scenario; writes OUT/log.csv and OUT/metrics.json (each atomically) when
// options.out_dir is set. Throws InputError for an unusable scenario (before any write).
// With options.video_path: the recorder is made before the loop (so that a missing ffmpeg or
// EGL fails before the run, std::runtime_error, nothing written), records a frame at the
// ticks it is due (sim::VideoRecorder, after the controller's step: never inside it), and
// the video is complete before log.csv and metrics.json are written; metrics.json then also
// has a `video` block (frames, size, fps, timings, file size).
RunResult run_scenario(const Scenario& scenario, const RunOptions& options);

}  // namespace pinnpc::experiments
