#pragma once
// What a robot is, measured from its MJCF, and the estimator's calibration on it: the first two
// steps of `pinnpc adopt` (docs/robots.md "Your own robot", docs/estimator.md "Calibration on
// another robot"). Both run the robot in the simulator with the existing controllers (the
// `stand` controller; cmpc with the true payload mass on the ground truth) and read the
// simulator's truth where a survey needs it; both are deterministic (fixed seeds, sequential
// runs) and sized for adopt's --quick (seconds to a minute on one core for a 13 kg robot).
//
// Frames and units: SI; world z up; the floor is the model's plane at z = 0 (flat ground);
// joint efforts in N·m (hinges) or N (slides); joints and legs in RobotMeasurement order
// (legs LF, RF, LH, RH; HAA, HFE, KFE).
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/estimator_calibration.hpp"
#include "common/types.hpp"

namespace pinnpc::experiments {

struct SurveyOptions {
  int payload_steps = 4;              // stand runs at k / payload_steps × the payload bound, k = 0 … payload_steps (≥ 1)
  double stand_time = 1.5;            // s, > average_time: each stand run
  double average_time = 0.5;          // s, > 0: the run's last part, read for contacts and efforts
  double search_factor = 3.0;         // ≥ 1: look for the largest standing payload up to this × the bound
  double search_resolution = 0.05;    // (0, 1]: bisect it to this fraction of the bound
  double saturation = 0.98;           // (0, 1]: a joint is at its limit when its peak |τ| ≥ this × effort_limit
  // Throws InputError("survey options", "<field>", "expected …, got …").
  void validate() const;
};

// One stand run: the `stand` controller told the payload mass (centred payload), the robot
// standing for stand_time; contacts and efforts over the last average_time.
struct StandRun {
  double payload_kg = 0.0;                  // kg
  bool fell = false;                        // the fall check of the runner (closed_loop/loop.hpp)
  bool saturated = false;                   // a joint's peak |τ| reached saturation × its limit
  std::array<double, kNumLegs> penetration_m{};   // m, mean per foot (simulator truth)
  std::array<double, kNumLegs> normal_force_N{};  // N, mean per foot (simulator truth)
  Vec12 peak_effort = Vec12::Zero();        // N·m | N, per joint, peak |τ| applied
  int first_saturated_joint = -1;           // the joint (0 … 11) that reached saturation first in the window; -1: none
  double base_height_m = 0.0;               // m, mean base (torso origin) height
  nlohmann::json to_json() const;
};

struct RobotSurvey {
  std::string model_file;                   // the MJCF surveyed
  double mass_kg = 0.0;                     // kg, the robot without payload
  double leg_mass_kg = 0.0;                 // kg, mean over the legs
  std::string knee;                         // "revolute" | "prismatic"
  double foot_radius_m = 0.0;               // m
  double payload_bound_kg = 0.0;            // kg, the map's payload_mass_max (or its default)
  // m, signed: the MJCF keyframe's lowest foot-sphere bottom above the floor (negative: below)
  double keyframe_foot_clearance_m = 0.0;
  bool keyframe_corrected = false;          // the simulator moved the base to put the feet on the floor
  double stand_height_m = 0.0;              // m, base height with the feet on the floor (the robot's standing height)
  std::vector<StandRun> stands;             // the payload ladder 0 … bound, then the search beyond it
  double penetration_unloaded_m = 0.0;      // m, mean foot penetration standing without payload
  double penetration_at_bound_m = 0.0;      // m, mean foot penetration standing with the bound
  double normal_force_at_bound_N = 0.0;     // N, mean per foot
  double contact_stiffness_secant_N_per_m = 0.0;   // N/m, normal force / penetration at the bound
  double contact_stiffness_tangent_N_per_m = 0.0;  // N/m, slope of force on penetration over the ladder (least squares)
  Vec12 effort_at_bound = Vec12::Zero();    // N·m | N, per joint, peak |τ| standing with the bound
  Vec12 effort_limit = Vec12::Zero();       // N·m | N, per joint
  Vec12 headroom = Vec12::Zero();           // 1 − effort / limit per joint, standing with the bound (< 0: over)
  double min_headroom = 0.0;                // the smallest of headroom
  std::string min_headroom_joint;           // its joint's name in the model
  bool bound_standable = false;             // stands with the bound: no fall, no joint at its limit
  // kg, the largest payload found to stand (no fall, no joint at its limit) within
  // search_factor × the bound, to search_resolution × the bound
  double max_standing_payload_kg = 0.0;
  // What stops the next payload: "effort limit of <joint>", "fall", or "none within <kg> kg"
  std::string max_standing_payload_limit;
  nlohmann::json to_json() const;
};

// Measures the robot at `mjcf`: loads it (the simulator checks the conventions: docs/robots.md;
// a broken model throws InputError(file, part, …)), reads masses and the keyframe, then stands it
// with the payload ladder and searches for the largest payload it stands with. Deterministic.
RobotSurvey survey_robot(const std::string& mjcf, const SurveyOptions& options = {});

struct EstimatorCalibrationOptions {
  // payloads of the fit runs, × the robot's mass (clipped to the payload bound), each ≥ 0
  std::vector<double> fit_payload_ratios = {0.2, 0.8};
  double holdout_payload_ratio = 0.5;   // ≥ 0: the held-out run's payload, × the robot's mass
  double trot_time = 3.0;               // s, > 0: trot per run (after the controller's 0.5 s stand)
  double speed_froude = 0.104;          // > 0: trot speed / √(g h) (h: standing height; Kirin's 0.2 m/s at 0.38 m)
  double stance_settle = 0.03;          // s, ≥ 0: stance samples from this long after the planned touchdown …
  double stance_margin = 0.02;          // s, ≥ 0: … to this long before the planned lift-off
  bool sensor_noise = true;             // docs/ident.md's sensor noise on (the filter sees what a robot's sensors give)
  // The touchdown trust ramp's scan: ramps from ramp_scan_step to ramp_scan_max_fraction × the
  // planned stance time, in steps of ramp_scan_step (s, > 0; fraction in (0, 1])
  double ramp_scan_step = 0.01;
  double ramp_scan_max_fraction = 0.75;
  double closed_loop_time = 10.0;       // s, > 0: the closed-loop check's trot per fit payload (the evaluation's length)
  // The closed-loop check's seeds (sensor noise and identification) per fit payload, 1–10: one
  // seed's ranking of two filters is noise (kirin-light: scanned ramp 1.8 % better than the
  // incumbent with the first seed, 1.4–13.7 % worse with each of the next five; docs/estimator.md)
  int closed_loop_seeds = 3;
  // [0, 0.5): a candidate replaces the check's reference (the incumbent on a re-adoption, else the
  // scanned ramp) only if its RMSE is lower by more than this fraction of the reference's
  double closed_loop_margin = 0.02;
  // The calibration the robot has (its map's, `pinnpc adopt` on a robot adopted before): a third
  // candidate of the closed-loop check, so that calibrating again never installs a filter the
  // check finds worse. Empty: none.
  EstimatorCalibration incumbent;
  int search_passes = 2;                // ≥ 0: coordinate-search passes over the covariances
  double search_factor = 2.0;           // > 1: each trial multiplies or divides a covariance by this
  // ≥ 1: each covariance stays within [code default / range, code default × range] (4: the
  // process_velocity floor 0.00125 m/s/√s is the simulated accelerometer's noise density 0.0013:
  // a filter that trusts a bias-free simulated IMU beyond it would not carry over to a robot)
  double search_range = 4.0;
  // Throws InputError("calibration options", "<field>", "expected …, got …").
  void validate() const;
};

// The estimator's RMSE against the truth over the trot of one or more runs (the runner's
// estimator_rmse_*: the filter runs from the start, errors counted while tracking).
struct EstimatorErrors {
  double position_rmse_m = 0.0;         // m, sqrt(mean ‖p̂ − p‖²)
  double velocity_rmse_mps = 0.0;       // m/s, sqrt(mean ‖v̂ − v‖²)
  double height_bias_m = 0.0;           // m, mean (p̂_z − p_z)
  double forward_speed_ratio = 0.0;     // mean v̂ · heading / mean v · heading
  nlohmann::json to_json() const;
};

struct EstimatorCalibrationResult {
  EstimatorCalibration calibration;     // what the robot map's `estimator:` gets (every key set)
  // The compression fit: stance samples of the fit runs, normal force from the legs' efforts
  // (the filter's, locomotion::leg_ground_force_W) against the true compression δ = foot radius −
  // foot-centre height.
  std::string compression_model;         // "proportional" (δ = F / k) | "affine" (δ₀ + F / k): the better fit
  double proportional_stiffness_N_per_m = 0.0;  // N/m, k of the proportional fit δ = F / k
  long stance_samples = 0;
  double mean_normal_force_N = 0.0;     // N, over the samples
  double mean_compression_m = 0.0;      // m, over the samples
  double stiffness_fit_r2 = 0.0;        // R² of δ = F / k
  double affine_offset_m = 0.0;         // m, δ₀ of the affine fit δ = δ₀ + F / k_affine
  double affine_stiffness_N_per_m = 0.0;  // N/m, k_affine
  double affine_fit_r2 = 0.0;           // R² of the affine fit (the model with the larger R² is chosen)
  std::vector<double> run_stiffness_N_per_m;  // N/m, the proportional fit per fit run
  // The rolling fraction's fit: the stance feet's true centre velocities against the filter's
  // rolling model (reported; the calibration keeps the code default 0.5, MuJoCo's contact point)
  long rolling_samples = 0;
  double rolling_fraction_fit = 0.0;
  // The contact point's creep (foot_creep_rate): the stance feet's true contact-point velocities
  // (the centre's less the rolling model's) against the horizontal ground force from the efforts,
  // v = c F_h; m/(s·N), and R² of that fit.
  long creep_samples = 0;
  double creep_rate_fit = 0.0;
  double creep_fit_r2 = 0.0;
  // The touchdown trust ramp (trust_ramp_time): the ramp of the scan with the lowest cost (the
  // covariance search's) on the fit runs, scanned before and again after the search. A soft foot
  // sinks and rebounds for tens of ms after touchdown while the filter's rows assume it at rest.
  double planned_stance_s = 0.0;        // s, the fit runs' planned stance time
  std::vector<double> ramp_scan_s, ramp_scan_cost;  // the final scan: ramps and costs
  // m/s, the stance feet's mean |vertical speed| (truth) per 10 ms since the planned touchdown
  std::vector<double> settle_speed_mps;
  int search_evaluations = 0;           // replays of the fit runs in the covariance searches
  // The closed-loop check: the fit runs' trots again (closed_loop_time each) with the filter in the
  // loop, under cmpc told the true mass and under acql identifying the payload; the tracking
  // position RMSE (m: each controller's mean over the runs, summed over the two) of the
  // candidates — "code_ramp" (the covariance search with the code's ramp), "scanned_ramp" (the
  // scanned ramp with its search), "incumbent" (the robot map's calibration, on a re-adoption) and,
  // when the stance data shows a creep (creep_fit_r2 ≥ 0.05), "scanned_ramp+creep/16" and
  // "…/8" (the scanned ramp modelling that fraction of the fitted creep), each the mean over
  // closed_loop_seeds seeds — and the one taken (closed_loop_pick: the lowest of those better than
  // the reference by more than closed_loop_margin, else the reference). The ramp scan's figures
  // above are the scanned ramp's.
  std::vector<std::string> closed_loop_candidates;
  std::vector<double> closed_loop_position_rmse_m;
  int closed_loop_choice = 1;                   // index into closed_loop_candidates
  int closed_loop_reference = 1;                // the candidate kept unless another clears the margin
  int closed_loop_seeds = 1;                    // seeds per fit payload behind each RMSE
  const char* closed_loop_choice_name() const;  // closed_loop_candidates[closed_loop_choice]
  EstimatorErrors fit_before, fit_after;          // the fit runs: code defaults, calibrated
  EstimatorErrors holdout_before, holdout_after;  // the held-out run: code defaults, calibrated
  double wall_time_s = 0.0;             // s
  nlohmann::json to_json() const;
};

// The closed-loop check's choice among candidates with these RMSEs (> 0): the reference candidate
// unless another's RMSE is below (1 − margin) × the reference's, then the lowest such. Throws
// std::invalid_argument for a reference outside [0, rmse.size()).
int closed_loop_pick(const std::vector<double>& rmse, int reference, double margin);

// Calibrates the Kalman filter on the robot at `mjcf` from its own stance data: closed-loop trots
// (cmpc with the true payload mass, ground-truth estimator, sensor noise) at the fit payloads,
// recorded at 1 kHz; the filter is then replayed on the recorded sensor streams (exactly what it
// would compute on that run). Fits the compression model (proportional, or affine when it fits
// the compression better: foot_stiffness, foot_compression_offset; the rolling fraction is fitted
// and reported, the code default kept), then the
// covariances by a coordinate search (× / ÷ search_factor) on the replays' estimator position and
// velocity RMSE, each relative to the code defaults'; evaluates on a held-out run. Deterministic.
// Throws InputError for a bad model or options, std::runtime_error if a calibration run falls.
EstimatorCalibrationResult calibrate_estimator(const std::string& mjcf, const EstimatorCalibrationOptions& options = {});

}  // namespace pinnpc::experiments
