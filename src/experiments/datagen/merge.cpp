#include "experiments/datagen/merge.hpp"

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "experiments/datagen/pool.hpp"
#include "pinn/dataset.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;

nlohmann::json merge_datasets(const std::vector<std::string>& inputs, const std::string& out,
                              const std::string& metrics_out) {
  if (inputs.empty()) throw InputError("", "merge", "expected at least one input file, got none");
  OutputCheck check;
  for (const std::string& f : inputs) check.input("input", f);
  check.file("--out", out).file("--metrics", metrics_path(out, metrics_out)).check();
  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<std::unique_ptr<pinn::DatasetReader>> readers;
  for (const std::string& f : inputs) readers.push_back(std::make_unique<pinn::DatasetReader>(f));
  const pinn::DatasetHeader& h0 = readers[0]->header();
  std::map<std::int64_t, std::pair<const pinn::DatasetReader*, std::size_t>> where;  // index → file, position
  std::vector<bool> shard_seen(static_cast<std::size_t>(h0.shard_count), false);
  for (const auto& r : readers) {
    const pinn::DatasetHeader& h = r->header();
    const auto differs = [&](const std::string& field) {
      throw InputError(r->path(), field, "expected the same " + field + " as " + readers[0]->path() +
                                             " (shards of one datagen run), got a different one");
    };
    if (h.config_yaml != h0.config_yaml) differs("config");
    if (h.seed != h0.seed) differs("seed");
    if (h.instances_total != h0.instances_total) differs("instances_total");
    if (h.shard_count != h0.shard_count) differs("shard_count");
    if (h.sample_rate_hz != h0.sample_rate_hz) differs("sample_rate_hz");
    if (h.generator != h0.generator || h.robot != h0.robot || h.controller != h0.controller ||
        h.identification != h0.identification || h.config_file != h0.config_file)
      differs("header");
    if (shard_seen[static_cast<std::size_t>(h.shard_index)])
      throw InputError(r->path(), "shard_index", "expected each shard once, got shard " +
                                                     std::to_string(h.shard_index) + " twice");
    shard_seen[static_cast<std::size_t>(h.shard_index)] = true;
    for (std::size_t i = 0; i < r->size(); ++i) {
      const std::int64_t idx = r->summaries()[i].index;
      if (where.count(idx))
        throw InputError(r->path(), pinn::instance_group_name(idx),
                         "expected each instance once, got it also in " + where[idx].first->path());
      where[idx] = {r.get(), i};
    }
  }
  std::vector<std::int64_t> missing;
  for (std::int64_t i = 0; i < h0.instances_total; ++i)
    if (!where.count(i)) missing.push_back(i);
  if (!missing.empty()) {
    std::string list;
    for (std::size_t k = 0; k < missing.size() && k < 8; ++k) list += (k ? ", " : "") + std::to_string(missing[k]);
    if (missing.size() > 8) list += ", …";
    throw InputError(inputs[0], "instances", "expected all " + std::to_string(h0.instances_total) +
                                                 " instances of the run, missing " + std::to_string(missing.size()) +
                                                 " (" + list + ")");
  }
  pinn::DatasetHeader header = h0;
  header.shard_index = 0;
  header.shard_count = 1;
  std::int64_t replaced = 0;
  write_atomic_with(out, [&](const fs::path& tmp) {
    pinn::DatasetWriter writer(tmp.string(), header);
    for (const auto& [idx, src] : where) {
      const pinn::InstanceRecord rec = src.first->read(src.second);
      replaced += rec.attempt;
      writer.append(rec);
    }
    writer.close();
  });
  nlohmann::json j;
  j["file"] = out;
  j["inputs"] = inputs;
  j["instances"] = where.size();
  j["replaced"] = replaced;
  j["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  write_file_atomic(metrics_path(out, metrics_out), j.dump(2) + "\n");
  return j;
}

}  // namespace pinnpc::experiments
