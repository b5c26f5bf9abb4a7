#include "experiments/campaigns/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.hpp"
#include "common/robot_description.hpp"
#include "common/rotation.hpp"
#include "experiments/campaigns/runs.hpp"
#include "experiments/scenario/metrics.hpp"
#include "experiments/scenario/scenario.hpp"

namespace pinnpc::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json finite_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
json optional_json(const std::optional<double>& v) { return v ? finite_or_null(*v) : json(nullptr); }

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), "", "expected the run's file, got none (an incomplete run folder)");
  try {
    return json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(file.string(), "", std::string("expected JSON, got a parse error: ") + e.what());
  }
}

// metrics[key] as a number; null (absent, null) → NaN.
double number_of(const json& j, const std::string& key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<double>() : NAN;
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) out.push_back(cell);
  return out;
}

// Mean over `cases` of 100 (1 − a/b), a and b the two controllers' RMSE of `key` in each case.
json mean_gain(const std::map<std::string, const json*>& a, const std::map<std::string, const json*>& b,
               const std::vector<std::string>& cases, const std::string& key) {
  double sum = 0.0;
  for (const std::string& c : cases) {
    const double ra = number_of(*a.at(c), key), rb = number_of(*b.at(c), key);
    if (!(rb > 0.0) || !std::isfinite(ra)) return nullptr;
    sum += 100.0 * (1.0 - ra / rb);
  }
  return finite_or_null(sum / static_cast<double>(cases.size()));
}

json rmse_means(const std::map<std::string, const json*>& runs, const std::vector<std::string>& cases) {
  double p = 0.0, o = 0.0;
  int fell = 0;
  for (const std::string& c : cases) {
    p += number_of(*runs.at(c), "rmse_position_m");
    o += number_of(*runs.at(c), "rmse_orientation_rad");
    fell += runs.at(c)->at("fell").get<bool>() ? 1 : 0;
  }
  const double n = static_cast<double>(cases.size());
  return {{"position_m", finite_or_null(p / n)}, {"orientation_rad", finite_or_null(o / n)}, {"fell", fell}};
}

// The run entries of sim runs by controller label, then case name.
using RunIndex = std::map<std::string, std::map<std::string, const json*>>;

RunIndex index_runs(const Campaign& c, const std::vector<json>& runs) {
  RunIndex idx;
  for (const json& r : runs)
    if (r.at("kind") == "sim" && r.value("seed", 1) == 1) idx[r.at("controller").get<std::string>()][r.at("case").get<std::string>()] = &r;
  for (const auto& k : c.controllers)
    for (const auto& cs : c.cases)
      if (!idx[k.label].count(cs.name))
        throw std::logic_error("reproduce: claims: the run " + k.label + "/" + cs.name + " is missing");
  return idx;
}

json gain_pair(const RunIndex& idx, const std::string& a, const std::string& b, const std::vector<std::string>& cases) {
  return {{"position", mean_gain(idx.at(a), idx.at(b), cases, "rmse_position_m")},
          {"orientation", mean_gain(idx.at(a), idx.at(b), cases, "rmse_orientation_rad")}};
}

// Axes (of 3) on which the method's headline RMSE is below the baseline's.
json axes_better(const RunIndex& idx, const Campaign& c) {
  const json& m = *idx.at(c.method).at(c.headline);
  const json& b = *idx.at(c.baseline).at(c.headline);
  auto count = [&](const char* key) {
    int n = 0;
    for (int i = 0; i < 3; ++i) n += m.at(key).at(i).get<double>() < b.at(key).at(i).get<double>() ? 1 : 0;
    return n;
  };
  return {{"position", count("rmse_xyz_m")}, {"orientation", count("rmse_rpy_rad")}};
}

