#pragma once
// `pinnpc trials` (docs/trials.md): a seeded randomized campaign. A config file gives ranges of
// the payload, the reference, pushes, a payload change, the noise, the estimator and the
// terrain; every trial draws its values from its own generator (seeded from the config's seed
// and the trial's index: the same values whatever the number of jobs or shards) and runs once
// per controller, each run a `pinnpc sim` child process (the runs of `pinnpc reproduce`,
// experiments/campaigns/runs.hpp: resumable, N at a time, progress line).
//
//   DIR/trials.yaml          the config file's text
//   DIR/runs/CTRL/tNNNN/     one run each (scenario.yaml, metrics.json, log.csv at 10 Hz, pinnpc.log)
//   DIR/trials.csv           a row per trial and controller: the drawn values and the results
//                            (no timings: the same bytes for the same config)
//   DIR/metrics.json         per controller: trials, falls, lost tracking, RMSE median / p90 / max; wall time
//
// Every file is written atomically. Bad input throws InputError("FILE", "KEY.PATH", …) before
// any run.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/campaigns/campaign.hpp"
#include "common/range.hpp"
#include "common/types.hpp"
#include "common/shard.hpp"

namespace pinnpc::experiments {

struct TrialsConfig {
  std::string file;                   // the config file as given
  std::string text;                   // its text (copied to DIR/trials.yaml)
  std::string robot;                  // MJCF, absolute
  int trials = 1;                     // [1, 100000]
  int seed = 1;                       // the campaign's seed
  std::vector<CampaignController> controllers;  // label = the folder name cI-NAME; value_yaml = NAME of metrics.json
  double duration = 13.0;             // s, each run's (identification included), (0, 3600]
  // m, [0.001, 10]: a run that does not fall but whose largest position error from its reference
  // (metrics.json max_position_error_m) exceeds this has lost tracking (metrics.json
  // controllers.*.lost_tracking). The fall criteria look at the base's height and attitude only: a
  // robot that wanders off upright is not a fall. Default common/robot_description.hpp's
  // default_lost_tracking_m, the threshold of every run's metrics.json: 0.1 m × stand height / 0.38 m (Kirin:
  // 0.1 m, above the 77 mm worst of a tracking run in session 22's trials, below the 133 mm least
  // of the runs that lost it; docs/trials.md).
  double lost_tracking_m = 0.1;
  Range payload_mass{25.0, 225.0};    // kg, within [0, the robot's payload_mass_max]; default [m/2, max]
  Range com_offset_xy{0.0, 0.0};      // m, x and y drawn independently, within ±0.5
  Range speed{0.2, 0.2};              // m/s, within [−1, 1]
  Range yaw{2.95, 2.95};              // rad, within [−π, π]
  Range height{0.38, 0.38};           // m, within [0.2, 0.5]; default the robot's standing height
  Range pitch{-0.05, -0.05};          // rad, within [−0.3, 0.3]
  std::pair<int, int> push_count{0, 0};  // pushes per trial, integers within [0, 20]
  Range push_force{0.0, 0.0};         // N, horizontal magnitude, within [0, 5000]
  Range push_duration{0.1, 0.1};      // s, within [0.001, 10]
  double change_probability = 0.0;    // of one payload change per trial, [0, 1]
  Range change_mass{0.0, 0.0};        // kg, the new mass, within [0, the robot's payload_mass_max]
  Range event_window{4.0, 12.0};      // s, when pushes and the change happen (default [4, duration − 1])
  bool noise = false;                 // docs/ident.md's sensor noise
  std::string estimator = "kf";       // kf | ground_truth (the scenarios' default, docs/estimator.md)
  TerrainConfig terrain;              // seed: the trial's unless the config names one
  bool terrain_seed_given = false;
  // The gap to a real robot (docs/robustness.md "Trials"): every run's `profile`, its fixed
  // `actuators` mapping (as flow YAML, "" for none), and the per-trial draws below.
  std::string profile = "ideal";
  std::string actuators_yaml;
  Range com_offset_z{0.0, 0.0};       // m, payload CoM height above the torso origin, within ±0.5
  Range box_scale{1.0, 1.0};          // the payload box's size per axis × this (the robot's payload_box), within [0.1, 5]
  bool box_given = false;
  double motion_probability = 0.0;    // of a moving payload part per trial, [0, 1]
  double slosh_share = 0.5;           // of the moving ones, sloshing (else sliding), [0, 1]
  Range motion_fraction{0.5, 0.5}, motion_range{0.05, 0.05}, motion_frequency{1.5, 1.5}, motion_damping{0.1, 0.1},
      motion_friction{0.1, 0.1};
  Range ground_friction{0.0, 0.0};    // the foot–ground friction coefficient, within [0.05, 3]; absent: the model's
  bool friction_given = false;
  // Model mismatch (relative, except the CoM shift and leg lengths in m): each value drawn per
  // trial, each leg's length and each motor's strength independently.
  Range mm_torso_mass{0.0, 0.0}, mm_leg_mass{0.0, 0.0}, mm_inertia{0.0, 0.0}, mm_com_shift_xy{0.0, 0.0},
      mm_leg_length{0.0, 0.0}, mm_motor_strength{0.0, 0.0};
  bool mismatch_given = false;
  // Whether any of the above is used (trials.csv then has their columns).
  bool realism() const {
    return profile != "ideal" || !actuators_yaml.empty() || com_offset_z.hi != 0.0 || com_offset_z.lo != 0.0 ||
           box_given || motion_probability > 0.0 || friction_given || mismatch_given;
  }
};

TrialsConfig load_trials_config(const std::string& file);
TrialsConfig parse_trials_config(const ConfigNode& root, const std::string& text);

struct TrialPush {
  double time = 0.0, duration = 0.0;  // s
  double fx = 0.0, fy = 0.0;          // N, world
};

// The values of one trial (the same for every controller), each also as the text written to the
// scenario and the CSV (so both hold the same number).
struct TrialDraw {
  int index = 0;
  int seed = 1;                       // the run's scenario seed (noise; the rough terrain's unless given)
  double mass = 0.0, com_x = 0.0, com_y = 0.0;
  double speed = 0.0, yaw = 0.0, height = 0.0, pitch = 0.0;
  std::vector<TrialPush> pushes;      // by time
  bool change = false;
  double change_time = 0.0, change_mass = 0.0;
  // The realism draws (TrialsConfig's; drawn after every value above, so that a config without
  // them draws what it always did).
  double com_z = 0.0;
  Vec3 box = Vec3::Zero();            // m, the payload box (0: the robot's default, not drawn)
  std::string motion = "none";        // none | slide | slosh
  double motion_fraction = 0.0, motion_range = 0.0, motion_frequency = 0.0, motion_damping = 0.0, motion_friction = 0.0;
  double friction = 0.0;              // 0: the model's
  double mm_torso_mass = 0.0, mm_leg_mass = 0.0, mm_inertia = 0.0, mm_com_x = 0.0, mm_com_y = 0.0;
  std::array<double, kNumLegs> mm_leg_length{};
  std::array<double, kNumJoints> mm_motor_strength{};
};

// Trial `index`'s values: a generator seeded with a hash of (config seed, index), drawn in a
// fixed order (docs/trials.md "Determinism"), values rounded to the printed precision.
TrialDraw draw_trial(const TrialsConfig& config, int index);

// The run of trial `d` with controller `k`: pinnpc sim's scenario text (docs/scenarios.md).
std::string trial_scenario(const TrialsConfig& config, const TrialDraw& d, const CampaignController& k);

// Every run in plan order: trial-major (trial 0 with each controller, then trial 1, …), named
// CTRL/tNNNN; each scenario checked with parse_scenario (a failure is a bug: std::logic_error).
std::vector<CampaignJob> plan_trials(const TrialsConfig& config);

struct TrialsOptions {
  std::string config;                 // the config file
  std::filesystem::path out;          // DIR
  int jobs = 1;                       // runs at a time, [1, 256]
  Shard shard;                        // this invocation runs the trials i, i + n, … (all controllers)
  std::string pinnpc;                 // the binary the runs execute (this one)
  bool progress = true;
};

// Runs the shard's runs that are not done, then writes DIR/trials.csv and DIR/metrics.json over
// the runs present (`complete: false` while some are missing). Returns 0, or 1 if a run failed.
int run_trials(const TrialsOptions& options);

// The CSV and metrics.json of the runs present in DIR (exposed for tests).
struct TrialsSummary {
  std::string csv;
  nlohmann::json metrics;
  int present = 0, missing = 0;
};
TrialsSummary summarize_trials(const TrialsConfig& config, const std::vector<CampaignJob>& plan,
                               const std::filesystem::path& out);

}  // namespace pinnpc::experiments
