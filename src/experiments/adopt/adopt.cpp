#include "experiments/adopt/adopt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "common/progress.hpp"
#include "common/text.hpp"
#include "experiments/adopt/cases.hpp"
#include "experiments/adopt/stages.hpp"
#include "experiments/adopt/tune.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/campaigns/process.hpp"
#include "pinn/dataset.hpp"
#include "sim/robot_map.hpp"
#include "sim/simulator.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string>& adopt_stages() {
  static const std::vector<std::string> s = {"survey", "calibrate", "bound", "data", "train", "tune", "evaluate", "report"};
  return s;
}

namespace adoption {

json read_json_file(const fs::path& p) {
  std::ifstream in(p);
  if (!in) throw std::runtime_error("adopt: cannot read " + p.string());
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw std::runtime_error("adopt: " + p.string() + ": not JSON (" + e.what() + ")");
  }
}

fs::path backup_path(const fs::path& file) {
  fs::path b = file.string() + ".bak";
  for (int i = 1; fs::exists(b); ++i) b = file.string() + ".bak." + std::to_string(i);
  return b;
}

void write_json_file(const fs::path& p, const json& j) { write_file_atomic(p, j.dump(1) + "\n"); }

void Context::say(const std::string& text) const {
  if (options.progress) std::fprintf(stderr, "adopt: %s\n", text.c_str());
}

void Context::stage(int index, const std::string& text) const {
  const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  say("[" + std::to_string(index) + "/" + std::to_string(adopt_stages().size()) + "] " + adopt_stages()[index - 1] +
      ": " + text + " (" + format_duration(t) + " so far)");
}

bool Context::stops_after(const std::string& stage_name) const { return options.stop_after == stage_name; }

std::vector<const Variant*> Context::my_variants() const {
  std::vector<const Variant*> v;
  for (std::size_t i = 0; i < variants().size(); ++i)
    if (static_cast<int>(i) % options.shard.count == options.shard.index) v.push_back(&variants()[i]);
  return v;
}

void Context::update_map(const std::function<void(sim::RobotMap&)>& edit) const {
  sim::RobotMap m = sim::load_robot_map(mjcf, sim::MissingPinn::drop);  // a stage writes its own PINN
  edit(m);
  sim::save_robot_map(m, map_path);
}

RunFigures run_figures(const fs::path& run) {
  const json m = read_json_file(run / "metrics.json");
  RunFigures f;
  f.fell = m.value("fell", true);
  f.rmse_position_m = m["rmse_position_m"].is_number() ? m["rmse_position_m"].get<double>() : 0.0;
  f.rmse_orientation_rad = m["rmse_orientation_rad"].is_number() ? m["rmse_orientation_rad"].get<double>() : 0.0;
  return f;
}

void run_batch(const Context& ctx, const fs::path& dir, const std::vector<CampaignJob>& jobs, const std::string& label) {
  RunJobsOptions ro;
  ro.out = dir;
  ro.pinnpc = ctx.options.pinnpc;
  ro.jobs = ctx.options.jobs;
  ro.log_rate_hz = 50.0;
  ro.progress = ctx.options.progress;
  ro.label = "adopt " + label;
  const RunJobsResult r = run_jobs(jobs, ro);
  if (!r.failed.empty())
    throw std::runtime_error("adopt: " + label + ": " + std::to_string(r.failed.size()) + " of " +
                             std::to_string(jobs.size()) + " runs failed; first: " + r.failed.front());
}

CampaignJob sim_job(const std::string& name, const std::string& scenario) {
  CampaignJob j;
  j.name = name;
  j.kind = JobKind::sim;
  j.scenario_yaml = scenario;
  return j;
}

CaseScale Context::case_scale() const {
  CaseScale s;
  s.robot_mass_kg = robot.mass_total;
  s.stand_height_m = robot.stand_height;
  s.payload_trot_max_kg = read_json_file(out / "bound.json").at("payload_trot_max_kg").get<double>();
  return s;
}

}  // namespace adoption

