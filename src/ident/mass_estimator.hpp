#pragma once
// Payload mass from the vertical dynamics (paper eq. (1), first row; Algorithm 1 line 4,
// m̂_p ⇐ r̈, m_i, F; docs/ident.md). For the whole robot with its payload,
//   (m + m_p) (a − g_W) = Σ F_i + (inertial forces of the legs relative to the torso)
// and the accelerometer measures the specific force f = a − g_W at the torso, so with the
// legs' relative accelerations neglected the vertical component gives
//   (m + m_p) f_z = Σ F_z,i,   f_z = (R_WB f_imu)_z.
// Both sides are low-passed with the same first-order filter (time constant T) and
//   m̂_p = LP(Σ F_z) / LP(f_z) − m.
// The estimate is exact whenever Σ F_z = (m + m_p) f_z holds sample by sample (the filter is
// linear), and otherwise averages out noise and the legs' inertial forces. The filters start
// from the first sample (no start-up bias). Samples with f_z below min_specific_force (a
// flight phase or free fall, where the ratio is undefined) are skipped.
namespace pinnpc::ident {

struct MassEstimatorSettings {
  double time_constant = 0.2;        // s, T of the first-order low-pass, > 0
  double min_specific_force = 2.0;   // m/s², least f_z of a sample that is used, > 0
  // Throws InputError("", "identification.<field>", "expected …, got …").
  void validate() const;
};

class MassEstimator {
 public:
  // robot_mass: m, the nominal robot mass (kg, > 0; RobotDescription::mass_total).
  // Validates (throws InputError).
  MassEstimator(double robot_mass, const MassEstimatorSettings& settings = {});

  const MassEstimatorSettings& settings() const { return settings_; }
  // Forgets the filter states: the next used sample initializes them. Allocation-free.
  void reset() noexcept;
  // One sample: sum_Fz (N, Σ F_z of the ground forces on the robot, world), f_z (m/s²,
  // vertical world component of the specific force at the torso), dt (s, time since the
  // previous sample, ≥ 0). Allocation-free, never throws; non-finite samples are skipped.
  void update(double sum_Fz, double f_z, double dt) noexcept;

  bool initialized() const noexcept { return initialized_; }
  // kg: m + m_p and m̂_p (0 until the first used sample; m̂_p is not clamped, so noise around
  // a zero payload shows as small negative values).
  double total_mass() const noexcept;
  double payload_mass() const noexcept { return initialized_ ? total_mass() - robot_mass_ : 0.0; }

 private:
  MassEstimatorSettings settings_;
  double robot_mass_ = 0.0;
  bool initialized_ = false;
  double force_lp_ = 0.0;  // N, LP(Σ F_z)
  double acc_lp_ = 0.0;    // m/s², LP(f_z)
};

}  // namespace pinnpc::ident
