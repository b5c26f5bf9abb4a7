#include "experiments/datagen/pool.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>
#include <vector>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/progress.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/datagen/episode.hpp"
#include "experiments/scenario/metrics.hpp"
#include "pinn/dataset.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

std::string metrics_path(const std::string& out, const std::string& metrics_out) {
  if (!metrics_out.empty()) return metrics_out;
  fs::path p(out);
  if (p.extension() == ".h5") p.replace_extension();
  p += ".metrics.json";
  return p.string();
}

namespace {

// An attempt that fell, for the log and the metrics.
struct FallRecord {
  std::int64_t index = 0, attempt = 0, seed = 0;
  double mass_kg = 0.0, time_s = 0.0;
  std::string phase;
};

struct InstanceStats {
  std::int64_t index = 0, attempts = 0;
  double sim_time_s = 0.0, wall_time_s = 0.0;  // of the kept attempt
  double mass_error_kg = 0.0, offset_error_m = 0.0;
  DitherStats dither;  // of the kept attempt
};

pinn::DatasetHeader make_header(const DatagenConfig& c, const Shard& shard) {
  pinn::DatasetHeader h;
  h.config_yaml = c.to_yaml();
  h.config_file = c.file;
  h.seed = c.seed;
  h.instances_total = c.instances;
  h.shard_index = shard.index;
  h.shard_count = shard.count;
  h.sample_rate_hz = c.sample_rate;
  h.robot = c.robot;
  h.controller = c.controller.name;
  h.identification = identification_method_to_string(c.identification.method);
  return h;
}

// Fails early (before any thread or file) on a controller this build does not provide.
void probe_controller(const DatagenConfig& c) {
  sim::Simulator probe(c.robot_path);
  Scenario sc;
  sc.file = c.file;
  sc.controller.name = c.controller.name;
  sc.estimator = "ground_truth";  // as the episodes (datagen_episode.cpp)
  make_controller(sc, probe.description(), sim::PayloadSpec{});
}

// The workers and the writer of one generation. Workers take the next instance index, run
// its attempts and hand the record to the writer (in `ready`); the writer appends records in
// index order. The first exception of any thread stops all.
class Generation {
 public:
  Generation(const DatagenConfig& c, const DatagenOptions& o, std::vector<std::int64_t> todo, int threads)
      : c_(c), o_(o), todo_(std::move(todo)), threads_(threads), fraction_(static_cast<std::size_t>(threads), 0.0) {
    ProgressSettings ps;
    ps.label = "datagen";
    ps.unit = "instances";
    if (o.progress) bar_ = std::make_unique<Progress>(ps, static_cast<double>(todo_.size()));
    on_terminal_ = bar_ && bar_->terminal();
  }

  // Runs the workers, writes o.out; returns the number of replaced attempts.
  std::int64_t run() {
    std::vector<std::thread> pool;
    // Joins the workers on every exit path (an exception in the writer stops them first).
    struct Joiner {
      std::vector<std::thread>& pool;
      std::atomic<bool>& abort;
      ~Joiner() {
        abort = true;
        for (auto& t : pool)
          if (t.joinable()) t.join();
      }
    } joiner{pool, abort_};
    for (int w = 0; w < threads_; ++w) pool.emplace_back([this, w] { worker(w); });
    const std::int64_t replaced = write();
    for (auto& t : pool) t.join();
    if (bar_) bar_->finish();
    return replaced;
  }

