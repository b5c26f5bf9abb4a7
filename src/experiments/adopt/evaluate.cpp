// `pinnpc adopt` stages 6-7: every controller tuned with the same budget on the robot-scaled
// tuning cases, then evaluated on the disjoint evaluation cases with kf and with the truth.
#include <cmath>
#include <map>
#include <stdexcept>

#include "common/error.hpp"
#include "common/text.hpp"
#include "experiments/adopt/stages.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/campaigns/statistics.hpp"
#include "sim/robot_map.hpp"

namespace pinnpc::experiments::adoption {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kTuningTrotS = 6.0;       // s of trot per tuning case (scripts/tune.py)
constexpr double kEvaluationTrotS = 10.0;  // s of trot per evaluation case

json point_json(const GainPoint& p) {
  json j = json::object();
  for (const auto& [k, v] : p) j[k] = v;
  return j;
}

// The jobs of one point of `v` over the tuning cases.
std::vector<CampaignJob> point_jobs(const Context& ctx, const Variant& v, const GainPoint& p,
                                    const std::vector<TrotCase>& cases) {
  std::vector<CampaignJob> jobs;
  CaseRun run;
  run.robot = ctx.mjcf;
  run.gains = CoordinateSearch::shown(p);
  run.trot_s = ctx.trot_s(kTuningTrotS);
  for (const TrotCase& c : cases)
    jobs.push_back(sim_job(v.name + "/" + point_key(run.gains) + "/" + c.name, scenario_yaml(v, c, run)));
  return jobs;
}

json search_json(const Variant& v, const CoordinateSearch& s, int budget) {
  json hist = json::array();
  for (const auto& [p, c] : s.history()) hist.push_back({{"params", point_json(CoordinateSearch::shown(p))}, {"cost", c}});
  return {{"variant", v.name},          {"budget", budget},
          {"default_cost", s.default_cost()}, {"best_cost", s.best_cost()},
          {"best", point_json(CoordinateSearch::shown(s.best()))}, {"history", hist}};
}

// The tuned multipliers of every variant whose search is in DIR/tune/VARIANT.json.
std::map<std::string, std::map<std::string, double>> tuned_gains(const Context& ctx) {
  std::map<std::string, std::map<std::string, double>> g;
  for (const Variant& v : variants()) {
    const fs::path f = ctx.out / "tune" / (v.name + ".json");
    if (!fs::exists(f)) continue;
    const json j = read_json_file(f);
    for (const auto& [k, x] : j["best"].items()) g[v.name][k] = x.get<double>();
  }
  return g;
}

bool all_present(const Context& ctx, const std::string& folder) {
  for (const Variant& v : variants())
    if (!fs::exists(ctx.out / folder / (v.name + ".json"))) return false;
  return true;
}

const Variant& pinn_variant() {
  for (const Variant& v : variants())
    if (v.uses_pinn) return v;
  throw std::logic_error("adopt: no variant predicts with the PINN");
}

}  // namespace

std::vector<double> pinn_candidate_costs(const Context& ctx, const std::vector<std::string>& models) {
  const std::vector<TrotCase> cases = tuning_cases(ctx.case_scale());
  const Variant& v = pinn_variant();
  std::vector<CampaignJob> jobs;
  for (std::size_t k = 0; k < models.size(); ++k) {
    CaseRun run;
    run.robot = ctx.mjcf;
    run.model = models[k];
    run.trot_s = ctx.trot_s(kTuningTrotS);
    for (const TrotCase& c : cases)
      jobs.push_back(sim_job("candidate" + std::to_string(k) + "/" + c.name, scenario_yaml(v, c, run)));
  }
  run_batch(ctx, ctx.out / "choose", jobs, "choose the PINN");
  std::vector<double> costs;
  for (std::size_t k = 0; k < models.size(); ++k) {
    std::vector<RunFigures> figs;
    for (std::size_t c = 0; c < cases.size(); ++c)
      figs.push_back(run_figures(run_dir(ctx.out / "choose", jobs[k * cases.size() + c])));
    costs.push_back(tuning_cost(figs));
  }
  return costs;
}