json convergence_claims(const RunIndex& idx, const Campaign& c, json& claims) {
  json both, by_norm, by_case;
  for (const auto& k : c.controllers) {
    const json& conv = idx.at(k.label).at(c.headline)->at("convergence_s");
    both[k.label] = conv.at("both");
    by_norm[k.label] = {{"position", conv.at("position")}, {"orientation", conv.at("orientation")}};
    for (const std::string& cs : c.paper_set) by_case[k.label][cs] = idx.at(k.label).at(cs)->at("convergence_s").at("both");
  }
  claims["convergence_time_by_norm_s"] = by_norm;
  claims["convergence_time_s_by_case"] = by_case;
  return both;
}

}  // namespace

std::optional<double> convergence_time(const std::vector<double>& t, const std::vector<double>& e, double band,
                                       double window_s) {
  const std::size_t n = std::min(t.size(), e.size());
  if (n == 0) return std::nullopt;
  std::vector<double> prefix(n + 1, 0.0);  // prefix sums of e²
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + e[i] * e[i];
  std::optional<std::size_t> last_complete, last_outside;
  std::size_t end = 0;  // first sample at or beyond the window's end
  for (std::size_t i = 0; i < n; ++i) {
    end = std::max(end, i + 1);
    while (end < n && t[end] < t[i] + window_s - 1e-9) ++end;
    if (end >= n) break;  // no sample at or beyond the end: this and later windows are incomplete
    last_complete = i;
    const double rms = std::sqrt((prefix[end] - prefix[i]) / static_cast<double>(end - i));
    if (!(rms <= band)) last_outside = i;
  }
  if (!last_complete) return std::nullopt;
  if (!last_outside) return 0.0;
  if (*last_outside == *last_complete) return std::nullopt;
  return t[*last_outside + 1] - t[0];
}

TrackedErrors read_tracked_errors(const fs::path& log_csv) {
  std::ifstream in(log_csv);
  std::string line;
  if (!in || !std::getline(in, line)) throw InputError(log_csv.string(), "", "expected a CSV header, got none");
  const std::vector<std::string> header = split_csv_line(line);
  const std::vector<std::string> need = {"t",      "tracking", "px",     "py",        "pz",        "roll",     "pitch",
                                         "yaw",    "ref_px",   "ref_py", "ref_pz",    "ref_roll",  "ref_pitch", "ref_yaw"};
  std::vector<std::size_t> col;
  for (const std::string& name : need) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw InputError(log_csv.string(), name, "expected this column, got a header without it");
    col.push_back(static_cast<std::size_t>(it - header.begin()));
  }
  TrackedErrors out;
  // the payload's columns, when the log has them
  const auto mt = std::find(header.begin(), header.end(), "mass_true");
  const auto me = std::find(header.begin(), header.end(), "mass_est");
  const bool masses = mt != header.end() && me != header.end();
  const std::size_t col_mt = masses ? static_cast<std::size_t>(mt - header.begin()) : 0;
  const std::size_t col_me = masses ? static_cast<std::size_t>(me - header.begin()) : 0;
  bool started = false;
  for (int row = 2; std::getline(in, line); ++row) {
    const std::vector<std::string> cells = split_csv_line(line);
    double v[14];
    for (std::size_t k = 0; k < need.size(); ++k) {
      char* end = nullptr;
      const char* s = col[k] < cells.size() ? cells[col[k]].c_str() : "";
      v[k] = std::strtod(s, &end);
      if (end == s) throw InputError(log_csv.string(), "line " + std::to_string(row) + ": " + need[k], "expected a number");
    }
    if (v[1] < 0.5) continue;
    if (!started) out.trot_start_s = v[0];
    started = true;
    const Vec3 dp(v[2] - v[8], v[3] - v[9], v[4] - v[10]);
    const Vec3 dth = wrap_angles(Vec3(v[5] - v[11], v[6] - v[12], v[7] - v[13]));
    out.t.push_back(v[0] - out.trot_start_s);
    out.position_m.push_back(dp.norm());
    out.orientation_rad.push_back(dth.norm());
    if (masses) {
      const auto number = [&](std::size_t c, const char* name) {
        char* end = nullptr;
        const char* s = c < cells.size() ? cells[c].c_str() : "";
        const double v = std::strtod(s, &end);
        if (end == s) throw InputError(log_csv.string(), "line " + std::to_string(row) + ": " + name, "expected a number");
        return v;
      };
      out.mass_true_kg.push_back(number(col_mt, "mass_true"));
      out.mass_est_kg.push_back(number(col_me, "mass_est"));
    }
  }
  return out;
}

