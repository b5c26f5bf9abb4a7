#pragma once
// The runs of a campaign (docs/reproduce.md "Runs and resuming"): each job is a child process
// of the same binary (`pinnpc sim` or `pinnpc identify` on the job's scenario.yaml), N at a
// time, with a progress line and ETA on stderr. A run is written to a hidden temporary folder
// beside DIR/runs/NAME and renamed to it when the child succeeded, so DIR/runs/NAME is either
// absent or complete: an interrupted campaign resumes by running what is missing. A finished run
// is kept when its scenario.yaml is the one the campaign now generates (and its outputs exist);
// otherwise it is stale and run again. A failed run's folder is kept as DIR/runs/…/.CASE.failed.
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/campaign.hpp"

namespace pinnpc::experiments {

enum class RunState { done, stale, missing };

// Whether DIR/runs/NAME holds the finished job: scenario.yaml equal to the job's, metrics.json,
// and log.csv (sim) or identification.csv (identify), and video.mp4 for the video run.
RunState run_state(const std::filesystem::path& out, const CampaignJob& job);

// The folder of a job's run, DIR/runs/NAME.
std::filesystem::path run_dir(const std::filesystem::path& out, const CampaignJob& job);

// Hidden siblings of a run folder RUN = …/CASE: a fresh temporary folder name (".CASE.tmpNNN",
// not created) and the kept folder of its last failure (".CASE.failed").
std::filesystem::path run_temp_dir(const std::filesystem::path& run);
std::filesystem::path run_failed_dir(const std::filesystem::path& run);

// The command of a job, writing into `dir`: pinnpc sim --scenario DIR/scenario.yaml --out DIR
// --log-rate R [--video DIR/video.mp4] | pinnpc identify --scenario DIR/scenario.yaml --out DIR.
std::vector<std::string> job_command(const std::string& pinnpc, const CampaignJob& job,
                                     const std::filesystem::path& dir, double log_rate_hz);

struct RunJobsOptions {
  std::filesystem::path out;   // DIR
  std::string pinnpc;          // the binary the jobs run (normally this one)
  int jobs = 1;                // children at a time, ≥ 1
  double log_rate_hz = 50.0;   // log.csv rate of the sim runs
  bool progress = true;        // the progress line on stderr
  std::string label = "reproduce";  // the command's name on its stderr lines (reproduce | trials)
};

struct RunJobsResult {
  int kept = 0, stale = 0, ran = 0;  // finished runs kept; stale runs redone; runs done now (stale included)
  std::vector<std::string> failed;   // "NAME: exit code N: LAST LINE" of each failed run
  double wall_time_s = 0.0;
};

// Runs the jobs that are not done (the video run first, then in the given order) and prints
// "LABEL: N runs (…): K finished runs kept in DIR/runs, M to run on J jobs" first.
// A failed run does not stop the others; its message is in the result.
RunJobsResult run_jobs(const std::vector<CampaignJob>& jobs, const RunJobsOptions& options);

}  // namespace pinnpc::experiments