  // The per-instance statistics and the fallen attempts, in index order (after run()).
  nlohmann::json metrics(std::int64_t replaced, double wall) {
    std::sort(stats_.begin(), stats_.end(), [](const auto& a, const auto& b) { return a.index < b.index; });
    std::sort(falls_.begin(), falls_.end(), [](const auto& a, const auto& b) {
      return std::tie(a.index, a.attempt) < std::tie(b.index, b.attempt);
    });
    nlohmann::json j;
    j["file"] = o_.out;
    j["config"] = c_.file;
    j["instances"] = todo_.size();
    j["instances_total"] = c_.instances;
    j["samples_per_instance"] = std::lround(c_.duration * c_.sample_rate);
    j["shard"] = {o_.shard.index, o_.shard.count};
    j["threads"] = threads_;
    j["replaced"] = replaced;
    j["wall_time_s"] = wall;
    add_instance_metrics(j);
    nlohmann::json fell = nlohmann::json::array();
    for (const FallRecord& f : falls_)
      fell.push_back({{"index", f.index},
                      {"attempt", f.attempt},
                      {"seed", f.seed},
                      {"payload_mass_kg", f.mass_kg},
                      {"fell_time_s", f.time_s},
                      {"phase", f.phase}});
    j["fallen_attempts"] = fell;
    if (c_.excitation.force_dither.enabled()) {
      DitherStats pooled;
      for (const InstanceStats& s : stats_) pooled.add(s.dither);
      j["force_dither"] = pooled.to_json();
    }
    j["per_instance"] = per_instance_;
    return j;
  }