std::optional<double> payload_change_time(const TrackedErrors& e) {
  for (std::size_t i = 1; i < e.mass_true_kg.size(); ++i)
    if (std::abs(e.mass_true_kg[i] - e.mass_true_kg[0]) > 1e-9) return e.t[i];
  return std::nullopt;
}

std::optional<double> estimate_settling_time(const TrackedErrors& e, double from, double share, double floor_kg) {
  const std::size_t n = std::min(e.mass_true_kg.size(), e.mass_est_kg.size());
  std::optional<std::size_t> first, last_outside;
  for (std::size_t i = 0; i < n; ++i) {
    if (e.t[i] < from) continue;
    if (!first) first = i;
    const double band = std::max(share * e.mass_true_kg[i], floor_kg);
    if (!(std::abs(e.mass_est_kg[i] - e.mass_true_kg[i]) <= band)) last_outside = i;
  }
  if (!first) return std::nullopt;
  if (!last_outside) return 0.0;
  if (*last_outside + 1 >= n) return std::nullopt;
  return e.t[*last_outside + 1] - from;
}

json summarize_run(const fs::path& out, const CampaignJob& job, const Campaign& c) {
  const fs::path dir = run_dir(out, job);
  const json m = read_json(dir / "metrics.json");
  const CampaignCase& cs = *c.find_case(job.case_name);
  json r = {{"name", job.name},
            {"kind", job.kind == JobKind::sim ? "sim" : "identify"},
            {"case", cs.name},
            {"seed", job.seed},
            {"dir", "runs/" + job.name},
            {"payload_mass_kg", cs.mass_kg},
            {"payload_com_offset_m", to_json(cs.com_offset_B)}};
  if (job.kind == JobKind::identify) {
    r["identification"] = m.at("identification");
    return r;
  }
  r["controller"] = job.controller;
  r["fell"] = m.at("fell").get<bool>();
  // A run written before session 23 has no `lost_tracking`: the runner's rule on its largest
  // error with the campaign robot's threshold.
  r["lost_tracking"] = m.contains("lost_tracking")
                           ? m.at("lost_tracking").get<bool>()
                           : m.at("max_position_error_m").is_number() &&
                                 lost_tracking(r["fell"].get<bool>(), m.at("max_position_error_m").get<double>(),
                                               default_lost_tracking_m(robot_description(c.robot)));
  for (const char* key : {"fell_time_s", "rmse_position_m", "rmse_orientation_rad", "rmse_xyz_m", "rmse_rpy_rad",
                          "max_position_error_m"})
    r[key] = m.at(key);
  const json& mpc = m.at("mpc_ms");
  r["mpc_ms_median"] = mpc.is_object() ? mpc.value("median", json(nullptr)) : json(nullptr);
  r["mpc_ms_p99"] = mpc.is_object() ? mpc.value("p99", json(nullptr)) : json(nullptr);
  r["realtime_factor"] = m.at("realtime_factor");
  r["loop_profile_us"] = m.contains("loop_profile_us") ? m.at("loop_profile_us") : json(nullptr);
  r["motor_saturation_share"] = m.contains("motor_saturation") ? m.at("motor_saturation").at("share") : json(nullptr);
  r["identification"] = m.contains("identification") ? m.at("identification") : json(nullptr);
  const TrackedErrors e = read_tracked_errors(dir / "log.csv");
  r["trot_start_s"] = e.t.empty() ? json(nullptr) : json(e.trot_start_s);
  const bool fell = r["fell"].get<bool>();
  const auto pos = fell ? std::nullopt : convergence_time(e.t, e.position_m, c.convergence.position_m, c.convergence.window_s);
  const auto ori = fell ? std::nullopt
                        : convergence_time(e.t, e.orientation_rad, c.convergence.orientation_rad, c.convergence.window_s);
  json both = nullptr;  // both norms inside their bands: the later of the two
  if (pos && ori) both = std::max(pos.value(), ori.value());
  r["convergence_s"] = {{"position", optional_json(pos)}, {"orientation", optional_json(ori)}, {"both", both}};
  // A payload changed during the trot (an event): the convergence from the change on, and when
  // the controller's payload estimate settled within 5 % of the new truth (docs/reproduce.md
  // "Convergence after a payload change")
  if (const auto change = payload_change_time(e)) {
    TrackedErrors after;
    for (std::size_t i = 0; i < e.t.size(); ++i)
      if (e.t[i] >= *change) {
        after.t.push_back(e.t[i] - *change);
        after.position_m.push_back(e.position_m[i]);
        after.orientation_rad.push_back(e.orientation_rad[i]);
      }
    const auto p2 = fell ? std::nullopt : convergence_time(after.t, after.position_m, c.convergence.position_m, c.convergence.window_s);
    const auto o2 =
        fell ? std::nullopt : convergence_time(after.t, after.orientation_rad, c.convergence.orientation_rad, c.convergence.window_s);
    json both2 = nullptr;
    if (p2 && o2) both2 = std::max(p2.value(), o2.value());
    r["payload_change_s"] = *change;
    r["convergence_after_change_s"] = {{"position", optional_json(p2)}, {"orientation", optional_json(o2)}, {"both", both2}};
    r["estimate_settled_after_change_s"] = fell ? json(nullptr) : optional_json(estimate_settling_time(e, *change));
  }
  if (job.video) r["video"] = {{"file", "runs/" + job.name + "/video.mp4"}, {"frames", m.at("video").at("frames")}};
  return r;
}

