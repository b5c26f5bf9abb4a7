#pragma once
// KinematicInertialEstimator: the linear Kalman filter of legged robots that fuses the IMU with
// leg kinematics (Bloesch et al. 2012; Bledt et al., MIT Cheetah 3, 2018), docs/estimator.md.
//
// Filter state s ∈ R¹⁸ = [p_WB (3) m, v_WB (3) m/s, p_WF,i (4 × 3) m], world frame: the torso
// origin's position and velocity and the four foot-sphere centres.
//   predict   p ← p + v dt,  v ← v + a_W dt,  a_W = R_WB f_B + g_W  (f_B: accelerometer's
//             specific force, R_WB from the IMU orientation), feet constant (random walk:
//             small in stance, large in swing; a rolling stance foot's centre moves with the
//             sphere, rolling_foot)
//   measure   per leg i:  p_WF,i − p = R_WB r_BF,i(q)                           (3, always)
//             per stance leg: v_roll,i + v_creep,i = v_WF,i ⇒ v = v_roll,i − R_WB (ω_B × r_BF,i + J_BF,i q̇_i) (3)
//             per stance leg: p_WF,i,z = ground_height + foot_radius − δ_i          (1, optional)
// δ_i = F_n,i / foot_stiffness (+ foot_compression_offset if F_n,i > 0) is the loaded foot's compression (F_n,i: the leg's normal ground
// force from its joint efforts, J_BF⁻ᵀ (τ_gravity − τ)); the rolling sphere's contact point lies
// foot_radius − rolling_compression_fraction · δ_i below its centre; the contact point creeps at
// v_creep,i = foot_creep_rate · (F_x, F_y, 0)_W,i (a soft friction constraint; 0 by default).
// The velocity and height rows of a leg and its foot's random walk are scaled by the leg's
// contact trust ∈ [0, 1]: 0 unless the foot switch is closed (RobotMeasurement::contact) and
// the gait plan has the leg in stance (set_planned_stance; use_planned_stance), ramping linearly
// to 1 over trust_ramp_time after the later of the two, so that a touching-down foot (impact,
// slip) enters the fusion gradually and a lifting foot (planned swing, switch still closed)
// leaves it at once. Orientation: R_WB is the attitude filter's fusion of the gyro and the IMU's
// orientation (AttitudeFilter, process_attitude / meas_attitude; meas_attitude 0: imu_quat as
// it is), Θ its ZYX angles (yaw unwrapped), ω_W = R_WB imu_gyro; every row above uses it, and
// the measurement view's imu_quat and quat_WB carry it. The base truth of RobotMeasurement is read only by reset(), which
// anchors the odometry frame at the start pose (p_WB; the velocity starts at 0).
#include <array>
#include <memory>

#include <string_view>

#include "common/estimator_calibration.hpp"
#include "common/robot_description.hpp"
#include "common/robot_measurement.hpp"
#include "common/types.hpp"
#include "locomotion/attitude_filter.hpp"
#include "locomotion/state_estimator.hpp"

