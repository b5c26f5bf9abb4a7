#pragma once
// Online payload identification (OPI, the paper's Section III-B and Algorithm 1 lines 2–10;
// docs/ident.md): ω̂ = [m̂_p, p̂] and the derived payload CoM offset, from what a real robot
// measures — joint q, q̇, τ, the IMU (attitude, gyro, accelerometer), foot contact switches —
// and its own model (RobotDescription, leg kinematics and gravity terms of RobotMeasurement).
// It never reads the simulator's contact forces, base truth or payload.
//
// Each tick (update()):
//   R = R(imu_quat), I_W = R I_B Rᵀ, c_W = R com_B (the reference point: the nominal robot CoM,
//   the SRB model's, docs/dynamics.md), ω = R · imu_gyro (x₂₂)
//   F_i = J_F⁻ᵀ (g_leg − τ_leg) for the legs in contact (ident/foot_forces.hpp)
//   mass:  (m + m̂_p) = LP(Σ F_z) / LP((R f_imu)_z)            (ident/mass_estimator.hpp)
//   u = I_W⁻¹ Σ (r_Fi − c_W) × F_i,  r_Fi = p_WF,i − p_WB       (foot-sphere centres)
//   k = I_W⁻¹ (m (R com_robot_B − c_W) × g_W)                  (legs away from the standing pose)
//   p: the update law ψ = −K (u + p̂ + K x₂₂ + k)               (ident/torque_estimator.hpp)
// The phase ends when the estimate has settled — t − t₀ ≥ min_time and, over the last
// settle_window, at least one foot counted at every tick, the residual error estimate
// e = ‖I_W ẑ‖ ≤ e_threshold (N·m) and |Δm̂_p| ≤ mass_threshold — or at t − t₀ = max_time. ẑ, the estimate's remaining error,
// follows from ż = −K z: two means of p̂ + Ψ one window T apart differ by z (1 − e^{K T}).
// After the phase the estimates are frozen unless settings.continuous (then they keep
// following the measurements, e.g. a payload change during the trot; docs/ident.md
// "Continuous identification during the trot"):
//   mass  the ratio over one gait period (WindowMassEstimator, trot_mass.window) instead of
//         the 0.2 s low-pass, minus a bias b calibrated once against the phase's estimate m_end:
//         b = mean of the window estimate over [t_end + trot_calibration_delay,
//         + trot_calibration_time] − m_end (the payload assumed unchanged there; until then
//         m̂_p = m_end). If the window estimate leaves m_end by more than change_threshold
//         during the calibration, it stops with b = 0 (a change; the estimate follows at once).
//   change detection: once calibrated, |m̂_p − m_acc| > change_threshold (m_acc: the estimate
//         accepted at the hand-over or at the end of the last re-convergence) is a payload
//         change at that tick: the update law's gain becomes reconverge_gain × K for
//         reconverge_time (p̂ + Ψ continuous across the switches), then K again and m_acc = m̂_p.
//
// Offset (m, torso frame, from the torso origin): from I_W p̂ = (R r) × (−m̂_p g e_z) with
// r = offset − com_B. Only the components of R r across gravity are identifiable from the
// weight's moment: x and y for a level torso; the height is taken as settings.offset_z.
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "dynamics/payload_estimate.hpp"
#include "ident/foot_forces.hpp"
#include "ident/mass_estimator.hpp"
#include "ident/torque_estimator.hpp"

namespace pinnpc::ident {

struct IdentificationSettings {
  AdaptiveLawSettings law;      // K, W, V of eqs. (16)–(17) (paper: 1.7 I, 0.6 I, 0.8 I)
  MassEstimatorSettings mass;   // low-pass of the vertical-dynamics mass estimate
  FootForceSettings forces;     // foot forces from the joint efforts
  double max_time = 3.0;        // s, longest identification phase, ≥ 0
  double e_threshold = 0.5;     // N·m, settled when the residual moment error e ≤ this, > 0
  double mass_threshold = 0.25; // kg, ... and m̂_p changed by at most this over the window, > 0
  double settle_window = 0.25;  // s, window T of the settling test, > 0
  double min_time = 0.5;        // s, no settling before this time into the phase, ≥ 0
  double min_payload_mass = 1.0;  // kg, below this m̂_p the offset is reported as 0, > 0
  double offset_z = 0.0;        // m, payload CoM height assumed in the offset (torso frame)
  bool continuous = false;      // keep estimating after the phase (beyond the paper)
  // Continuous identification during the trot (above); only used with continuous.
  WindowMassSettings trot_mass;           // the gait-period window of the mass estimate
  double trot_calibration_delay = 1.0;    // s after the phase end: the calibration starts, ≥ 0
  double trot_calibration_time = 0.8;     // s, its length (two 0.4 s gait periods), > 0
  double change_threshold = 3.0;          // kg, |m̂_p − m_acc| that is a payload change, > 0
  double reconverge_gain = 3.0;           // × K after a change, ≥ 1 (1: no faster re-convergence)
  double reconverge_time = 1.0;           // s, how long, ≥ 0
  // Throws InputError("", "identification.<field>", "expected …, got …").
  void validate() const;
};

// m, torso frame, from the torso origin: the payload CoM offset whose weight gives the
// angular acceleration p (rad/s², world) at attitude R_WB, for payload mass m_p (kg, > 0),
// robot inertia I_W (world, about the CoM) and CoM com_B; the height is offset_z (not
// identifiable). Least squares over the two components of R r across gravity.
Vec3 offset_from_payload_p(const Vec3& p, double m_p, const Mat3& R_WB, const Mat3& I_W, const Vec3& com_B,
                           double offset_z, double gravity = kGravity) noexcept;

// N·m, world: the moment of the robot's own weight about its nominal CoM c_W = R com_B when
// its legs are away from the standing posture, m (R com_robot_B − c_W) × g_W (0 at the posture
// the nominal CoM is computed at). I_W⁻¹ of it is the paper's k.
Vec3 legs_weight_moment(double robot_mass, const Mat3& R_WB, const Vec3& com_robot_B, const Vec3& com_B,
                        double gravity = kGravity) noexcept;

class PayloadIdentifier {
 public:
  // `robot` supplies m, I_B and com_B (RobotDescription). Validates (throws InputError).
  PayloadIdentifier(const RobotDescription& robot, const IdentificationSettings& settings = {});