void stage_tune(Context& ctx) {
  const fs::path result = ctx.out / "tune.json";
  if (fs::exists(result)) return;
  const std::vector<TrotCase> cases = tuning_cases(ctx.case_scale());
  const int budget = ctx.options.budget;
  std::vector<const Variant*> mine;
  for (const Variant* v : ctx.my_variants())
    if (!fs::exists(ctx.out / "tune" / (v->name + ".json"))) mine.push_back(v);
  ctx.stage(6, std::to_string(mine.size()) + " controllers, budget " + std::to_string(budget) + " x " +
                   std::to_string(cases.size()) + " tuning cases each, in lockstep");
  // opi-pinnpc's choice among the PINN candidates (train stage) spent evaluations of its budget:
  // as many as train.json says were run (none for a folder trained before the choice existed)
  const json trained = read_json_file(ctx.out / "train.json");
  const int choice_runs =
      trained.contains("candidates") ? std::max(0, static_cast<int>(trained["candidates"].size()) - 1) : 0;
  const auto budget_of = [&](const Variant& v) { return v.uses_pinn ? std::max(1, budget - choice_runs) : budget; };
  // each search's second start: the variant's gains in the map before this adoption (map.json)
  const json state = read_json_file(ctx.out / "map.json");
  const json previous = state.value("previous_tuned_gains", json::object());
  std::vector<CoordinateSearch> searches;
  for (const Variant* v : mine) {
    std::vector<GainPoint> starts;
    if (previous.contains(v->name)) {
      GainPoint p;
      for (const auto& [k, x] : previous[v->name].items()) p[k] = x.get<double>();
      starts.push_back(p);
    }
    searches.emplace_back(v->gains, budget_of(*v), starts);
  }
  for (int round = 1;; ++round) {
    std::vector<CampaignJob> jobs;
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      if (const auto p = searches[i].next()) {
        for (CampaignJob& j : point_jobs(ctx, *mine[i], *p, cases)) jobs.push_back(std::move(j));
        owner.push_back(i);
      }
    }
    if (jobs.empty()) break;
    run_batch(ctx, ctx.out / "tune", jobs, "tune " + std::to_string(round) + "/" + std::to_string(budget));
    for (std::size_t k = 0; k < owner.size(); ++k) {
      std::vector<RunFigures> figs;
      for (std::size_t c = 0; c < cases.size(); ++c)
        figs.push_back(run_figures(run_dir(ctx.out / "tune", jobs[k * cases.size() + c])));
      searches[owner[k]].report(tuning_cost(figs));
    }
  }
  for (std::size_t i = 0; i < mine.size(); ++i) {
    json j = search_json(*mine[i], searches[i], budget);
    // the budget's evaluations the gain search had (opi-pinnpc: the rest went to the PINN's choice)
    j["search_budget"] = budget_of(*mine[i]);
    if (previous.contains(mine[i]->name)) j["previous_gains"] = previous[mine[i]->name];  // its second start
    write_json_file(ctx.out / "tune" / (mine[i]->name + ".json"), j);
    ctx.say("tune: " + mine[i]->name + ": cost " + format_general(searches[i].default_cost(), 4) + " -> " +
            format_general(searches[i].best_cost(), 4));
  }
  if (!all_present(ctx, "tune")) {
    ctx.say("tune: this shard's controllers are done; the others' come from the other shards (docs/adopt.md)");
    ctx.waiting = true;
    return;
  }
  const auto gains = tuned_gains(ctx);
  ctx.update_map([&](sim::RobotMap& m) { m.tuned_gains = gains; });
  json all = json::object();
  for (const Variant& v : variants()) all[v.name] = read_json_file(ctx.out / "tune" / (v.name + ".json"));
  write_json_file(result, all);
}

namespace {

// A run's row of DIR/eval/VARIANT.json.
json eval_row(const TrotCase& c, const fs::path& run) {
  const json m = read_json_file(run / "metrics.json");
  json row = {{"case", c.name}, {"payload_kg", c.mass_kg}, {"fell", m.value("fell", true)},
              {"lost_tracking", m.value("lost_tracking", false)}, {"rmse_position_m", m["rmse_position_m"]}, {"rmse_orientation_rad", m["rmse_orientation_rad"]}};
  for (const char* k : {"estimator_rmse_position_m", "estimator_rmse_velocity_mps", "estimator_rmse_orientation_rad",
                        "motor_saturation", "mpc_ms", "realtime_factor"})
    if (m.contains(k)) row[k] = m[k];
  return row;
}

// The run folder's name under DIR/eval/runs/ of a case: seed 1 "EST/VARIANT/CASE" (the layout
// without seeds), seed K "seedK/kf/VARIANT/CASE".
std::string eval_name(int seed, const std::string& est, const Variant& v, const TrotCase& c) {
  return seed_prefix(seed) + est + "/" + v.name + "/" + c.name;
}

// The variant's evaluation file holds every seed asked for.
bool has_seeds(const fs::path& file, int seeds) {
  if (!fs::exists(file)) return false;
  const json j = read_json_file(file);
  return seeds < 2 || (j.contains("seeds") && static_cast<int>(j["seeds"].size()) >= seeds - 1);
}

// The seeds' statistics (campaign_statistics.hpp) of the kf runs: seed 1 and seeds 2…N.
json seeds_block(const json& all, const std::vector<TrotCase>& cases, int seeds) {
  SeedTables t;
  t.method = pinn_variant().name;
  std::vector<std::string> names;
  for (const TrotCase& c : cases) names.push_back(c.name);
  for (const Variant& v : variants()) {
    t.labels.push_back(v.name);
    const json& per = all[v.name];
    auto& pos = t.position[v.name];
    auto& ori = t.orientation[v.name];
    int falls = 0, lost = 0;
    for (int k = 1; k <= seeds; ++k) {
      const json& rows = k == 1 ? per["kf"] : per["seeds"][std::to_string(k)];
      std::vector<double> p, o;
      for (const json& r : rows) {
        p.push_back(r["rmse_position_m"].is_number() ? r["rmse_position_m"].get<double>() : NAN);
        o.push_back(r["rmse_orientation_rad"].is_number() ? r["rmse_orientation_rad"].get<double>() : NAN);
        falls += r["fell"].get<bool>() ? 1 : 0;
        lost += r.value("lost_tracking", false) ? 1 : 0;
      }
      pos.push_back(p);
      ori.push_back(o);
    }
    t.falls[v.name] = falls;
    t.lost_tracking[v.name] = lost;
  }
  return {{"count", seeds}, {"estimator", "kf"}, {"method", t.method}, {"intervals", seed_intervals_text()},
          {"set", seed_set_statistics(t, names)}};
}

}  // namespace

