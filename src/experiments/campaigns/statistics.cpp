#include "experiments/campaigns/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace pinnpc::experiments {

using nlohmann::json;

double student_t_975(int dof) {
  static const double table[30] = {12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
                                   2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
                                   2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
  if (dof < 1) throw std::invalid_argument("student_t_975: dof must be >= 1");
  if (dof <= 30) return table[dof - 1];
  // Cornish–Fisher expansion of t's quantile around the normal's z = 1.959964.
  const double z = 1.959964, n = static_cast<double>(dof);
  const double z3 = z * z * z, z5 = z3 * z * z;
  return z + (z3 + z) / (4.0 * n) + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * n * n);
}

std::optional<Interval> t_interval(const std::vector<double>& x) {
  if (x.size() < 2) return std::nullopt;
  double sum = 0.0;
  for (double v : x) {
    if (!std::isfinite(v)) return std::nullopt;
    sum += v;
  }
  const double n = static_cast<double>(x.size()), mean = sum / n;
  double ss = 0.0;
  for (double v : x) ss += (v - mean) * (v - mean);
  const double half = student_t_975(static_cast<int>(x.size()) - 1) * std::sqrt(ss / (n - 1.0) / n);
  return Interval{mean, mean - half, mean + half};
}

double mean_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
                       const std::vector<int>& seeds) {
  double sum = 0.0;
  std::size_t n = 0;
  for (int s : seeds)
    for (std::size_t c = 0; c < a[s].size(); ++c, ++n) sum += a[s][c] - b[s][c];
  return n ? sum / static_cast<double>(n) : NAN;
}

double ratio_of_means(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
                      const std::vector<int>& seeds) {
  double sa = 0.0, sb = 0.0;
  for (int s : seeds)
    for (std::size_t c = 0; c < a[s].size(); ++c) {
      sa += a[s][c];
      sb += b[s][c];
    }
  return sb > 0.0 ? sa / sb : NAN;
}