namespace {

using namespace adoption;

// The first stage's map: the old one kept as a backup, a fresh one with its names and payload box.
void init_map(Context& ctx) {
  const fs::path state = ctx.out / "map.json";
  if (fs::exists(state)) return;
  std::string backup;
  if (fs::exists(ctx.map_path)) {
    const fs::path b = backup_path(ctx.map_path);
    fs::copy_file(ctx.map_path, b);
    backup = b.string();
    ctx.say("kept the robot's map as " + backup);
  }
  // the old map without what an adoption writes (names, legs and payload settings stay; a PINN
  // the old map names but that is not there — a copied robot folder — is replaced too)
  sim::RobotMap fresh = sim::load_robot_map(ctx.mjcf, sim::MissingPinn::drop);
  nlohmann::json previous = nlohmann::json::object();  // the calibration the robot had (the calibrate stage's incumbent)
  for (const auto& f : kEstimatorCalibrationFields)
    if (const auto& v = fresh.estimator.*f.member) previous[f.name] = *v;
  nlohmann::json previous_gains = nlohmann::json::object();  // the gains the robot had (the tune stage's second start)
  for (const auto& [variant, gains] : fresh.tuned_gains)
    for (const auto& [k, v] : gains) previous_gains[variant][k] = v;
  fresh.tuned_gains.clear();
  fresh.estimator = {};
  fresh.pinn.clear();
  sim::save_robot_map(fresh, ctx.map_path);
  write_json_file(state, {{"map", ctx.map_path}, {"backup", backup}, {"previous_estimator", previous},
                          {"previous_tuned_gains", previous_gains}});
}

void check_options(const AdoptOptions& o) {
  if (o.jobs < 1 || o.jobs > 256)
    throw InputError("", "--jobs", "expected a number of jobs in [1, 256], got " + std::to_string(o.jobs));
  if (o.seeds < 1 || o.seeds > 20)
    throw InputError("", "--seeds", "expected a number of seeds in [1, 20], got " + std::to_string(o.seeds));
  if (o.budget < 1 || o.budget > 1000)
    throw InputError("", "--budget", "expected a number of evaluations in [1, 1000], got " + std::to_string(o.budget));
  const auto& st = adopt_stages();
  if (!o.stop_after.empty() && std::find(st.begin(), st.end(), o.stop_after) == st.end())
    throw InputError("", "--stop-after", "expected one of survey, calibrate, bound, data, train, tune, evaluate, report, got '" +
                                             o.stop_after + "'");
  if (!o.trainer_available)
    throw InputError("", "adopt", "expected a build with the trainer (PINNPC_BUILD_TRAINER=ON), got one without");
  if (!fs::is_regular_file(o.robot)) throw InputError("", "--robot", "expected an MJCF file, got '" + o.robot + "' (not found)");
}

}  // namespace

int adopt(const AdoptOptions& o) {
  using namespace adoption;
  check_options(o);
  Context ctx{o};
  ctx.mjcf = fs::absolute(o.robot).lexically_normal().string();
  ctx.map_path = sim::robot_map_path(ctx.mjcf);
  sim::SimSettings load;
  load.missing_pinn = sim::MissingPinn::drop;  // a copied robot folder: its map's PINN is replaced
  ctx.robot = sim::Simulator(ctx.mjcf, load).description();  // the robot's own errors: InputError, exit 2
  ctx.out = fs::absolute(o.out);
  ctx.started = std::chrono::steady_clock::now();
  OutputCheck()
      .input("--robot", ctx.mjcf)
      .file("--robot", ctx.map_path)
      .dir("--out", ctx.out, {"metrics.json", "report.md", "report.html"})
      .check();
  ensure_dir(ctx.out);
  const DirLock lock(ctx.out, "adopt");
  init_map(ctx);
  using Stage = void (*)(Context&);
  static const Stage stages[] = {stage_survey, stage_calibrate, stage_bound, stage_data, stage_train,
                                 stage_tune,   stage_evaluate,  stage_report};
  for (std::size_t i = 0; i < std::size(stages); ++i) {
    stages[i](ctx);
    if (ctx.stops_after(adopt_stages()[i])) {
      ctx.say("stopped after " + adopt_stages()[i] + " (--stop-after)");
      return 0;
    }
    if (ctx.waiting) return 0;
  }
  return 0;
}

}  // namespace pinnpc::experiments