namespace pinnpc::locomotion {

struct KinematicInertialSettings {
  double process_position = 0.002;     // m/√s, random walk of p beyond ∫ v dt (discretization)
  double process_velocity = 0.005;     // m/s/√s, random walk of v (accelerometer noise 0.0013, attitude error × g, discretization)
  double process_foot_stance = 0.005;  // m/√s, random walk of a stance foot (slip, rolling and compression model error)
  double process_foot_swing = 20.0;    // m/√s, random walk of a swing foot (it moves freely)
  double meas_foot_position = 0.005;   // m, σ of R r_BF per axis (kinematics, IMU attitude)
  double meas_foot_velocity = 0.03;    // m/s, σ of a stance leg's velocity measurement per axis
  double meas_foot_height = 0.003;     // m, σ of a stance foot's height measurement; 0: no height rows
  double swing_variance_scale = 1e4;   // ≥ 1, a zero-trust leg's measurement variance factor
  double trust_ramp_time = 0.03;       // s, ≥ 0, contact trust ramp after a touchdown (0: a step)
  double ground_height = 0.0;          // m, world z of the (flat) ground under stance feet
  double init_position = 1e-4;         // m, σ of p at reset (the start pose defines the odometry frame)
  double init_velocity = 0.1;          // m/s, σ of v at reset
  double init_foot = 0.01;             // m, σ of the feet at reset (from the kinematics)
  // The foot sphere rolls on the ground (MuJoCo's condim-3 contact has no rolling friction):
  // the contact point is at rest, the centre moves at ω_shank × ρ e_z, ω_shank from the gyro and
  // the HAA (torso x), HFE (hip y) and, for a revolute knee, KFE (hip y) rates (docs/robot.md's
  // legs; shank_angular_velocity_B). false: the centre is at rest.
  bool rolling_foot = true;
  // The trust needs the gait plan's stance as well as the foot switch (set_planned_stance): the
  // swing controller lifts the foot at the planned lift-off while the switch stays closed ≈ 13 ms
  // more (the loaded foot sphere rises out of its compression). false: the switch alone.
  bool use_planned_stance = true;
  // N/m, > 0 (+inf: rigid): the loaded foot's normal stiffness, compression δ = F_n / k. The
  // Kirin foot in MuJoCo (soft contact, solref 0.005 1, solimp 0.9 0.99 0.001) sinks ≈ 1–2 mm
  // under 400–850 N; docs/estimator.md "Foot compliance" has the calibration.
  double foot_stiffness = 4.1e5;
  // m, ≥ 0: a loaded foot's compression at zero force, δ = offset + F_n / k for F_n > 0 (an affine
  // fit of a soft foot whose contact stiffens as it sinks; 0: proportional, Kirin's).
  double foot_compression_offset = 0.0;
  // ∈ [0, 1]: the rolling contact point lies foot_radius − fraction · δ below the sphere's
  // centre (MuJoCo puts a contact at the middle of the penetration: 0.5).
  double rolling_compression_fraction = 0.5;
  // m/(s·N), finite: a supported foot's contact point slides at foot_creep_rate · F_h (F_h: the
  // horizontal part of the ground's force on the foot from the leg's efforts, world). MuJoCo's
  // friction is a soft constraint: a loaded soft foot creeps against the force it transmits
  // (negative: it slides opposite to the ground's force on it). 0: the contact point at rest
  // (Kirin's stiff feet); docs/estimator.md "Foot creep".
  double foot_creep_rate = 0.0;
  // The attitude filter (docs/estimator.md "Attitude"): its process_attitude (rad/√s) and
  // meas_attitude (rad; 0: no filter, R_WB = imu_quat as in sessions ≤ 17), the settings' fields
  // of those names for kinematic_inertial_field and the robot maps.
  AttitudeFilterSettings attitude;
  double max_dt = 0.01;                // s, > 0, a longer tick (or a time step back) predicts this far at most
  // Throws InputError("estimator settings", "<field>", "expected …, got …").
  void validate() const;
};

// N, world frame: the ground's force on leg `leg`'s foot from its joint efforts, the quasi-static
// leg J_BF,iᵀ F_B = τ_gravity,i − τ_i (m's J_BF_B, tau_gravity and measured tau), F_W = R_WB F_B —
// the force the filter's compression model reads. false (F_W untouched) for a singular leg
// (|det J_BF| ≤ 1e-9). Allocation-free.
bool leg_ground_force_W(const RobotMeasurement& m, const Mat3& R_WB, int leg, Vec3& F_W) noexcept;

// rad/s, torso frame: the angular velocity of leg `leg`'s shank (the body that carries the foot
// sphere), ω_B + q̇_HAA e_x + (q̇_HFE + q̇_KFE) e_y' with e_y' = (0, cos q_HAA, sin q_HAA) the hip's
// y axis after the HAA rotation; the KFE term for a revolute knee only (a prismatic knee slides
// along the shank without turning it). q, qd: the 12 joint positions (rad | m) and rates.
Vec3 shank_angular_velocity_B(const Vec3& omega_B, const Vec12& q, const Vec12& qd, int leg, KneeType knee) noexcept;

// The settings' field named `name` (a double field of KinematicInertialSettings: the names of
// kEstimatorCalibrationFields, among others), nullptr for any other name.
double* kinematic_inertial_field(KinematicInertialSettings& s, std::string_view name) noexcept;
// s with each field that `calibration` sets replaced by its value (a robot's calibration over
// the code defaults; docs/estimator.md "Calibration on another robot"). Does not validate.
void apply_calibration(const EstimatorCalibration& calibration, KinematicInertialSettings& s) noexcept;

class KinematicInertialEstimator final : public StateEstimator {
 public:
  static constexpr int kN = 18;                   // filter state size
  static constexpr int kM = 3 * kNumLegs * 2 + kNumLegs;  // measurement rows per tick (28)
  using Vec18 = Eigen::Matrix<double, kN, 1>;
  using Mat18 = Eigen::Matrix<double, kN, kN>;

