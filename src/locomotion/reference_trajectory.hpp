#pragma once
// The base reference of the paper's trot (docs/design.md): constant forward speed along the
// initial heading, constant height, roll and pitch, yaw = initial yaw, zero angular rate.
//
// x_ref(t) ∈ R¹² = [p_W (3) m, Θ = (roll, pitch, yaw) (3) rad, v_W (3) m/s, ω_W (3) rad/s].
// With τ = t − t_start, heading h = (cos ψ₀, sin ψ₀, 0) and the travelled distance s(τ):
//   p(t) = (x₀, y₀, 0) + s(τ) h + (0, 0, height),  v(t) = ṡ(τ) h,
//   Θ = (roll, pitch, ψ₀), ω = 0.
// Speed profile: ṡ(τ) = speed · min(τ / ramp_time, 1) (a linear ramp; ramp_time = 0 is the
// paper's step, ṡ = speed from τ = 0), so s(τ) = speed τ² / (2 ramp_time) during the ramp and
// speed (τ − ramp_time / 2) after it. Before t_start the reference holds the start pose with
// zero velocity. Optional speed changes (datagen's in-episode excitation): from each change's
// τ_i on, ṡ ramps the same way from the speed before to the change's speed, and s integrates it.
#include <array>
#include <vector>

#include "common/types.hpp"
#include "locomotion/gait_scheduler.hpp"

namespace pinnpc::locomotion {

// A new forward speed command during the trot.
struct SpeedChange {
  double time = 0.0;   // s after the start (τ), > 0
  double speed = 0.0;  // m/s, the new forward speed along the initial heading (may be < 0)
};

struct ReferenceSettings {
  double speed = 0.2;       // m/s, forward speed along the initial heading (may be < 0)
  double height = 0.38;     // m, base (torso origin) height, world z
  double roll = 0.0;        // rad
  double pitch = -0.05;     // rad
  double ramp_time = 0.0;   // s, ≥ 0, linear speed ramp after the start; 0 = step (paper)
  // Speed commands during the trot, each ramped over ramp_time from the one before; times
  // increasing, the first ≥ ramp_time, consecutive ones ≥ ramp_time apart (the ramps do not
  // overlap). Empty: the one speed above (paper).
  std::vector<SpeedChange> speed_changes;

  // Throws InputError("ReferenceSettings", field, "expected …, got …").
  void validate() const;
};

// References at the N+1 knots t0 + k dt, k = 0..N (x[0] at t0, x[N] at the horizon end).
struct ReferenceHorizon {
  int N = 0;        // number of steps (x holds N + 1 valid states), ≤ kMaxHorizon
  double t0 = 0.0;  // s
  double dt = 0.0;  // s
  std::array<State, kMaxHorizon + 1> x{};
};

class ReferenceTrajectory {
 public:
  // Validates the settings (throws InputError). Starts at t = 0 from the origin, yaw 0.
  explicit ReferenceTrajectory(const ReferenceSettings& settings = {});

  const ReferenceSettings& settings() const { return settings_; }
  // Starts the tracked phase at t_start (s) from the world position (x0, y0) (m) with
  // heading yaw0 (rad, kept as given: no wrapping). Allocation-free.
  void start(double t_start, double x0, double y0, double yaw0) noexcept;
  double start_time() const noexcept { return t_start_; }

  // m/s and m: commanded speed ṡ and travelled distance s at time t.
  double speed(double t) const noexcept;
  double distance(double t) const noexcept;
  // Unit heading (cos ψ₀, sin ψ₀, 0), world.
  const Vec3& heading() const noexcept { return heading_; }

  // The reference state at time t (s).
  State at(double t) const noexcept;
  // Fills out.x[k] = at(t0 + k dt), k = 0..N (N clamped to [0, kMaxHorizon]). Allocation-free.
  void horizon(double t0, double dt, int N, ReferenceHorizon& out) const noexcept;

 private:
  // The change in effect at τ (−1: none yet) and the speed before it.
  int change_at(double tau) const noexcept;
  double speed_before(int i) const noexcept { return i == 0 ? settings_.speed : settings_.speed_changes[i - 1].speed; }

  ReferenceSettings settings_;
  std::vector<double> s_change_;  // m, distance travelled at each change's time
  double t_start_ = 0.0, x0_ = 0.0, y0_ = 0.0, yaw0_ = 0.0;
  Vec3 heading_ = Vec3::UnitX();
};

}  // namespace pinnpc::locomotion