void stage_evaluate(Context& ctx) {
  const fs::path result = ctx.out / "evaluation.json";
  const int seeds = ctx.options.seeds;
  if (fs::exists(result) && (seeds < 2 || read_json_file(result).value("seeds", json::object()).value("count", 1) >= seeds))
    return;
  const std::vector<TrotCase> cases = evaluation_cases(ctx.case_scale());
  // --quick: the default estimator only (the kf / truth ratio is the full run's)
  const std::vector<std::string> estimators =
      ctx.options.quick ? std::vector<std::string>{"kf"} : std::vector<std::string>{"kf", "ground_truth"};
  ctx.stage(7, std::to_string(ctx.my_variants().size()) + " controllers x " + std::to_string(cases.size()) +
                   " evaluation cases x " + std::to_string(estimators.size()) + " estimators" +
                   (seeds > 1 ? ", and seeds 2-" + std::to_string(seeds) + " with kf" : ""));
  const std::string seed1_model = read_json_file(ctx.out / "train.json")["installed"].get<std::string>();
  std::vector<CampaignJob> jobs;
  for (int k = 1; k <= seeds; ++k)
    for (const std::string& est : estimators) {
      if (k > 1 && est != "kf") continue;
      for (const Variant* v : ctx.my_variants())
        for (const TrotCase& c : cases) {
          CaseRun run;
          run.robot = ctx.mjcf;
          run.estimator = est;
          run.seed = k;
          if (k > 1) run.model = seed_model_file(seed1_model, k);
          run.trot_s = ctx.trot_s(kEvaluationTrotS);
          CampaignJob j = sim_job(eval_name(k, est, *v, c), scenario_yaml(*v, c, run));
          // the report's video: opi-pinnpc with the default estimator on the fourth case
          j.video = ctx.options.video && k == 1 && est == "kf" && v->name == variant_name(VariantId::opi_pinnpc) &&
                    c.name == cases[3].name;
          jobs.push_back(std::move(j));
        }
    }
  for (int k = 2; k <= seeds; ++k)
    if (!fs::exists(seed_model_file(seed1_model, k)))
      throw std::runtime_error("adopt: evaluate: the PINN of seed " + std::to_string(k) + " is missing (" +
                               seed_model_file(seed1_model, k) + "; the train stage makes it)");
  run_batch(ctx, ctx.out / "eval", jobs, "evaluate");
  const fs::path runs = ctx.out / "eval" / "runs";
  for (const Variant* v : ctx.my_variants()) {
    json per = json::object();
    for (const std::string& est : estimators) {
      json rows = json::array();
      for (const TrotCase& c : cases) rows.push_back(eval_row(c, runs / eval_name(1, est, *v, c)));
      per[est] = rows;
    }
    if (seeds > 1) {
      per["seeds"] = json::object();  // seed K's kf rows, K = 2…N
      for (int k = 2; k <= seeds; ++k) {
        json rows = json::array();
        for (const TrotCase& c : cases) rows.push_back(eval_row(c, runs / eval_name(k, "kf", *v, c)));
        per["seeds"][std::to_string(k)] = rows;
      }
    }
    write_json_file(ctx.out / "eval" / (v->name + ".json"), per);
  }
  for (const Variant& v : variants())
    if (!has_seeds(ctx.out / "eval" / (v.name + ".json"), seeds)) {
      ctx.say("evaluate: this shard's controllers are done; the report waits for the other shards");
      ctx.waiting = true;
      return;
    }
  json all = json::object();
  for (const Variant& v : variants()) all[v.name] = read_json_file(ctx.out / "eval" / (v.name + ".json"));
  json cj = json::array();
  for (const TrotCase& c : cases)
    cj.push_back({{"name", c.name}, {"payload_kg", c.mass_kg}, {"offset_m", {c.offset_B_m.x(), c.offset_B_m.y()}},
                  {"speed_mps", c.speed_mps}, {"yaw_rad", c.yaw_rad}, {"pushes", c.pushes.size()}});
  json e = {{"cases", cj}, {"controllers", all}};
  if (seeds > 1) e["seeds"] = seeds_block(all, cases, seeds);
  write_json_file(result, e);
}

}  // namespace pinnpc::experiments::adoption
