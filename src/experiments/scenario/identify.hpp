#pragma once
// `pinnpc identify`: the identification phase of a scenario alone (docs/ident.md). The robot
// stands with the payload of the scenario under control::IdentifyOnlyController until the
// payload estimate settles or identification.max_time; the run writes metrics.json (the
// `identification` block of docs/design.md plus errors) and identification.csv (estimate and
// truth over time).
#include <nlohmann/json.hpp>
#include <string>

#include "experiments/scenario/scenario.hpp"
#include "experiments/scenario/setup.hpp"

namespace pinnpc::experiments {

struct IdentifyOptions {
  std::string out_dir;  // where metrics.json and identification.csv go; empty: write nothing
};

struct IdentifyResult {
  nlohmann::json metrics;    // what metrics.json holds
  double sim_time = 0.0;     // s simulated
  double wall_time = 0.0;    // s of wall clock
};

// Runs the identification phase of `scenario` (its robot, payload, noise, events, seed and
// identification settings; controller, gait and reference are not used). Throws InputError
// for an unusable scenario, before any write.
IdentifyResult run_identification(const Scenario& scenario, const IdentifyOptions& options);

}  // namespace pinnpc::experiments
