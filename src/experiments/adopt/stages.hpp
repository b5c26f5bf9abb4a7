#pragma once
// The stages of `pinnpc adopt` (experiments/adopt/adopt.hpp) and what they share: the context of one
// invocation, the JSON files, the batch of runs. Internal to experiments/adopt*.cpp.
#include <chrono>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/robot_description.hpp"
#include "experiments/adopt/adopt.hpp"
#include "experiments/adopt/cases.hpp"
#include "experiments/adopt/tune.hpp"
#include "experiments/campaigns/campaign.hpp"

namespace pinnpc::sim {
struct RobotMap;
}

namespace pinnpc::experiments::adoption {

struct Context {
  const AdoptOptions& options;
  std::string mjcf;                  // absolute
  std::string map_path;              // <stem>.robot.yaml beside it
  RobotDescription robot;            // as loaded at the start
  std::filesystem::path out;         // DIR, absolute
  std::chrono::steady_clock::time_point started;
  bool waiting = false;              // a shard's part is done; the rest waits for the other shards

  void say(const std::string& text) const;                   // "adopt: TEXT" on stderr
  void stage(int index, const std::string& text) const;      // "adopt: [i/8] NAME: TEXT (T s so far)"
  bool stops_after(const std::string& stage_name) const;
  std::vector<const Variant*> my_variants() const;           // this shard's controllers
  // Reads the robot's map, applies `edit`, writes it back (atomically).
  void update_map(const std::function<void(sim::RobotMap&)>& edit) const;
  CaseScale case_scale() const;                              // needs DIR/bound.json
  double trot_s(double full_s) const { return options.quick ? 6.0 : full_s; }
};

// FILE.bak, or FILE.bak.1, .bak.2, … when that exists: the name an older file is kept under.
std::filesystem::path backup_path(const std::filesystem::path& file);
nlohmann::json read_json_file(const std::filesystem::path& p);
void write_json_file(const std::filesystem::path& p, const nlohmann::json& j);
RunFigures run_figures(const std::filesystem::path& run);  // a run folder's metrics.json
CampaignJob sim_job(const std::string& name, const std::string& scenario_yaml);
// Runs the jobs not done under DIR/runs/… (docs/reproduce.md "Runs and resuming"); throws
// std::runtime_error "adopt: LABEL: …" if one failed.
void run_batch(const Context& ctx, const std::filesystem::path& dir, const std::vector<CampaignJob>& jobs,
               const std::string& label);

// The PINN candidates' closed-loop costs: opi-pinnpc at its fitted defaults on the tuning cases,
// one model per candidate (absolute paths), runs under DIR/choose/; the tuning objective
// (tuning_cost), in the candidates' order. adopt_evaluate.cpp.
std::vector<double> pinn_candidate_costs(const Context& ctx, const std::vector<std::string>& models);

void stage_survey(Context& ctx);     // adopt_survey.cpp
void stage_calibrate(Context& ctx);  // adopt_survey.cpp
void stage_bound(Context& ctx);      // adopt_data.cpp
void stage_data(Context& ctx);       // adopt_data.cpp
void stage_train(Context& ctx);      // adopt_data.cpp
void stage_tune(Context& ctx);       // adopt_evaluate.cpp
void stage_evaluate(Context& ctx);   // adopt_evaluate.cpp
void stage_report(Context& ctx);     // adopt_report.cpp

}  // namespace pinnpc::experiments::adoption
