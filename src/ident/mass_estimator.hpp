#pragma once
#include <array>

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

// The same ratio over a sliding window of one gait period (continuous identification during
// the trot; docs/ident.md "Continuous identification during the trot"):
//   m̂_p = Σ_window dt ΣF_z / Σ_window dt f_z − m.
// A trot's forces and accelerations are periodic with the gait; the mean over exactly one
// period removes every harmonic of the gait (the 0.2 s low-pass above leaves ±0.5 kg of the
// 5 Hz ripple), and a step of the payload is fully in the estimate one window after it. The
// samples are summed in blocks of block_time; the window is the last `window / block_time`
// (rounded, ≥ 1) complete blocks. Allocation-free (a fixed ring of kMaxBlocks blocks).
struct WindowMassSettings {
  double window = 0.4;       // s, the sliding window (the gait period), in [block_time, kMaxBlocks block_time]
  double block_time = 0.01;  // s, the blocks the samples are summed in, > 0
  // Throws InputError("", "identification.<field>", "expected …, got …").
  void validate() const;
};

class WindowMassEstimator {
 public:
  static constexpr int kMaxBlocks = 400;
  // robot_mass: m (kg, > 0). Validates (throws InputError).
  WindowMassEstimator(double robot_mass, const WindowMassSettings& settings = {});

  const WindowMassSettings& settings() const { return settings_; }
  // Forgets every sample. Allocation-free.
  void reset() noexcept;
  // One sample as MassEstimator::update (skipped when f_z < min_specific_force or not finite).
  void update(double sum_Fz, double f_z, double dt, double min_specific_force) noexcept;
  // A full window of blocks has been summed since reset().
  bool full() const noexcept { return stored_ >= blocks_; }
  // True once after each completed block (then payload_mass() has a new value).
  bool block_completed() const noexcept { return completed_; }
  // kg, m̂_p over the window (over the blocks so far until full(); 0 before the first block).
  double payload_mass() const noexcept { return payload_; }

 private:
  WindowMassSettings settings_;
  double robot_mass_ = 0.0;
  int blocks_ = 1;  // blocks in the window
  std::array<double, kMaxBlocks> F_{}, f_{};  // N·s, m/s: per block Σ dt ΣF_z, Σ dt f_z
  int head_ = 0, stored_ = 0;
  double acc_F_ = 0.0, acc_f_ = 0.0, acc_t_ = 0.0;  // the open block
  bool completed_ = false;
  double payload_ = 0.0;
};

}  // namespace pinnpc::ident
