#pragma once
// The named case sets of the comparisons (docs/reproduce.md "Case sets"): configs/cases/NAME.yaml
// — standard (the paper's 16 trots), hard (10), tuning (6) — embedded in the binary when it is
// built, so that `pinnpc reproduce` campaigns (`cases: {set: NAME, trot_start: S}`), `pinnpc
// adopt` (the sets scaled to a robot) and scripts/cases.py (which reads the files) run the same
// cases from one definition.
#include <string>
#include <vector>

#include "common/types.hpp"

namespace pinnpc {
class ConfigNode;
}

namespace pinnpc::experiments {

struct CasePush {
  double after_trot_start_s = 0.0;                     // s after the trot start
  Eigen::Vector2d force_W_N = Eigen::Vector2d::Zero();  // N, world x, y
  double duration_s = 0.2;                              // s
};

// One trot of a comparison, on Kirin's scale (pinnpc adopt scales it to another robot).
struct TrotCase {
  std::string name;                                      // [A-Za-z0-9._+-]+, not starting with '.': the run folder
  double mass_kg = 0.0;                                  // kg, the payload (unknown to every controller but the oracle)
  Eigen::Vector2d offset_B_m = Eigen::Vector2d::Zero();  // m, payload CoM x, y in the torso frame, from the torso origin (z = 0)
  double speed_mps = 0.2;                                // m/s, forward
  double yaw_rad = 0.0;                                  // rad, heading
  std::vector<CasePush> pushes;
};

// A `pushes:` list of a case ({after_trot_start (s), force: [x, y] (N, world), duration (s)});
// throws InputError naming the node's file and key.
std::vector<CasePush> parse_pushes(const ConfigNode& pushes);

// The embedded sets' names, sorted.
std::vector<std::string> case_set_names();
// The set NAME (parsed and checked once). Throws InputError(node's file, key, "expected one of
// hard | standard | tuning, got '…'") through `fail` for an unknown name.
const std::vector<TrotCase>& case_set(const std::string& name);
// The case `case_name` of set `set_name`; throws std::out_of_range if it is not there.
const TrotCase& find_case(const std::string& set_name, const std::string& case_name);
// A set's file text as embedded (configs/cases/NAME.yaml); empty if there is none.
const std::string& case_set_text(const std::string& name);

}  // namespace pinnpc::experiments
