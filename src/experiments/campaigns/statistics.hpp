#pragma once
// Uncertainty over seeds of a campaign's figures (docs/reproduce.md "Seeds"): the interval of a
// mean over seeds, the paired difference of two controllers with a bootstrap interval, and the
// `seeds` block of DIR/metrics.json built from the runs' entries.
//
// The random unit is the seed K: it selects the PINN trained with seed K (for the controllers that
// use the campaign's model) and the scenario seed (sensor noise, identification noise) of every
// controller. The cases are a fixed design, not a sample: an interval says how much another set of
// seeds would move the figure on these cases, not how it carries to other cases.
#include <nlohmann/json.hpp>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "experiments/campaigns/campaign.hpp"

namespace pinnpc::experiments {

// Two-sided 95 % quantile of Student's t with `dof` ≥ 1 degrees of freedom (tabulated to 30, a
// Cornish–Fisher expansion above: within 1e-3 of the exact value).
double student_t_975(int dof);

struct Interval {
  double mean = 0.0;
  double lo = 0.0, hi = 0.0;  // the 95 % interval
};

// Mean of `x` and its 95 % Student-t interval (mean ± t·s/√n); none for fewer than 2 values or a
// value that is not finite.
std::optional<Interval> t_interval(const std::vector<double>& x);

// A statistic of paired samples: the seeds' values of controller a and of controller b, one
// vector per seed (the cases of a set, in one order).
using PairedStatistic = double (*)(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
                                   const std::vector<int>& seeds);

// Percentile bootstrap over seeds: `resamples` draws of n seed indices with replacement from
// mt19937_64(seed), the statistic of each draw, the 2.5 and 97.5 percentiles (linear
// interpolation); `mean` is the statistic of the seeds as they are. None for fewer than 2 seeds
// or a statistic that is not finite.
std::optional<Interval> bootstrap_interval(const std::vector<std::vector<double>>& a,
                                           const std::vector<std::vector<double>>& b, PairedStatistic statistic,
                                           int resamples = 10000, unsigned long long seed = 1);

// Statistics for bootstrap_interval: the mean over the drawn seeds and the cases of a − b; the
// ratio of the means of a and b over the drawn seeds and the cases.
double mean_difference(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
                       const std::vector<int>& seeds);
double ratio_of_means(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b,
                      const std::vector<int>& seeds);

// One set of cases over seeds, wherever its figures came from (a campaign's runs, an adoption's
// evaluation): per controller label, values[label][seed − 1][case index] (NaN where a run gave
// none), every label × seed × case present.
using SeedValues = std::map<std::string, std::vector<std::vector<double>>>;
struct SeedTables {
  std::vector<std::string> labels;     // report order
  std::string method;                  // compared with every other label (method − other)
  SeedValues position;                 // m, position RMSE
  SeedValues orientation;              // rad, orientation RMSE
  std::map<std::string, int> falls;    // runs that fell, over every seed (absent: 0)
  // runs that stayed up with their largest position error above default_lost_tracking_m (a run's
  // metrics.json lost_tracking), over every seed (absent: 0)
  std::map<std::string, int> lost_tracking;
};

// The set's block: {cases, controllers: {LABEL: {position, orientation: {mean, ci95, per_seed},
// falls, lost_tracking}}, method_vs: {LABEL: {position, orientation: the paired comparison}}} — the intervals
// and the lead as described below.
nlohmann::json seed_set_statistics(const SeedTables& tables, const std::vector<std::string>& cases);
// The one-line description of those intervals that a `seeds` block carries as `intervals`.
std::string seed_intervals_text();

// The `seeds` block of DIR/metrics.json from every sim run's entry (each with its `seed`; every
// controller × case × seed present): per set (paper, trot_table) and per case, each controller's
// mean RMSEs over the seeds with their t-interval, and the method's paired difference to every
// other controller (method − other, with its bootstrap and t-intervals, the ratio of the means with
// its bootstrap interval, and which one leads at 95 %: "method", "other" or "none").
nlohmann::json seed_statistics(const Campaign& campaign, const std::vector<nlohmann::json>& runs, int seeds);

}  // namespace pinnpc::experiments