 private:
  void worker(int w) {
    try {
      sim::Simulator simulator(c_.robot_path);
      for (std::size_t t = next_++; t < todo_.size() && !abort_; t = next_++) {
        if (!run_instance(w, todo_[t], simulator)) return;
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
      abort_ = true;
      ready_cv_.notify_all();
    }
  }

  // The attempts of instance `index` until one stands; false if aborted.
  bool run_instance(int w, std::int64_t index, sim::Simulator& simulator) {
    InstanceOutcome result;
    std::int64_t attempt = 0;
    for (; attempt < c_.max_attempts && !abort_; ++attempt) {
      const InstanceDraw draw = draw_instance(c_, index, attempt);
      result = simulate_instance(c_, draw, simulator, [&](double f) {
        std::lock_guard<std::mutex> lock(mutex_);
        fraction_[w] = f;
      });
      if (!result.fell) break;
      log_fall({index, attempt, draw.seed, draw.payload.mass_kg, result.fell_time_s, result.fell_phase});
    }
    if (abort_) return false;
    if (result.fell)
      throw std::runtime_error("datagen: instance " + std::to_string(index) + " fell in all " +
                               std::to_string(c_.max_attempts) + " attempts (replacement.max_attempts)");
    InstanceStats st;
    st.index = index;
    st.attempts = attempt + 1;
    st.sim_time_s = result.sim_time_s;
    st.wall_time_s = result.wall_time_s;
    st.mass_error_kg = result.record.mass_est_kg - result.record.payload_mass_kg;
    st.offset_error_m = (result.record.offset_est_m - result.record.payload_com_offset_m).head<2>().norm();
    st.dither = result.dither;
    std::lock_guard<std::mutex> lock(mutex_);
    fraction_[w] = 0.0;
    stats_.push_back(st);
    ready_.emplace(index, std::move(result.record));
    ready_cv_.notify_all();
    return true;
  }

  void log_fall(const FallRecord& fr) {
    std::lock_guard<std::mutex> lock(mutex_);
    falls_.push_back(fr);
    if (o_.log_falls)
      std::fprintf(stderr, "%sdatagen: instance %lld attempt %lld (payload %.2f kg) fell at t = %.3f s during %s; replaced\n",
                   on_terminal_ ? "\r\033[K" : "", static_cast<long long>(fr.index),
                   static_cast<long long>(fr.attempt), fr.mass_kg, fr.time_s, fr.phase.c_str());
  }

  // The writer: appends the records in index order as they become ready.
  std::int64_t write() {
    std::int64_t replaced = 0;
    write_atomic_with(o_.out, [&](const fs::path& tmp) {
      pinn::DatasetWriter writer(tmp.string(), make_header(c_, o_.shard));
      std::size_t written = 0;
      while (written < todo_.size()) {
        pinn::InstanceRecord rec;
        {
          std::unique_lock<std::mutex> lock(mutex_);
          ready_cv_.wait_for(lock, std::chrono::milliseconds(200),
                             [&] { return error_ || ready_.count(todo_[written]) > 0; });
          if (error_) std::rethrow_exception(error_);
          if (bar_) {
            double done = static_cast<double>(stats_.size());
            for (double f : fraction_) done += f;
            bar_->update(done);
          }
          const auto it = ready_.find(todo_[written]);
          if (it == ready_.end()) continue;
          rec = std::move(it->second);
          ready_.erase(it);
        }
        writer.append(rec);
        replaced += rec.attempt;
        ++written;
      }
      writer.close();
    });
    return replaced;
  }

  void add_instance_metrics(nlohmann::json& j) {
    double sim_total = 0.0, wall_total = 0.0, max_mass_err = 0.0, max_offset_err = 0.0;
    std::vector<double> speed;
    per_instance_ = nlohmann::json::array();
    for (const InstanceStats& s : stats_) {
      sim_total += s.sim_time_s;
      wall_total += s.wall_time_s;
      speed.push_back(s.wall_time_s > 0.0 ? s.sim_time_s / s.wall_time_s : 0.0);
      max_mass_err = std::max(max_mass_err, std::abs(s.mass_error_kg));
      max_offset_err = std::max(max_offset_err, s.offset_error_m);
      per_instance_.push_back({{"index", s.index},
                               {"attempts", s.attempts},
                               {"sim_time_s", s.sim_time_s},
                               {"wall_time_s", s.wall_time_s},
                               {"realtime_factor", speed.back()},
                               {"mass_error_kg", s.mass_error_kg},
                               {"offset_error_xy_m", s.offset_error_m}});
    }
    const double wall = j["wall_time_s"].get<double>();
    j["sim_time_s"] = sim_total;
    j["instance_realtime_factor"] = to_json(timing_stats(speed));
    j["aggregate_realtime_factor"] = wall > 0.0 ? sim_total / wall : 0.0;
    j["max_abs_mass_error_kg"] = max_mass_err;
    j["max_offset_error_xy_m"] = max_offset_err;
  }

  const DatagenConfig& c_;
  const DatagenOptions& o_;
  const std::vector<std::int64_t> todo_;
  const int threads_;
  std::mutex mutex_;
  std::condition_variable ready_cv_;
  std::map<std::int64_t, pinn::InstanceRecord> ready_;  // finished, not yet written
  std::vector<InstanceStats> stats_;
  std::vector<FallRecord> falls_;
  nlohmann::json per_instance_;
  std::exception_ptr error_;
  std::atomic<bool> abort_{false};
  std::atomic<std::size_t> next_{0};
  std::vector<double> fraction_;  // of each worker's instance
  std::unique_ptr<Progress> bar_;
  bool on_terminal_ = false;
};

}  // namespace

DatagenResult generate_dataset(const DatagenConfig& c, const DatagenOptions& o) {
  c.validate();
  if (o.threads < 0) throw InputError("", "--threads", "expected a count >= 0, got " + std::to_string(o.threads));
  if (o.shard.count < 1 || o.shard.index < 0 || o.shard.index >= o.shard.count)
    throw InputError("", "--shard", "expected i/n with 0 <= i < n");
  const std::string metrics_file = metrics_path(o.out, o.metrics_out);
  OutputCheck()
      .input("--config", c.file)
      .input("robot", c.robot_path)
      .file("--out", o.out)
      .file("--metrics", metrics_file)
      .check();

  std::vector<std::int64_t> todo;
  for (std::int64_t i = o.shard.index; i < c.instances; i += o.shard.count) todo.push_back(i);
  const int hw = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  const int threads =
      std::max(1, std::min(o.threads > 0 ? o.threads : hw, static_cast<int>(std::max<std::size_t>(1, todo.size()))));
  probe_controller(c);

  const auto wall0 = std::chrono::steady_clock::now();
  Generation generation(c, o, todo, threads);
  const std::int64_t replaced = generation.run();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const nlohmann::json j = generation.metrics(replaced, wall);
  write_file_atomic(metrics_file, j.dump(2) + "\n");

  DatagenResult res;
  res.metrics = j;
  res.instances = static_cast<std::int64_t>(todo.size());
  res.replaced = replaced;
  res.wall_time_s = wall;
  return res;
}

}  // namespace pinnpc::experiments
