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

#include "experiments/campaign.hpp"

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
};
// Throws InputError(FILE, COLUMN, …) for a missing column or a row that is not numbers.
TrackedErrors read_tracked_errors(const std::filesystem::path& log_csv);

// One run's entry of DIR/metrics.json `runs` (reads DIR/runs/NAME; InputError if its files are
// missing or malformed).
nlohmann::json summarize_run(const std::filesystem::path& out, const CampaignJob& job, const Campaign& campaign);

// The `claims` block from the runs' entries of seed 1 (every sim run of seed 1 present; the
// `seeds` block, experiments/campaign_statistics.hpp, has every seed).
nlohmann::json campaign_claims(const Campaign& campaign, const std::vector<nlohmann::json>& runs);

// The `campaign` block: the campaign's structure as the report script needs it (title,
// controllers in order with their values, cases, sets, headline, compare, convergence band,
// figures, video, model, log rate).
// `models`: the PINN of each seed (seed 1's first).
nlohmann::json campaign_json(const Campaign& campaign, const std::vector<std::string>& models, bool retrained);

}  // namespace pinnpc::experiments
