#pragma once
// What a campaign measured (docs/reproduce.md, docs/outputs.md "Outputs of pinnpc reproduce"):
// each run's figures read back from its metrics.json and log.csv, the convergence times, and
// the claims of the paper computed from the runs — DIR/metrics.json. Numbers only; a figure that
// does not apply or is not finite is null.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "experiments/campaigns/campaign.hpp"

namespace pinnpc::experiments {

// Convergence time of one error-norm signal: samples e (≥ 0) at times t (s, increasing, from
// the start of the trot on). The window RMS at t_i is sqrt(mean of e_j² over t_i ≤ t_j < t_i +
// window_s); a window is complete when a sample lies at or beyond its end. The signal has
// converged at the first t_i from which every complete window's RMS is ≤ band; the result is
// t_i − t_0. None when no window is complete, or the last complete one is outside the band.
std::optional<double> convergence_time(const std::vector<double>& t, const std::vector<double>& e, double band,
                                       double window_s);

// The tracked phase of a run's log.csv (rows with tracking = 1): times from the trot start
// and the error norms ‖p − p_ref‖ (m) and ‖wrap(Θ − Θ_ref)‖ (rad, roll, pitch, yaw).
struct TrackedErrors {
  double trot_start_s = 0.0;          // t of the first tracked row (s of simulated time)
  std::vector<double> t;              // s after trot_start_s
  std::vector<double> position_m, orientation_rad;
  // kg, the simulator's payload mass and the controller's estimate per row (the log's mass_true,
  // mass_est; empty for a log without them)
  std::vector<double> mass_true_kg, mass_est_kg;
};

// The first time (s after the trot start) at which the payload's true mass differs from its
// value at the trot start by more than 1e-9 kg: a payload event during the trot; none if none.
std::optional<double> payload_change_time(const TrackedErrors& e);

// From `from` (s after the trot start) on: the time after `from` from which |estimate − truth|
// stays within `share` × truth (and at least `floor_kg`) to the end; none if the last sample is
// outside, or there are no samples after `from`.
std::optional<double> estimate_settling_time(const TrackedErrors& e, double from, double share = 0.05,
                                             double floor_kg = 0.5);
// Throws InputError(FILE, COLUMN, …) for a missing column or a row that is not numbers.
TrackedErrors read_tracked_errors(const std::filesystem::path& log_csv);

// One run's entry of DIR/metrics.json `runs` (reads DIR/runs/NAME; InputError if its files are
// missing or malformed).
nlohmann::json summarize_run(const std::filesystem::path& out, const CampaignJob& job, const Campaign& campaign);

// The `claims` block from the runs' entries of seed 1 (every sim run of seed 1 present; the
// `seeds` block, experiments/campaigns/statistics.hpp, has every seed).
nlohmann::json campaign_claims(const Campaign& campaign, const std::vector<nlohmann::json>& runs);

// The `campaign` block: the campaign's structure as the report script needs it (title,
// controllers in order with their values, cases, sets, headline, compare, convergence band,
// figures, video, model, log rate).
// `models`: the PINN of each seed (seed 1's first).
nlohmann::json campaign_json(const Campaign& campaign, const std::vector<std::string>& models, bool retrained);

}  // namespace pinnpc::experiments