  // foot_radius: m, ≥ 0, the foot sphere's radius (its centre's height over the ground in
  // stance); knee: the legs' knee joints (a revolute knee turns the shank, and so rolls the foot).
  // Validates `settings` (throws InputError).
  explicit KinematicInertialEstimator(double foot_radius, const KinematicInertialSettings& settings = {},
                                      KneeType knee = KneeType::prismatic);
  void reset(const RobotMeasurement& m) override;
  void update(const RobotMeasurement& m) noexcept override;
  const State& state() const override { return x_; }
  const RobotMeasurement& measurement(const RobotMeasurement& m) const noexcept override;

  const KinematicInertialSettings& settings() const { return settings_; }
  const Vec18& filter_state() const { return s_; }    // [p, v, p_F (4×3)], world, m | m/s
  const Mat18& covariance() const { return P_; }      // of filter_state()
  double trust(int leg) const { return trust_[leg]; }  // ∈ [0, 1]
  double compression(int leg) const { return compression_[leg]; }  // m, δ of the last update (0 at zero trust)
  const Vec3& creep_velocity_W(int leg) const { return creep_W_[leg]; }  // m/s, world, the last update's creep (0 unsupported)
  const AttitudeFilter& attitude() const { return attitude_; }  // the fused R_WB of the last update
  void set_planned_stance(const std::array<bool, kNumLegs>& stance) noexcept override { planned_ = stance; }

 private:
  void predict(const RobotMeasurement& m, const Mat3& R_WB, double dt) noexcept;
  void correct(const RobotMeasurement& m, const Mat3& R_WB) noexcept;
  void update_trust(const RobotMeasurement& m, double dt) noexcept;
  void update_compression(const RobotMeasurement& m, const Mat3& R_WB) noexcept;
  bool supported(const RobotMeasurement& m, int leg) const noexcept;  // switch closed (and planned stance)
  double rolling_radius(int leg) const noexcept {  // m, centre to the rolling contact point
    return foot_radius_ - settings_.rolling_compression_fraction * compression_[leg];
  }
  void fill_outputs(const RobotMeasurement& m, const Mat3& R_WB) noexcept;

  double foot_radius_ = 0.0;
  KneeType knee_ = KneeType::prismatic;
  KinematicInertialSettings settings_;
  AttitudeFilter attitude_;
  Vec18 s_ = Vec18::Zero();
  Mat18 P_ = Mat18::Identity();
  std::array<double, kNumLegs> trust_{};
  std::array<double, kNumLegs> contact_time_{};  // s since the leg became supported (0 in swing)
  std::array<double, kNumLegs> compression_{};   // m, δ_i (0 unless supported)
  std::array<Vec3, kNumLegs> creep_W_{};          // m/s, world, the contact point's creep (0 unless supported)
  std::array<bool, kNumLegs> planned_{true, true, true, true};  // the plan's stance flags
  double t_prev_ = 0.0;
  double yaw_prev_ = 0.0;
  bool initialized_ = false;
  State x_ = State::Zero();
  RobotMeasurement view_;  // the measurement with the base and feet from the estimate
  // Workspace of correct() (fixed size: no allocation).
  Eigen::Matrix<double, kM, kN> H_;
  Eigen::Matrix<double, kM, 1> y_, r_var_;
  Eigen::Matrix<double, kM, kM> S_;
  Eigen::Matrix<double, kN, kM> PHt_, K_;
};

}  // namespace pinnpc::locomotion

namespace pinnpc::locomotion {

// Which estimator a controller runs on (scenario key `estimator: kf | ground_truth`).
enum class EstimatorKind { ground_truth, kf };

struct EstimatorSettings {
  EstimatorKind kind = EstimatorKind::ground_truth;  // ground_truth: the simulator's base truth
  KinematicInertialSettings kf;                      // the filter's settings (kind kf)
  // Throws InputError("estimator settings", "<field>", "expected …, got …").
  void validate() const { kf.validate(); }
};

// The estimator of `settings` for `robot` (its foot sphere's radius and knee type). Allocates
// (setup only).
std::unique_ptr<StateEstimator> make_state_estimator(const EstimatorSettings& settings, const RobotDescription& robot);

}  // namespace pinnpc::locomotion