namespace {

double percentile(std::vector<double>& sorted, double p) {
  const double pos = p * static_cast<double>(sorted.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  const std::size_t j = std::min(i + 1, sorted.size() - 1);
  return sorted[i] + (pos - static_cast<double>(i)) * (sorted[j] - sorted[i]);
}

}  // namespace

std::optional<Interval> bootstrap_interval(const std::vector<std::vector<double>>& a,
                                           const std::vector<std::vector<double>>& b, PairedStatistic statistic,
                                           int resamples, unsigned long long seed) {
  const int n = static_cast<int>(a.size());
  if (n < 2 || b.size() != a.size() || resamples < 1) return std::nullopt;
  std::vector<int> all(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) all[static_cast<std::size_t>(i)] = i;
  const double point = statistic(a, b, all);
  if (!std::isfinite(point)) return std::nullopt;
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::vector<double> stats;
  stats.reserve(static_cast<std::size_t>(resamples));
  std::vector<int> draw(static_cast<std::size_t>(n));
  for (int r = 0; r < resamples; ++r) {
    for (int& d : draw) d = pick(rng);
    const double v = statistic(a, b, draw);
    if (!std::isfinite(v)) return std::nullopt;
    stats.push_back(v);
  }
  std::sort(stats.begin(), stats.end());
  return Interval{point, percentile(stats, 0.025), percentile(stats, 0.975)};
}

namespace {

const char* const kKeys[2] = {"rmse_position_m", "rmse_orientation_rad"};
const char* const kNames[2] = {"position", "orientation"};

json interval_json(const std::optional<Interval>& i) {
  if (!i) return nullptr;
  return {{"mean", i->mean}, {"ci95", {i->lo, i->hi}}};
}

// values[label][seed − 1][case index] of `key` over `cases`; NaN where a value is null.
SeedValues seed_table(const Campaign& c, const std::vector<json>& runs, int seeds, const std::vector<std::string>& cases,
                     const char* key) {
  std::map<std::string, std::size_t> case_index;
  for (std::size_t i = 0; i < cases.size(); ++i) case_index[cases[i]] = i;
  SeedValues t;
  for (const auto& k : c.controllers)
    t[k.label].assign(static_cast<std::size_t>(seeds), std::vector<double>(cases.size(), NAN));
  std::map<std::string, int> seen;
  for (const json& r : runs) {
    if (r.at("kind") != "sim") continue;
    const auto it = case_index.find(r.at("case").get<std::string>());
    if (it == case_index.end()) continue;
    const int s = r.value("seed", 1);
    if (s < 1 || s > seeds) continue;
    const json& v = r.at(key);
    t.at(r.at("controller").get<std::string>())[static_cast<std::size_t>(s - 1)][it->second] =
        v.is_number() ? v.get<double>() : NAN;
    ++seen[r.at("controller").get<std::string>()];
  }
  for (const auto& k : c.controllers)
    if (seen[k.label] != seeds * static_cast<int>(cases.size()))
      throw std::logic_error("reproduce: seeds: runs of " + k.label + " are missing");
  return t;
}

// Each seed's mean over the cases.
std::vector<double> seed_means(const std::vector<std::vector<double>>& v) {
  std::vector<double> out;
  for (const auto& row : v) {
    double s = 0.0;
    for (double x : row) s += x;
    out.push_back(row.empty() ? NAN : s / static_cast<double>(row.size()));
  }
  return out;
}

json per_seed_json(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return a;
}

// The method's paired comparison with `other` (method − other).
json paired_json(const std::vector<std::vector<double>>& m, const std::vector<std::vector<double>>& o) {
  std::vector<double> diffs;  // each seed's mean difference
  for (std::size_t s = 0; s < m.size(); ++s) diffs.push_back(mean_difference(m, o, {static_cast<int>(s)}));
  const auto boot = bootstrap_interval(m, o, mean_difference);
  const auto tint = t_interval(diffs);
  const auto ratio = bootstrap_interval(m, o, ratio_of_means);
  std::vector<int> all;
  for (std::size_t s = 0; s < m.size(); ++s) all.push_back(static_cast<int>(s));
  const double d = mean_difference(m, o, all), r = ratio_of_means(m, o, all);
  std::string lead = "none";
  if (boot && tint && boot->hi < 0.0 && tint->hi < 0.0) lead = "method";
  if (boot && tint && boot->lo > 0.0 && tint->lo > 0.0) lead = "other";
  return {{"difference", std::isfinite(d) ? json(d) : json(nullptr)},
          {"difference_bootstrap_ci95", boot ? json{boot->lo, boot->hi} : json(nullptr)},
          {"difference_t_ci95", tint ? json{tint->lo, tint->hi} : json(nullptr)},
          {"ratio", std::isfinite(r) ? json(r) : json(nullptr)},
          {"ratio_bootstrap_ci95", ratio ? json{ratio->lo, ratio->hi} : json(nullptr)},
          {"per_seed_difference", per_seed_json(diffs)},
          {"lead", lead}};
}

// The sim runs of `label` on `cases` that fell and that lost tracking: every sim run has `fell`
// (a run without it throws), a run entry without `lost_tracking` counts as not lost.
std::pair<int, int> falls_and_lost_of(const std::vector<json>& runs, const std::string& label,
                                      const std::vector<std::string>& cases) {
  int fell = 0, lost = 0;
  for (const json& r : runs)
    if (r.at("kind") == "sim" && r.at("controller") == label &&
        std::find(cases.begin(), cases.end(), r.at("case").get<std::string>()) != cases.end()) {
      fell += r.at("fell").get<bool>() ? 1 : 0;
      lost += r.value("lost_tracking", false) ? 1 : 0;
    }
  return {fell, lost};
}

// One set's block of a campaign: its runs' tables, then seed_set_statistics.
json set_json(const Campaign& c, const std::vector<json>& runs, int seeds, const std::vector<std::string>& cases) {
  SeedTables t;
  t.method = c.method;
  for (const auto& k : c.controllers) t.labels.push_back(k.label);
  t.position = seed_table(c, runs, seeds, cases, kKeys[0]);
  t.orientation = seed_table(c, runs, seeds, cases, kKeys[1]);
  for (const auto& k : c.controllers)
    std::tie(t.falls[k.label], t.lost_tracking[k.label]) = falls_and_lost_of(runs, k.label, cases);
  return seed_set_statistics(t, cases);
}

}  // namespace

std::string seed_intervals_text() {
  return "mean: Student t over the seeds' means (95 %); method − other: percentile bootstrap over seeds (10000 "
         "resamples, mt19937_64(1)) and Student t on the seeds' mean differences; a lead holds when both exclude 0";
}

json seed_set_statistics(const SeedTables& t, const std::vector<std::string>& cases) {
  json controllers, paired;
  for (int q = 0; q < 2; ++q) {
    const SeedValues& v = q == 0 ? t.position : t.orientation;
    for (const std::string& label : t.labels) {
      const std::vector<double> means = seed_means(v.at(label));
      json e = interval_json(t_interval(means));
      if (e.is_null()) e = {{"mean", std::isfinite(means[0]) ? json(means[0]) : json(nullptr)}, {"ci95", nullptr}};
      e["per_seed"] = per_seed_json(means);
      controllers[label][kNames[q]] = e;
      if (label != t.method) paired[label][kNames[q]] = paired_json(v.at(t.method), v.at(label));
    }
  }
  for (const std::string& label : t.labels) {
    const auto f = t.falls.find(label);
    controllers[label]["falls"] = f == t.falls.end() ? 0 : f->second;
    const auto l = t.lost_tracking.find(label);
    controllers[label]["lost_tracking"] = l == t.lost_tracking.end() ? 0 : l->second;
  }
  return {{"cases", cases}, {"controllers", controllers}, {"method_vs", paired}};
}

json seed_statistics(const Campaign& c, const std::vector<json>& runs, int seeds) {
  json sets = {{"paper", set_json(c, runs, seeds, c.paper_set)}, {"trot_table", set_json(c, runs, seeds, c.table_set)}};
  json by_case;
  for (const auto& cs : c.cases) by_case[cs.name] = set_json(c, runs, seeds, {cs.name});
  return {{"count", seeds},
          {"method", c.method},
          {"intervals", seed_intervals_text()},
          {"sets", sets},
          {"by_case", by_case}};
}

}  // namespace pinnpc::experiments