// A controller's computation over its runs (claims.compute, docs/outputs.md): the median over
// the runs of each run's MPC update median and p99, real-time factor and loop profile stages.
json compute_claims(const std::map<std::string, const json*>& runs) {
  const auto median_of = [&](const auto& value) {
    std::vector<double> v;
    for (const auto& [name, run] : runs) {
      const json x = value(*run);
      if (x.is_number()) v.push_back(x.get<double>());
    }
    return v.empty() ? json(nullptr) : json(timing_stats(std::move(v)).median);
  };
  json out = {{"mpc_ms_median", median_of([](const json& r) { return r.at("mpc_ms_median"); })},
              {"mpc_ms_p99", median_of([](const json& r) { return r.value("mpc_ms_p99", json(nullptr)); })},
              {"realtime_factor", median_of([](const json& r) { return r.value("realtime_factor", json(nullptr)); })}};
  json profile;
  for (const char* stage : {"simulator_measure", "simulator_step", "controller", "estimator", "mpc", "controller_other",
                            "observer", "total"})
    profile[stage] = median_of([stage](const json& r) {
      const json p = r.value("loop_profile_us", json(nullptr));
      return p.is_object() ? p.value(stage, json(nullptr)) : json(nullptr);
    });
  out["loop_profile_us"] = profile;
  return out;
}