  const IdentificationSettings& settings() const { return settings_; }
  // Starts a phase at m.t with ω̂ = 0. Allocation-free.
  void reset(const RobotMeasurement& m) noexcept;
  // One control tick. Allocation-free, no I/O, never throws.
  void update(const RobotMeasurement& m) noexcept;

  // The phase is over (settled, or max_time reached).
  bool done() const noexcept { return done_; }
  bool settled() const noexcept { return settled_time_ >= 0.0; }
  double settled_time() const noexcept { return settled_time_; }  // s (absolute), < 0 if not
  double done_time() const noexcept { return done_time_; }        // s (absolute), < 0 if not

  // kg, m̂_p as estimated (it may be < 0 for a light payload): the low-pass ratio during the
  // phase; with continuous after it, the trot's calibrated window estimate (m_end until calibrated).
  double payload_mass() const noexcept;
  // The payload estimate a controller uses: max(0, m̂_p) and the CoM from the torso origin
  // (torso frame; 0 while m̂_p < min_payload_mass).
  dynamics::PayloadEstimate estimate() const noexcept;
  // Continuous identification during the trot: the mass bias b subtracted (kg; 0 until
  // calibrated or when the calibration stopped at a change), whether it was calibrated, and
  // the time of the last detected payload change (s, absolute; < 0 if none).
  double trot_mass_bias() const noexcept { return bias_; }
  bool trot_calibrated() const noexcept { return calibrated_; }
  double change_time() const noexcept { return change_time_; }
  bool reconverging() const noexcept { return boost_until_ >= 0.0; }
  Vec3 payload_p() const noexcept { return torque_.estimate(); }         // rad/s², world, p̂ + Ψ
  // N·m, world: I_W (p̂ + Ψ), the estimated moment of the payload's weight about the CoM.
  Vec3 payload_moment() const noexcept { return inertia_W_ * torque_.estimate(); }
  // rad/s², world: ẑ, the estimated remaining error of p̂ + Ψ (0 until a window has passed).
  const Vec3& residual() const noexcept { return z_est_; }
  double e() const noexcept { return e_; }  // N·m, ‖I_W ẑ‖ (+inf until a window has passed)

  // Quantities of the last update (for the controller that holds the robot).
  const Mat3& inertia_W() const noexcept { return inertia_W_; }  // kg·m², I_W
  const Mat3& R_WB() const noexcept { return R_WB_; }            // IMU attitude
  // rad/s², the auxiliary control law (eq. (16)) at the orientation error e1 (rad, world
  // rotation vector) and the last angular velocity, with the last k.
  Vec3 auxiliary_control(const Vec3& e1) const noexcept;

 private:
  static constexpr int kBlocks = 5;  // block means per settle window
  void measure_terms(const RobotMeasurement& m) noexcept;
  void update_settling(double t, double dt) noexcept;
  void update_offset() noexcept;
  void start_trot(double t) noexcept;
  void update_trot(double t, double sum_Fz, double f_z, double dt, bool counted) noexcept;

  IdentificationSettings settings_;
  double robot_mass_ = 0.0;
  Mat3 inertia_B_ = Mat3::Identity();
  Vec3 com_B_ = Vec3::Zero();
  double gravity_ = kGravity;

  MassEstimator mass_;
  WindowMassEstimator trot_mass_;
  TorqueEstimator torque_;
  FootForces forces_;
  Mat3 R_WB_ = Mat3::Identity(), inertia_W_ = Mat3::Identity(), inertia_W_inv_ = Mat3::Identity();
  Vec3 omega_W_ = Vec3::Zero(), u_ = Vec3::Zero(), k_ = Vec3::Zero();
  Vec3 p_BP_B_ = Vec3::Zero();  // m, torso frame: the payload CoM from the torso origin

  double t0_ = 0.0, t_prev_ = 0.0;
  double support_since_ = 0.0;  // s, time of the last tick without any counted foot
  bool first_ = true, done_ = false;
  double settled_time_ = -1.0, done_time_ = -1.0;

  // Settling test: block means of p̂ + Ψ and m̂_p; ring of the last kBlocks + 1 means.
  std::array<Vec3, kBlocks + 1> block_p_ = {};
  std::array<double, kBlocks + 1> block_m_{}, block_t_{};  // kg; s, the block's mid time
  int blocks_stored_ = 0, block_head_ = 0;
  Vec3 acc_p_ = Vec3::Zero();
  double acc_m_ = 0.0, acc_t_ = 0.0, acc_t0_ = 0.0;  // sums over the open block; its start time
  Vec3 z_est_ = Vec3::Zero();
  double e_ = 0.0;

  // Continuous identification during the trot.
  bool trot_ = false, calibrated_ = false;
  double t_end_ = 0.0, m_end_ = 0.0;       // s, kg: the phase end and its estimate
  double cal_sum_ = 0.0;                   // kg, Σ of the window estimates in the calibration
  int cal_n_ = 0;
  double bias_ = 0.0, m_trot_ = 0.0, m_acc_ = 0.0;  // kg
  double change_time_ = -1.0, boost_until_ = -1.0;  // s (absolute), < 0: none
};

}  // namespace pinnpc::ident
