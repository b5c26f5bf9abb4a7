#pragma once
// Swing-foot trajectory from the lift-off point p0 to the touchdown target p1 (world, m)
// over a swing of duration T, as a function of the swing phase s ∈ [0, 1].
//
// With the quintic blend b(σ) = 10σ³ − 15σ⁴ + 6σ⁵ (b(0)=0, b(1)=1, b' = b'' = 0 at both
// ends):
//   xy:  p_xy(s) = p0_xy + b(s) (p1 − p0)_xy
//   z:   two segments through the apex z_a = max(z0, z1) + apex_height at s = s_a:
//        s ≤ s_a: z = z0 + b(s / s_a) (z_a − z0);  s > s_a: z = z_a + b((s − s_a)/(1 − s_a)) (z1 − z_a)
// The path is C² in s; velocity and acceleration are zero at lift-off and touchdown, and
// the vertical velocity is zero at the apex. Time derivatives: v = (dp/ds)/T, a = (d²p/ds²)/T².
//
// Re-targeting: set_target() replaces p1 (and so z_a); the path is re-evaluated from the
// same p0 on the next evaluate(). A target change Δ moves the desired point by b(s) Δ in xy
// (zero at lift-off), so the desired path stays continuous in time whenever the target
// moves continuously, and the foot is aimed at the latest target at touchdown.
#include "common/types.hpp"

namespace pinnpc::locomotion {

struct SwingSettings {
  double apex_height = 0.08;  // m, ≥ 0, apex above the higher of lift-off and touchdown
  double apex_phase = 0.5;    // swing phase s_a ∈ (0, 1) at which the apex is reached

  // Throws InputError("SwingSettings", field, "expected …, got …").
  void validate() const;
};

// Desired foot motion at one phase, world frame.
struct SwingPoint {
  Vec3 p = Vec3::Zero();  // m
  Vec3 v = Vec3::Zero();  // m/s
  Vec3 a = Vec3::Zero();  // m/s²
};

class SwingTrajectory {
 public:
  // Validates the settings (throws InputError).
  explicit SwingTrajectory(const SwingSettings& settings);
  SwingTrajectory() : SwingTrajectory(SwingSettings{}) {}

  const SwingSettings& settings() const { return settings_; }
  // Begins a swing from p_liftoff to p_touchdown (world, m) lasting `duration` s (> 0;
  // smaller values are raised to 1e-6 s). Allocation-free.
  void start(const Vec3& p_liftoff, const Vec3& p_touchdown, double duration) noexcept;
  // Replaces the touchdown target (world, m) mid-swing. Allocation-free.
  void set_target(const Vec3& p_touchdown) noexcept;

  // Desired position, velocity and acceleration at swing phase s (clamped to [0, 1]).
  SwingPoint evaluate(double s) const noexcept;

  const Vec3& liftoff() const noexcept { return p0_; }
  const Vec3& target() const noexcept { return p1_; }
  double duration() const noexcept { return T_; }
  double apex_z() const noexcept { return z_apex_; }

 private:
  SwingSettings settings_;
  Vec3 p0_ = Vec3::Zero(), p1_ = Vec3::Zero();
  double T_ = 1.0, z_apex_ = 0.0;
};

}  // namespace pinnpc::locomotion