json campaign_claims(const Campaign& c, const std::vector<json>& runs) {
  const RunIndex idx = index_runs(c, runs);
  json claims;
  claims["method"] = c.method;
  claims["baseline"] = c.baseline;
  claims["rmse_gain_vs_" + c.baseline + "_pct"] = gain_pair(idx, c.method, c.baseline, c.paper_set);
  json by_case, of_method, paper, table, falls, lost, mpc, compute;
  for (const std::string& cs : c.paper_set) by_case[cs] = gain_pair(idx, c.method, c.baseline, {cs});
  for (const auto& k : c.controllers) {
    if (k.label != c.method) of_method[k.label] = gain_pair(idx, c.method, k.label, c.paper_set);
    paper[k.label] = rmse_means(idx.at(k.label), c.paper_set);
    table[k.label] = rmse_means(idx.at(k.label), c.table_set);
    std::vector<double> ms;
    int fell = 0, lost_tracking = 0;
    for (const auto& [name, run] : idx.at(k.label)) {
      fell += run->at("fell").get<bool>() ? 1 : 0;
      lost_tracking += run->value("lost_tracking", false) ? 1 : 0;
      if (run->at("mpc_ms_median").is_number()) ms.push_back(run->at("mpc_ms_median").get<double>());
    }
    falls[k.label] = fell;
    lost[k.label] = lost_tracking;
    mpc[k.label] = ms.empty() ? json(nullptr) : json(timing_stats(ms).median);
    compute[k.label] = compute_claims(idx.at(k.label));
  }
  claims["rmse_gain_vs_" + c.baseline + "_pct_by_case"] = by_case;
  claims["rmse_gain_of_method_pct"] = of_method;
  claims["rmse_paper"] = paper;
  claims["rmse_table"] = table;
  claims["axes_better_than_baseline"] = axes_better(idx, c);
  claims["convergence_time_s"] = convergence_claims(idx, c, claims);
  claims["falls"] = falls;
  claims["lost_tracking"] = lost;  // runs that stayed up with their largest error above the robot's threshold
  claims["mpc_ms_median"] = mpc;
  claims["compute"] = compute;
  claims["identification"] = nullptr;
  for (const json& r : runs)
    if (r.at("kind") == "identify") {
      json id = r.at("identification");
      id["case"] = r.at("case");
      claims["identification"] = id;
    }
  return claims;
}

json campaign_json(const Campaign& c, const std::vector<std::string>& models, bool retrained) {
  json controllers = json::array(), cases = json::array();
  for (const auto& k : c.controllers) controllers.push_back({{"label", k.label}, {"controller", k.value_yaml}});
  for (const auto& k : c.cases)
    cases.push_back({{"name", k.name}, {"mass_kg", k.mass_kg}, {"com_offset_m", to_json(k.com_offset_B)}});
  json j = {{"title", c.title},
            {"config", c.file},
            {"method", c.method},
            {"baseline", c.baseline},
            {"compare", c.compare},
            {"controllers", controllers},
            {"cases", cases},
            {"sets", {{"paper", c.paper_set}, {"trot_table", c.table_set}}},
            {"headline", c.headline},
            {"identification_case", c.identification_case},
            {"convergence",
             {{"position_m", c.convergence.position_m},
              {"orientation_rad", c.convergence.orientation_rad},
              {"window_s", c.convergence.window_s}}},
            {"figures", c.figures},
            {"log_rate_hz", c.log_rate_hz},
            {"trot_duration_s", c.trot_duration_s ? json(*c.trot_duration_s) : json(nullptr)},
            {"report", c.report},
            {"seeds", models.size()},
            {"model", {{"file", models.front()}, {"seed_files", models}, {"retrained", retrained}}}};
  json seeded = json::object();  // seeded_models: each label's model per seed
  for (const std::string& label : c.seeded_models) {
    json files = json::array();
    for (std::size_t k = 1; k <= models.size(); ++k)
      files.push_back(seed_model_file(c.controller(label)->config.model, static_cast<int>(k)));
    seeded[label] = files;
  }
  if (!c.seeded_models.empty()) j["model"]["controller_seed_files"] = seeded;
  j["video"] = c.video ? json{{"controller", c.video->controller}, {"case", c.video->case_name},
                              {"file", "video/" + c.video->file}}
                       : json(nullptr);
  return j;
}

}  // namespace pinnpc::experiments
