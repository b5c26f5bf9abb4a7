#pragma once
// The tuning protocol of docs/tuning.md as a state machine, so that `pinnpc adopt` can advance
// every controller's search in lockstep (all variants' next points run as one batch of jobs):
//
//   coordinate search on log-scale multipliers of the variant's defaults, starting from the
//   defaults (every multiplier 1): for each parameter in turn try the best point × f, then ÷ f,
//   and move to the first that lowers the cost; a full pass without a move halves the step on
//   the log scale (f ← √f, f = 2 first); stops when `budget` evaluations are spent.
//
//   Optional starts (the robot's map's previous `tuned_gains` when `adopt` runs again): after
//   the defaults, each start that differs from the points before it is evaluated (from the
//   budget); the search then walks from the best point so far. A start names a subset of the
//   parameters (the others stay 1); a name outside them is dropped.
//
// Objective (tuning_cost): the mean over the cases of position RMSE in mm + orientation RMSE in
// mrad; a fall costs 200. scripts/tune.py runs the same search for Kirin's tables.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pinnpc::experiments::adoption {

using GainPoint = std::map<std::string, double>;  // multiplier name → value (> 0)

class CoordinateSearch {
 public:
  CoordinateSearch(std::vector<std::string> params, int budget, const std::vector<GainPoint>& starts = {});

  // The point to evaluate next; none when the budget is spent. Call report() with its cost
  // before asking again.
  std::optional<GainPoint> next() const;
  void report(double cost);

  bool done() const { return !next().has_value(); }
  int evaluations() const { return static_cast<int>(history_.size()); }
  const GainPoint& best() const { return best_; }
  double best_cost() const { return best_cost_; }
  double default_cost() const { return history_.empty() ? 0.0 : history_.front().second; }
  const std::vector<std::pair<GainPoint, double>>& history() const { return history_; }

  // A point without its multipliers equal to 1 (how a scenario's `gains:` and the map hold it).
  static GainPoint shown(const GainPoint& p);

 private:
  void advance();  // to the next candidate after a report

  std::vector<std::string> params_;
  int budget_;
  GainPoint best_;
  double best_cost_ = 0.0;
  double factor_ = 2.0;
  std::size_t param_ = 0;  // the parameter tried now
  int sign_ = 0;           // 0: × factor, 1: ÷ factor
  bool moved_in_pass_ = false;
  GainPoint candidate_;
  std::vector<GainPoint> starts_;  // the starts not yet evaluated, in order
  std::vector<std::pair<GainPoint, double>> history_;
};

// One run's figures as the tuning objective reads them.
struct RunFigures {
  bool fell = false;
  double rmse_position_m = 0.0, rmse_orientation_rad = 0.0;
};
double tuning_cost(const std::vector<RunFigures>& runs);

}  // namespace pinnpc::experiments::adoption
