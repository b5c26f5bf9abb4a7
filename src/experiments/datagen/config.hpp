#pragma once
// The datagen configuration (docs/data.md): the YAML file's keys, their validation and the
// canonical text stored in the dataset. The payload keys of the file map onto
// control::PayloadKnowledge (to_string / parse functions below keep the file's spelling).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/range.hpp"
#include "control/identify_then_trot.hpp"
#include "experiments/scenario/controller_factory.hpp"
#include "experiments/datagen/force_dither.hpp"
#include "closed_loop/loop.hpp"
#include "experiments/scenario/scenario.hpp"

namespace pinnpc::experiments {

struct DatagenPayloadConfig {
  Range mass_kg{25.0, 100.0};         // kg, uniform (paper: 25–100)
  Range com_offset_xy_m{-0.05, 0.05};  // m, x and y of the CoM offset, torso frame, uniform each
  double com_offset_z_m = 0.0;        // m, height of the payload CoM above the torso origin
};

struct DatagenIdentificationConfig {
  // How ω̂ is obtained before the trot (file spelling in quotes, see to_string below):
  // identified ("opi"): the paper's OPI phase (control::IdentifyOnlyController); oracle
  // ("truth"): ω̂ = ω (e.g. for ablations or when OPI is not the subject). none is invalid.
  control::PayloadKnowledge method = control::PayloadKnowledge::identified;
  double max_time = IdentificationConfig{}.max_time;  // s, longest identification phase (identified)
};

struct DatagenControllerConfig {
  std::string name = controller_name(ControllerId::cmpc);  // a controller of the registry
  // What the trotting controller's model knows of the payload: none ("nominal": nothing),
  // identified ("estimate": the ω̂ of the identification phase, as an adaptive controller
  // would) or oracle ("true": the simulator's payload).
  control::PayloadKnowledge mass_model = control::PayloadKnowledge::identified;
  // The controller's settings (file spelling `recording` | `tuned`): recording — the untuned
  // in-class settings that recorded the shipped datasets (cmpc without the CoM footholds;
  // docs/data.md); tuned — the scenario runner's tuned defaults (docs/tuning.md), to record data
  // under the controllers as they run.
  ControllerDefaults defaults = ControllerDefaults::recording;
};

struct ExcitationConfig {
  Range yaw_rad{2.95, 2.95};      // rad, initial heading (paper: 2.95)
  Range speed_mps{0.0, 0.3};      // m/s, forward speed command of the trot
  // s between in-episode speed commands, each drawn from speed_mps; [0, 0]: one speed per instance
  Range speed_interval_s{0.0, 0.0};
  Range height_m{0.36, 0.40};     // m, base height command (parse: the robot's standing height ± 0.02)
  Range pitch_rad{-0.10, 0.0};    // rad, pitch command
  int pushes = 2;                 // pushes per instance, ≥ 0, one per equal slot of the record
  Range push_force_N{40.0, 120.0};   // N, horizontal magnitude (direction uniform)
  Range push_duration_s{0.1, 0.2};   // s
  double push_margin_s = 1.0;     // s, no push in the first and last margin of the record
  ForceDitherConfig force_dither;  // random stance-force dither during the record; default off
};

struct DatagenConfig {
  std::string file;                // the YAML it was read from
  std::string robot;               // MJCF path as written in the file
  std::string robot_path;          // resolved path (exists)
  std::int64_t seed = 1;           // ≥ 0
  int instances = 100;             // ≥ 1 (paper: 100)
  double duration = 10.0;          // s recorded per instance (paper: 10)
  double sample_rate = 100.0;      // Hz (paper: 100); must divide the 1 kHz control rate
  DatagenPayloadConfig payload;
  DatagenIdentificationConfig identification;
  DatagenControllerConfig controller;
  // The gaits recorded (`gait: {…}` one, or `gaits: [{…}, …]` several): with several, each
  // instance draws one uniformly (InstanceDraw::gait). The locomotion defaults of each gait
  // (control::set_gait) apply as in a scenario.
  std::vector<GaitConfig> gaits = {GaitConfig{}};
  ExcitationConfig excitation;
  int max_attempts = 10;           // per instance, ≥ 1 (replacement.max_attempts)
  // The fall criteria (`fall: {height_fraction, tilt}`); reference_height_m is set per phase:
  // the robot's standing height while identifying, the commanded height during the trot.
  closed_loop::FallCriteria fall;
  double start_timeout = 5.0;      // s, longest wait for the controller to start tracking

  // Throws InputError(file, "<key>", "expected …, got …").
  void validate() const;
  // Canonical YAML of every setting (stored in the dataset; equal strings ⇔ same settings).
  std::string to_yaml() const;
};

// Reads and validates a datagen configuration (docs/data.md). Unknown keys are errors.
DatagenConfig load_datagen_config(const std::string& file);
DatagenConfig parse_datagen_config(const ConfigNode& root);

// The file spellings of the payload knowledge: identification.method "opi" (identified) |
// "truth" (oracle); controller.mass_model "nominal" (none) | "estimate" (identified) | "true"
// (oracle). The to_string functions return "" for a value the key does not take.
const char* identification_method_to_string(control::PayloadKnowledge k);
const char* mass_model_to_string(control::PayloadKnowledge k);
// The value a spelling names; empty for another spelling.
std::optional<control::PayloadKnowledge> identification_method_from_string(const std::string& s);
std::optional<control::PayloadKnowledge> mass_model_from_string(const std::string& s);

}  // namespace pinnpc::experiments
