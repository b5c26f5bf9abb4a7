#include "experiments/campaigns/runs.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <signal.h>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/interrupt.hpp"
#include "common/progress.hpp"
#include "common/text.hpp"
#include "experiments/campaigns/process.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

namespace {

fs::path hidden_sibling(const fs::path& run, const std::string& suffix) {
  std::string name(1, '.');
  name.append(run.filename().string()).append(suffix);
  return run.parent_path() / name;
}

// Runs one job into a temporary folder and renames it to its run folder; returns "" or the
// failure's message. An interrupted run leaves nothing (the interrupt cleanup ends the process).
std::string run_one(const CampaignJob& job, const RunJobsOptions& o) {
  const fs::path final_dir = run_dir(o.out, job);
  ensure_dir(final_dir.parent_path());
  const fs::path tmp = run_temp_dir(final_dir);
  const TempPathGuard guard(tmp);
  std::error_code ec;
  try {
    fs::create_directory(tmp);
    write_file_atomic(tmp / "scenario.yaml", job.scenario_yaml);
    const ProcessResult r = run_process(job_command(o.pinnpc, job, tmp, o.log_rate_hz), tmp / "pinnpc.log");
    const int sig = r.signaled ? r.exit_code - 128 : 0;
    if (interrupted() || sig == SIGINT || sig == SIGTERM || sig == SIGHUP) {
      fs::remove_all(tmp, ec);
      return job.name + ": interrupted";
    }
    if (!r.ok()) {
      const fs::path failed = run_failed_dir(final_dir);
      fs::remove_all(failed, ec);
      fs::rename(tmp, failed);
      return job.name + ": " + (r.signaled ? "ended by signal " + std::to_string(sig)
                                           : "exit code " + std::to_string(r.exit_code)) +
             ": " + last_line(failed / "pinnpc.log") + " (its folder: " + failed.string() + ")";
    }
    fs::remove_all(final_dir, ec);
    fs::rename(tmp, final_dir);
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
  fs::remove_all(run_failed_dir(final_dir), ec);
  return "";
}

// Removes the temporary folders (".CASE.tmp…") a killed campaign left under DIR/runs.
void remove_stale_temporaries(const fs::path& out) {
  std::error_code ec;
  std::vector<fs::path> stale;
  fs::recursive_directory_iterator it(out / "runs", ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() > 1 && name[0] == '.' && name.find(".tmp") != std::string::npos) {
      stale.push_back(it->path());
      it.disable_recursion_pending();
    } else if (it.depth() >= 2) {
      it.disable_recursion_pending();  // inside a run folder
    }
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

}  // namespace

fs::path run_dir(const fs::path& out, const CampaignJob& job) { return out / "runs" / job.name; }

fs::path run_temp_dir(const fs::path& run) {
  return hidden_sibling(run, temp_sibling(fs::path("x")).string().substr(1));
}

fs::path run_failed_dir(const fs::path& run) { return hidden_sibling(run, ".failed"); }

RunState run_state(const fs::path& out, const CampaignJob& job, std::string* problem) {
  const fs::path dir = run_dir(out, job);
  const auto is = [&](RunState s, const std::string& why) {
    if (problem) *problem = why;
    return s;
  };
  if (!fs::exists(dir / "scenario.yaml")) return is(RunState::missing, "no run");
  if (read_text(dir / "scenario.yaml") != job.scenario_yaml)
    return is(RunState::stale, "another scenario.yaml (a run of another campaign or checkout)");
  std::error_code ec;
  const std::string table = job.kind == JobKind::sim ? "log.csv" : "identification.csv";
  if (!fs::exists(dir / "metrics.json")) return is(RunState::incomplete, "no metrics.json");
  const nlohmann::json m = nlohmann::json::parse(read_text(dir / "metrics.json"), nullptr, false);
  if (!m.is_object()) return is(RunState::incomplete, "a metrics.json that is not a JSON object");
  if (!fs::exists(dir / table)) return is(RunState::incomplete, "no " + table);
  if (fs::file_size(dir / table, ec) == 0 || ec) return is(RunState::incomplete, "an empty " + table);
  if (job.video && !fs::exists(dir / "video.mp4")) return is(RunState::incomplete, "no video.mp4");
  return is(RunState::done, "");
}

std::unique_ptr<DirLock> lock_campaign_folder(const fs::path& out, const std::string& kind) {
  const std::string other = kind == "trials" ? "reproduce" : "trials";
  const std::string mark = kind == "trials" ? "campaign.yaml" : "trials.yaml";
  if (fs::exists(out / mark))
    throw InputError(out.string(), "--out",
                     "expected a new folder or one of pinnpc " + kind + ", got the folder of a pinnpc " + other +
                         " campaign (" + mark + ")");
  return std::make_unique<DirLock>(out, kind);
}

std::vector<std::string> job_command(const std::string& pinnpc, const CampaignJob& job, const fs::path& dir,
                                     double log_rate_hz) {
  const std::string scenario = (dir / "scenario.yaml").string();
  if (job.kind == JobKind::identify) return {pinnpc, "identify", "--scenario", scenario, "--out", dir.string()};
  std::vector<std::string> cmd = {pinnpc, "sim", "--scenario", scenario, "--out", dir.string(), "--log-rate",
                                  format_general(log_rate_hz, 6)};
  if (job.video) {
    cmd.push_back("--video");
    cmd.push_back((dir / "video.mp4").string());
  }
  return cmd;
}

RunJobsResult run_jobs(const std::vector<CampaignJob>& jobs, const RunJobsOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  remove_stale_temporaries(o.out);
  RunJobsResult res;
  std::vector<const CampaignJob*> todo;
  for (const CampaignJob& j : jobs) {
    const RunState s = run_state(o.out, j);
    if (s == RunState::done) ++res.kept;
    if (s == RunState::stale || s == RunState::incomplete) ++res.stale;
    if (s != RunState::done) todo.push_back(&j);
  }
  std::stable_partition(todo.begin(), todo.end(), [](const CampaignJob* j) { return j->video; });
  const int workers = std::max(1, std::min<int>(o.jobs, static_cast<int>(todo.size())));
  std::fprintf(stderr, "%s: %zu runs: %d finished runs kept in %s, %zu to run (%d stale) on %d jobs\n",
               o.label.c_str(), jobs.size(), res.kept, (o.out / "runs").c_str(), todo.size(), res.stale, todo.empty() ? 0 : workers);
  if (todo.empty()) return res;

  ProgressSettings ps;
  ps.label = o.label;
  ps.unit = "runs";
  std::unique_ptr<Progress> bar;
  if (o.progress) bar = std::make_unique<Progress>(ps, static_cast<double>(todo.size()));
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  int finished = 0;
  auto worker = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      if (interrupted()) break;
      std::string failure;
      try {
        failure = run_one(*todo[i], o);
      } catch (const std::exception& e) {
        failure = todo[i]->name + ": " + e.what();
      }
      std::lock_guard<std::mutex> lock(mutex);
      ++finished;
      if (!failure.empty()) res.failed.push_back(failure);
      if (bar) bar->update(finished);
    }
  };
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (bar) bar->finish();
  res.ran = finished;
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

}  // namespace pinnpc::experiments
