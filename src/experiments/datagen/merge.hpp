#pragma once
// `pinnpc data merge`: the shards of one datagen run into one file (docs/data.md).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace pinnpc::experiments {

// Merges shard files of one run into `out` (atomically) and its metrics JSON; with every
// shard given, the result is byte-identical to the unsharded file. Throws InputError for
// missing files, foreign layouts, mixed configurations, duplicate or missing instances.
nlohmann::json merge_datasets(const std::vector<std::string>& inputs, const std::string& out,
                              const std::string& metrics_out = "");

}  // namespace pinnpc::experiments
