#pragma once
// Periodic gait timing: which legs are planned in stance at a time t, how far each leg is
// into its current stance or swing, and the contact schedule over an MPC horizon.
//
// Time model. Every leg runs the same cycle of length `period`, shifted by a per-leg phase
// offset: the leg's cycle phase is c(t) = frac((t − t_start)/period + offset_leg) ∈ [0, 1);
// the leg is in stance for c ∈ [0, duty) and in swing for c ∈ [duty, 1). Before t_start
// every leg is in stance (the robot stands, e.g. during payload identification). Intervals
// are half-open: at the exact switch time the leg already has its new state.
//
// Gaits (offsets LF, RF, LH, RH; docs/locomotion.md "Gaits" has the reasoning):
//   trot  0, 0.5, 0.5, 0       diagonal pairs; with duty 0.5 RF+LH lift off at t_start,
//                              LF+RH half a period later.
//   pace  0, 0.5, 0, 0.5       lateral pairs; the right pair (RF+RH) lifts off first, at
//                              (duty − 0.5) T after t_start.
//   bound 0, 0, 0.5, 0.5       front and rear pairs; the rear pair (LH+RH) lifts off first.
//   walk  0.5, 0, 0.75, 0.25   4-beat, lift-offs a quarter period apart in the order
//                              LH, LF, RH, RF; duty ≥ 0.75, so at most one leg swings at a time.
//   stand                      every leg in stance at every time.
// Each gait has its own default period and duty (default_gait_settings, the one source).
#include <array>
#include <limits>
#include <optional>
#include <string>

#include "common/types.hpp"
#include "common/yaml_util.hpp"

namespace pinnpc::locomotion {

// Largest MPC horizon the fixed-size schedule and reference tables hold.
inline constexpr int kMaxHorizon = 50;

enum class GaitType { stand, trot, pace, bound, walk };

// The scenario name of a gait ("stand", "trot", "pace", "bound", "walk").
const char* to_string(GaitType type) noexcept;
// The gait of a scenario name; nullopt for an unknown name.
std::optional<GaitType> gait_type_from_string(const std::string& name);
// "stand, trot, pace, bound or walk": the accepted names, for error messages.
const char* gait_type_names() noexcept;
// Smallest duty the gait accepts: walk 0.75 (below it two legs would swing at once, the
// walk's defining property lost); every other gait any fraction > 0.
double min_duty(GaitType type) noexcept;

// How a horizon step [t0 + k dt, t0 + (k+1) dt) that straddles a switch is classified.
enum class HorizonSampling {
  step_start,     // the contact state at the step's start t0 + k dt (step 0 = current state)
  step_midpoint,  // the state at t0 + (k + ½) dt (the state that holds over most of the step)
};

struct GaitSettings {
  GaitType type = GaitType::trot;  // gait pattern
  double period = 0.4;             // s, duration of one gait cycle, > 0 (trot's default)
  double duty = 0.5;               // stance fraction of the cycle, in [min_duty(type), 1) (trot's default)
  double t_start = 0.0;            // s, time the gait starts; every leg is in stance before it
  HorizonSampling sampling = HorizonSampling::step_start;  // classification of horizon steps

  // Throws InputError("GaitSettings", field, "expected …, got …") on invalid values.
  void validate() const;
};

// The default period and duty of each gait (the one source of them; docs/locomotion.md):
// trot 0.4 s / 0.5, pace 0.25 s / 0.6, bound 0.25 s / 0.7, walk 0.8 s / 0.75; stand: trot's
// values (unused). t_start 0, sampling step_start.
GaitSettings default_gait_settings(GaitType type) noexcept;

// Reads a scenario's `gait:` mapping, {type: stand|trot|pace|bound|walk, period: s, duty:
// fraction}; period and duty are optional (default_gait_settings(type)). Unknown keys are
// rejected. Throws InputError naming the file and the field.
GaitSettings gait_settings_from_config(const ConfigNode& gait);

// One leg's timing at a time t.
struct LegPhase {
  bool stance = true;  // planned contact state
  // Cycle phase c ∈ [0, 1) (0 = start of stance). 0 before t_start and for `stand`.
  double cycle = 0.0;
  // Normalized progress within the current stance or swing, in [0, 1). Before t_start and
  // for `stand` it is 0 (a stance of unknown start).
  double phase = 0.0;
  // s, time until the leg's next switch; +inf if it never switches (`stand`).
  double remaining = std::numeric_limits<double>::infinity();
};

// Planned contact over an MPC horizon: stance[k][leg] for step k ∈ [0, N) covering
// [t0 + k dt, t0 + (k+1) dt).
struct ContactSchedule {
  int N = 0;        // number of valid steps (≤ kMaxHorizon)
  double t0 = 0.0;  // s, start time of step 0
  double dt = 0.0;  // s, step length
  std::array<std::array<bool, kNumLegs>, kMaxHorizon> stance{};
  bool operator()(int k, int leg) const { return stance[k][leg]; }
};

class GaitScheduler {
 public:
  // Validates the settings (throws InputError).
  explicit GaitScheduler(const GaitSettings& settings = {});

  const GaitSettings& settings() const { return settings_; }
  // Moves the gait start (e.g. once identification has finished). Allocation-free.
  void set_start_time(double t_start) noexcept { settings_.t_start = t_start; }
  double start_time() const noexcept { return settings_.t_start; }
  // True once t ≥ t_start and the gait is not `stand`.
  bool running(double t) const noexcept;

  // s, planned stance and swing durations of the cycle; stand: +inf and 0.
  double stance_duration() const noexcept;
  double swing_duration() const noexcept;
  // Phase offset of `leg` (0..3) in the cycle.
  double offset(int leg) const noexcept { return offset_[leg]; }

  // Timing of `leg` (0..3) at time t (s). Allocation-free, never throws.
  LegPhase leg_phase(int leg, double t) const noexcept;
  bool stance(int leg, double t) const noexcept;

  // Fills `out` with the contact schedule of N steps of dt from t0 (N clamped to
  // [0, kMaxHorizon]); each step is classified per settings().sampling. Allocation-free.
  void contact_schedule(double t0, double dt, int N, ContactSchedule& out) const noexcept;

 private:
  GaitSettings settings_;
  std::array<double, kNumLegs> offset_{};
};

}  // namespace pinnpc::locomotion
