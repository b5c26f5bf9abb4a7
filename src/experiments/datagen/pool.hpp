#pragma once
// Datagen's parallel generation (docs/data.md "Determinism"): a pool of workers, one
// Simulator each, runs the shard's instances (replacing fallen attempts); one thread writes
// the finished instances in index order; the metrics JSON summarises the run.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "common/shard.hpp"
#include "experiments/datagen/config.hpp"

namespace pinnpc::experiments {

struct DatagenOptions {
  std::string out;            // the .h5 written (atomically)
  std::string metrics_out;    // metrics JSON; empty: beside `out` (D.h5 → D.metrics.json)
  int threads = 0;            // worker threads, 0: the hardware's concurrency
  Shard shard;
  bool progress = true;       // progress bar / lines on stderr
  bool log_falls = true;      // one stderr line per fallen attempt
};

// metrics_out of the options, or `out` with .h5 replaced by .metrics.json.
std::string metrics_path(const std::string& out, const std::string& metrics_out);

struct DatagenResult {
  nlohmann::json metrics;     // what the metrics JSON holds
  std::int64_t instances = 0, replaced = 0;
  double wall_time_s = 0.0;
};

// Generates the shard's instances and writes options.out and the metrics JSON. Throws
// InputError for bad options or configuration, std::runtime_error if an instance falls in
// all its attempts (nothing is written then).
DatagenResult generate_dataset(const DatagenConfig& config, const DatagenOptions& options);

}  // namespace pinnpc::experiments
