#pragma once
// The runs of a campaign (docs/reproduce.md "Runs and resuming"): each job is a child process
// of the same binary (`pinnpc sim` or `pinnpc identify` on the job's scenario.yaml), N at a
// time, with a progress line and ETA on stderr. A run is written to a hidden temporary folder
// beside DIR/runs/NAME and renamed to it when the child succeeded, so DIR/runs/NAME is either
// absent or complete: an interrupted campaign resumes by running what is missing. A finished run
// is kept when its scenario.yaml is the one the campaign now generates (and its outputs exist);
// otherwise it is stale and run again. A failed run's folder is kept as DIR/runs/…/.CASE.failed.
// One campaign at a time writes DIR (lock_campaign_folder); a child run never outlives the
// campaign (experiments/campaigns/process.hpp) and an interrupted campaign removes its temporary folders
// (common/interrupt.hpp); the next one removes those a killed campaign left.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/file_util.hpp"

#include "experiments/campaigns/campaign.hpp"

namespace pinnpc::experiments {

// done: the finished job; stale: another job's run (its scenario.yaml differs); incomplete: the
// job's scenario but an output missing or unreadable; missing: no run.
enum class RunState { done, stale, incomplete, missing };

// Whether DIR/runs/NAME holds the finished job: scenario.yaml equal to the job's, metrics.json
// holding a JSON object, a non-empty log.csv (sim) or identification.csv (identify), and
// video.mp4 for the video run. `problem` (if given) receives what is wrong, e.g. "no log.csv".
RunState run_state(const std::filesystem::path& out, const CampaignJob& job, std::string* problem = nullptr);

// The folder DIR of a campaign of kind `kind` ("reproduce" | "trials"), locked for the life of
// the returned object (common/file_util.hpp DirLock). Throws InputError(DIR, "--out", …) if DIR
// holds the other kind's campaign (campaign.yaml | trials.yaml), std::runtime_error if another
// pinnpc run holds the lock.
std::unique_ptr<DirLock> lock_campaign_folder(const std::filesystem::path& out, const std::string& kind);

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

// Removes the temporary folders a killed campaign left in DIR/runs (call it under
// lock_campaign_folder), then runs the jobs that are not done (the video run first, then in the
// given order; none once interrupted) and prints
// "LABEL: N runs (…): K finished runs kept in DIR/runs, M to run on J jobs" first.
// A failed run does not stop the others; its message is in the result.
RunJobsResult run_jobs(const std::vector<CampaignJob>& jobs, const RunJobsOptions& options);

}  // namespace pinnpc::experiments
