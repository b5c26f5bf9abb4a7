// `pinnpc adopt` stage 8: DIR/metrics.json (every stage's figures, the evaluation's means and
// ratios, the acceptance checks of docs/adopt.md) and the report drawn by scripts/adopt_report.py.
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "experiments/adopt/stages.hpp"
#include "experiments/scenario/controller_registry.hpp"
#include "experiments/campaigns/process.hpp"

namespace pinnpc::experiments::adoption {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Mean position and orientation RMSE, falls and lost tracking of one controller's rows.
json means(const json& rows) {
  double p = 0.0, o = 0.0, sat = 0.0;
  int falls = 0, lost = 0, n = 0;
  for (const json& r : rows) {
    ++n;
    if (r.contains("motor_saturation")) sat += r["motor_saturation"].value("share", 0.0);
    if (r["fell"].get<bool>()) ++falls;
    if (r.value("lost_tracking", false)) ++lost;
    p += r["rmse_position_m"].is_number() ? r["rmse_position_m"].get<double>() : 0.0;
    o += r["rmse_orientation_rad"].is_number() ? r["rmse_orientation_rad"].get<double>() : 0.0;
  }
  return {{"cases", n}, {"falls", falls}, {"lost_tracking", lost}, {"rmse_position_m", p / n}, {"rmse_orientation_rad", o / n},
          {"motor_saturation_share", sat / n}};
}

double ratio(const json& a, const json& b, const char* key) { return a[key].get<double>() / b[key].get<double>(); }

// Means per controller and estimator, the ratios the acceptance reads, and the checks.
json summary(const json& evaluation) {
  const std::string& method = variant_name(VariantId::opi_pinnpc);
  const std::vector<std::string> bases = {variant_name(VariantId::opi_cmpc), variant_name(VariantId::opi_srb)};
  json s = json::object();
  for (const auto& [name, per] : evaluation["controllers"].items())
    for (const auto& [est, rows] : per.items())
      if (est != "seeds") s[name][est] = means(rows);
  json checks = json::object();
  int falls = 0;
  for (const auto& [name, per] : s.items()) falls += per["kf"]["falls"].get<int>();
  checks["falls_kf"] = falls;
  json kf_gt = json::object();
  double worst = 0.0;
  const bool with_truth = s[method].contains("ground_truth");  // not with --quick
  for (const auto& [name, per] : s.items()) {
    if (!with_truth) break;
    const double r = ratio(per["kf"], per["ground_truth"], "rmse_position_m");
    kf_gt[name] = r;
    worst = std::max(worst, r);
  }
  checks["kf_over_ground_truth_position"] = kf_gt;
  checks["kf_over_ground_truth_position_max"] = with_truth ? json(worst) : json(nullptr);
  const json& pinn = s[method]["kf"];
  for (const std::string& base : bases)
    for (const char* key : {"rmse_position_m", "rmse_orientation_rad"})
      checks[method + "_over_" + base][key] = ratio(pinn, s[base]["kf"], key);
  bool pass = with_truth && worst <= 1.3;
  if (!evaluation.contains("seeds")) {
    pass = pass && falls == 0;
    for (const std::string& base : bases)
      for (const char* key : {"rmse_position_m", "rmse_orientation_rad"})
        pass = pass && checks[method + "_over_" + base][key].get<double>() <= 0.9;
  } else {
    // --seeds N: the falls of every seed's kf runs; the ratios are the ratios of the means over the
    // seeds (seed 1's alone stay above), each with its bootstrap interval and which one leads;
    // `targets_met_at_95`: every ratio's interval below 0.9 as well
    const json& set = evaluation["seeds"]["set"];
    int all_falls = 0;
    for (const auto& [name, c] : set["controllers"].items()) all_falls += c["falls"].get<int>();
    json over = json::object();
    bool sure = true;
    for (const std::string& base : bases)
      for (const char* q : {"position", "orientation"}) {
        const json& p = set["method_vs"][base][q];
        over[method + "_over_" + base][q] = {
            {"ratio", p["ratio"]}, {"ratio_ci95", p["ratio_bootstrap_ci95"]}, {"lead", p["lead"]}};
        pass = pass && p["ratio"].is_number() && p["ratio"].get<double>() <= 0.9;
        sure = sure && p["ratio_bootstrap_ci95"].is_array() && p["ratio_bootstrap_ci95"][1].get<double>() <= 0.9;
      }
    pass = pass && all_falls == 0;
    checks["seeds"] = {{"count", evaluation["seeds"]["count"]}, {"falls_kf", all_falls}, {"ratios", over}};
    checks["targets_met_at_95"] = pass && sure;
  }
  checks["all_targets_met"] = pass;
  return {{"means", s}, {"checks", checks}};
}

void add_if_present(json& m, const char* key, const fs::path& file) {
  if (fs::exists(file)) m[key] = read_json_file(file);
}

}  // namespace

void stage_report(Context& ctx) {
  ctx.stage(8, "metrics.json and the report");
  json m = {{"robot", {{"mjcf", ctx.mjcf},
                       {"map", ctx.map_path},
                       {"mass_kg", ctx.robot.mass_total},
                       {"stand_height_m", ctx.robot.stand_height},
                       {"knee", ctx.robot.knee == KneeType::prismatic ? "prismatic" : "revolute"}}},
            {"quick", ctx.options.quick},
            {"budget", ctx.options.budget}};
  add_if_present(m, "map_files", ctx.out / "map.json");
  add_if_present(m, "survey", ctx.out / "survey.json");
  add_if_present(m, "calibration", ctx.out / "calibration.json");
  add_if_present(m, "bound", ctx.out / "bound.json");
  add_if_present(m, "labels", ctx.out / "data" / "labels.json");
  add_if_present(m, "train", ctx.out / "train.json");
  add_if_present(m, "tuning", ctx.out / "tune.json");
  const json evaluation = read_json_file(ctx.out / "evaluation.json");
  m["evaluation"] = evaluation;
  m["summary"] = summary(evaluation);
  m["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - ctx.started).count();
  write_json_file(ctx.out / "metrics.json", m);
  const std::string case4 = evaluation["cases"][3]["name"].get<std::string>();
  const std::string& method = variant_name(VariantId::opi_pinnpc);
  const fs::path video = ctx.out / "eval" / "runs" / "kf" / method / case4 / "video.mp4";
  if (fs::exists(video)) {
    ensure_dir(ctx.out / "video");
    write_atomic_with(ctx.out / "video" / (method + ".mp4"), [&](const fs::path& tmp) {
      fs::copy_file(video, tmp, fs::copy_options::overwrite_existing);
    });
  }
  const std::vector<std::string> cmd = {ctx.options.python, ctx.options.report_script, ctx.out.string(), "--command",
                                        ctx.options.command};
  const ProcessResult r = run_process(cmd, ctx.out / "report.log");
  if (!r.ok())
    throw std::runtime_error("adopt: report (" + ctx.options.report_script + "): " + last_line(ctx.out / "report.log"));
  const json& checks = m["summary"]["checks"];
  ctx.say("wrote " + (ctx.out / "report.html").string() + "; targets " +
          (checks["all_targets_met"].get<bool>() ? "met" : "not all met (report.md says which)") + "; map " +
          ctx.map_path);
}

}  // namespace pinnpc::experiments::adoption
