#include "locomotion/kinematic_inertial_estimator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "common/text.hpp"
#include "locomotion/check.hpp"

namespace pinnpc::locomotion {

namespace {

using detail::require_estimator;

constexpr int kPos = 0;   // filter-state offset of p
constexpr int kVel = 3;   // of v
constexpr int kFoot = 6;  // of foot 0 (foot i at kFoot + 3 i)
constexpr int kRowPos = 0;                      // measurement rows: R r_BF per leg (12)
constexpr int kRowVel = 3 * kNumLegs;           // stance velocity per leg (12)
constexpr int kRowHeight = 6 * kNumLegs;        // stance foot height per leg (4)

// m/s, world: the velocity of a rolling foot sphere's centre whose contact point, `radius` below
// it, is at rest: ω_shank × radius e_z (shank_angular_velocity_B from the gyro and the joint rates).
Vec3 rolling_centre_velocity(const RobotMeasurement& m, const Mat3& R_WB, int leg, double radius, KneeType knee) {
  return (R_WB * shank_angular_velocity_B(m.imu_gyro, m.q, m.qd, leg, knee)).cross(Vec3(0.0, 0.0, radius));
}

}  // namespace

Vec3 shank_angular_velocity_B(const Vec3& omega_B, const Vec12& q, const Vec12& qd, int leg, KneeType knee) noexcept {
  const int j = kJointsPerLeg * leg;
  const double q_haa = q(j);
  const double pitch_rate = qd(j + 1) + (knee == KneeType::revolute ? qd(j + 2) : 0.0);
  return omega_B + Vec3(qd(j), 0.0, 0.0) + pitch_rate * Vec3(0.0, std::cos(q_haa), std::sin(q_haa));
}

void KinematicInertialSettings::validate() const {
  const auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require_estimator(pos(process_position), "process_position", "a finite value > 0 m/√s", process_position);
  require_estimator(pos(process_velocity), "process_velocity", "a finite value > 0 m/s/√s", process_velocity);
  require_estimator(pos(process_foot_stance), "process_foot_stance", "a finite value > 0 m/√s", process_foot_stance);
  require_estimator(pos(process_foot_swing) && process_foot_swing >= process_foot_stance, "process_foot_swing",
          "a finite value ≥ process_foot_stance m/√s", process_foot_swing);
  require_estimator(pos(meas_foot_position), "meas_foot_position", "a finite value > 0 m", meas_foot_position);
  require_estimator(pos(meas_foot_velocity), "meas_foot_velocity", "a finite value > 0 m/s", meas_foot_velocity);
  require_estimator(nonneg(meas_foot_height), "meas_foot_height", "a finite value ≥ 0 m", meas_foot_height);
  require_estimator(std::isfinite(swing_variance_scale) && swing_variance_scale >= 1.0, "swing_variance_scale",
          "a finite factor ≥ 1", swing_variance_scale);
  require_estimator(nonneg(trust_ramp_time), "trust_ramp_time", "a finite time ≥ 0 s", trust_ramp_time);
  require_estimator(std::isfinite(ground_height), "ground_height", "a finite height in m", ground_height);
  require_estimator(pos(init_position), "init_position", "a finite value > 0 m", init_position);
  require_estimator(pos(init_velocity), "init_velocity", "a finite value > 0 m/s", init_velocity);
  require_estimator(pos(init_foot), "init_foot", "a finite value > 0 m", init_foot);
  require_estimator(pos(max_dt), "max_dt", "a finite time > 0 s", max_dt);
  attitude.validate();
  require_estimator(foot_stiffness > 0.0, "foot_stiffness", "a stiffness > 0 N/m (inf: rigid)", foot_stiffness);
  require_estimator(std::isfinite(foot_compression_offset) && foot_compression_offset >= 0.0, "foot_compression_offset",
          "a finite offset ≥ 0 m", foot_compression_offset);
  require_estimator(rolling_compression_fraction >= 0.0 && rolling_compression_fraction <= 1.0, "rolling_compression_fraction",
          "a fraction in [0, 1]", rolling_compression_fraction);
  require_estimator(std::isfinite(foot_creep_rate), "foot_creep_rate", "a finite rate in m/(s·N)", foot_creep_rate);
}

bool leg_ground_force_W(const RobotMeasurement& m, const Mat3& R_WB, int leg, Vec3& F_W) noexcept {
  // quasi-static leg: J_BFᵀ F_B = τ_gravity − τ (F: the ground's force on the foot, torso frame)
  const Mat3& J = m.J_BF_B[leg];
  const double det = J.determinant();
  if (!(std::abs(det) > 1e-9)) return false;
  const Vec3 rhs = m.tau_gravity.segment<3>(kJointsPerLeg * leg) - m.tau.segment<3>(kJointsPerLeg * leg);
  F_W = R_WB * (J.transpose().inverse() * rhs);
  return true;
}

double* kinematic_inertial_field(KinematicInertialSettings& s, std::string_view name) noexcept {
  if (name == "process_position") return &s.process_position;
  if (name == "process_velocity") return &s.process_velocity;
  if (name == "process_foot_stance") return &s.process_foot_stance;
  if (name == "process_foot_swing") return &s.process_foot_swing;
  if (name == "meas_foot_position") return &s.meas_foot_position;
  if (name == "meas_foot_velocity") return &s.meas_foot_velocity;
  if (name == "meas_foot_height") return &s.meas_foot_height;
  if (name == "trust_ramp_time") return &s.trust_ramp_time;
  if (name == "foot_stiffness") return &s.foot_stiffness;
  if (name == "foot_compression_offset") return &s.foot_compression_offset;
  if (name == "rolling_compression_fraction") return &s.rolling_compression_fraction;
  if (name == "foot_creep_rate") return &s.foot_creep_rate;
  if (name == "process_attitude") return &s.attitude.process_attitude;
  if (name == "meas_attitude") return &s.attitude.meas_attitude;
  return nullptr;
}

void apply_calibration(const EstimatorCalibration& c, KinematicInertialSettings& s) noexcept {
  for (const auto& f : kEstimatorCalibrationFields)
    if (const auto& v = c.*f.member)
      if (double* field = kinematic_inertial_field(s, f.name)) *field = *v;  // every key has a field (tested)
}

KinematicInertialEstimator::KinematicInertialEstimator(double foot_radius, const KinematicInertialSettings& settings,
                                                       KneeType knee)
    : foot_radius_(foot_radius), knee_(knee), settings_(settings), attitude_(settings.attitude) {
  settings_.validate();
  if (!(std::isfinite(foot_radius) && foot_radius >= 0.0))
    throw InputError("estimator settings", "foot_radius", "expected a finite radius ≥ 0 m, got " + format_general(foot_radius, 9));
}

void KinematicInertialEstimator::reset(const RobotMeasurement& m) {
  attitude_.reset(m.imu_quat, m.imu_gyro);
  const Mat3 R_WB = attitude_.quat_WB().toRotationMatrix();
  s_.setZero();
  s_.segment<3>(kPos) = m.p_WB;  // the odometry frame is anchored at the start pose
  P_.setZero();
  P_.diagonal().segment<3>(kPos).setConstant(settings_.init_position * settings_.init_position);
  P_.diagonal().segment<3>(kVel).setConstant(settings_.init_velocity * settings_.init_velocity);
  for (int l = 0; l < kNumLegs; ++l) {
    s_.segment<3>(kFoot + 3 * l) = m.p_WB + R_WB * m.r_BF_B[l];
    P_.diagonal().segment<3>(kFoot + 3 * l).setConstant(settings_.init_foot * settings_.init_foot);
    contact_time_[l] = m.contact[l] ? settings_.trust_ramp_time : 0.0;
    trust_[l] = m.contact[l] ? 1.0 : 0.0;
    compression_[l] = 0.0;
    creep_W_[l].setZero();
  }
  planned_.fill(true);  // the robot stands at a reset
  t_prev_ = m.t;
  initialized_ = false;
  fill_outputs(m, R_WB);
  initialized_ = true;
}

bool KinematicInertialEstimator::supported(const RobotMeasurement& m, int leg) const noexcept {
  return m.contact[leg] && (planned_[leg] || !settings_.use_planned_stance);
}

void KinematicInertialEstimator::update_trust(const RobotMeasurement& m, double dt) noexcept {
  const double ramp = settings_.trust_ramp_time;
  for (int l = 0; l < kNumLegs; ++l) {
    const bool on = supported(m, l);
    contact_time_[l] = on ? std::min(contact_time_[l] + dt, ramp) : 0.0;
    trust_[l] = !on ? 0.0 : ramp > 0.0 ? contact_time_[l] / ramp : 1.0;
  }
}

void KinematicInertialEstimator::update_compression(const RobotMeasurement& m, const Mat3& R_WB) noexcept {
  for (int l = 0; l < kNumLegs; ++l) {
    compression_[l] = 0.0;
    creep_W_[l].setZero();
    Vec3 F_W;
    if (!supported(m, l) || !leg_ground_force_W(m, R_WB, l, F_W)) continue;  // a singular leg: no force estimate
    creep_W_[l] = settings_.foot_creep_rate * Vec3(F_W.x(), F_W.y(), 0.0);
    if (!std::isfinite(settings_.foot_stiffness)) continue;
    compression_[l] = std::max(F_W.z(), 0.0) / settings_.foot_stiffness + (F_W.z() > 0.0 ? settings_.foot_compression_offset : 0.0);
  }
}

void KinematicInertialEstimator::predict(const RobotMeasurement& m, const Mat3& R_WB, double dt) noexcept {
  const Vec3 a_W = R_WB * m.imu_acc - Vec3(0.0, 0.0, kGravity);
  s_.segment<3>(kPos) += s_.segment<3>(kVel) * dt + 0.5 * a_W * dt * dt;
  s_.segment<3>(kVel) += a_W * dt;
  // P ← F P Fᵀ with F = I + [0 I dt; 0 0] on (p, v): rows and columns of p gain dt × those of v.
  P_.middleRows<3>(kPos) += dt * P_.middleRows<3>(kVel);
  P_.middleCols<3>(kPos) += dt * P_.middleCols<3>(kVel);
  const KinematicInertialSettings& k = settings_;
  P_.diagonal().segment<3>(kPos).array() += k.process_position * k.process_position * dt;
  P_.diagonal().segment<3>(kVel).array() += k.process_velocity * k.process_velocity * dt;
  for (int l = 0; l < kNumLegs; ++l) {
    // a rolling stance foot's centre moves with the sphere (its contact point stays)
    if (k.rolling_foot && supported(m, l)) s_.segment<3>(kFoot + 3 * l) += rolling_centre_velocity(m, R_WB, l, rolling_radius(l), knee_) * dt;
    s_.segment<3>(kFoot + 3 * l) += creep_W_[l] * dt;  // a creeping contact point (0 unless supported)
    const double w = trust_[l];
    const double q = w * k.process_foot_stance * k.process_foot_stance +
                     (1.0 - w) * k.process_foot_swing * k.process_foot_swing;
    P_.diagonal().segment<3>(kFoot + 3 * l).array() += q * dt;
  }
}

void KinematicInertialEstimator::correct(const RobotMeasurement& m, const Mat3& R_WB) noexcept {
  const KinematicInertialSettings& k = settings_;
  H_.setZero();
  y_.setZero();
  const double var_pos = k.meas_foot_position * k.meas_foot_position;
  const double var_vel = k.meas_foot_velocity * k.meas_foot_velocity;
  const double var_h = k.meas_foot_height * k.meas_foot_height;
  for (int l = 0; l < kNumLegs; ++l) {
    const Vec3& r_B = m.r_BF_B[l];
    const Vec3 rd_B = m.J_BF_B[l] * m.qd.segment<3>(kJointsPerLeg * l);
    const double suspect = 1.0 + (1.0 - trust_[l]) * (k.swing_variance_scale - 1.0);
    // p_F − p = R r_BF
    H_.block<3, 3>(kRowPos + 3 * l, kPos) = -Mat3::Identity();
    H_.block<3, 3>(kRowPos + 3 * l, kFoot + 3 * l) = Mat3::Identity();
    y_.segment<3>(kRowPos + 3 * l) = R_WB * r_B;
    r_var_.segment<3>(kRowPos + 3 * l).setConstant(var_pos);
    // v = −R (ω × r + ṙ) for a foot centre at rest; a rolling sphere's contact point is at rest
    // instead, its centre moving at ω_shank × ρ e_z (shank_angular_velocity_B)
    H_.block<3, 3>(kRowVel + 3 * l, kVel) = Mat3::Identity();
    y_.segment<3>(kRowVel + 3 * l) = -R_WB * (m.imu_gyro.cross(r_B) + rd_B);
    if (k.rolling_foot) y_.segment<3>(kRowVel + 3 * l) += rolling_centre_velocity(m, R_WB, l, rolling_radius(l), knee_);
    y_.segment<3>(kRowVel + 3 * l) += creep_W_[l];  // the contact point's creep under the leg's force
    r_var_.segment<3>(kRowVel + 3 * l).setConstant(var_vel * suspect);
    // p_F,z = ground + foot radius − compression (a weak prior that makes the height observable)
    if (k.meas_foot_height > 0.0) {
      H_(kRowHeight + l, kFoot + 3 * l + 2) = 1.0;
      y_(kRowHeight + l) = k.ground_height + foot_radius_ - compression_[l];
      r_var_(kRowHeight + l) = var_h * suspect;
    } else {
      r_var_(kRowHeight + l) = 1.0;  // a zero row: no information
    }
  }
  y_ -= H_ * s_;  // innovation
  PHt_.noalias() = P_ * H_.transpose();
  S_.noalias() = H_ * PHt_;
  S_.diagonal() += r_var_;
  const Eigen::LLT<Eigen::Matrix<double, kM, kM>> llt(S_);
  if (llt.info() != Eigen::Success) return;  // keep the prediction (cannot happen for P ⪰ 0)
  K_ = llt.solve(PHt_.transpose()).transpose();  // K = P Hᵀ S⁻¹
  s_.noalias() += K_ * y_;
  P_ -= K_ * PHt_.transpose();  // (I − K H) P
  P_ = 0.5 * (P_ + P_.transpose()).eval();
}

void KinematicInertialEstimator::fill_outputs(const RobotMeasurement& m, const Mat3& R_WB) noexcept {
  const Quat& q_WB = attitude_.quat_WB();
  Vec3 rpy = rpy_from_quat(q_WB);
  if (initialized_) {
    constexpr double two_pi = 2.0 * std::numbers::pi;
    rpy.z() += two_pi * std::round((yaw_prev_ - rpy.z()) / two_pi);
  }
  yaw_prev_ = rpy.z();
  const Vec3 p = s_.segment<3>(kPos), v = s_.segment<3>(kVel);
  const Vec3 omega_W = R_WB * m.imu_gyro;
  x_.segment<3>(sx::p) = p;
  x_.segment<3>(sx::theta) = rpy;
  x_.segment<3>(sx::v) = v;
  x_.segment<3>(sx::w) = omega_W;
  view_ = m;
  view_.p_WB = p;
  view_.quat_WB = q_WB;
  view_.imu_quat = q_WB;  // the fused attitude for every consumer of the view
  view_.v_WB = v;
  view_.omega_B = m.imu_gyro;
  view_.omega_W = omega_W;
  for (int l = 0; l < kNumLegs; ++l) {
    const Vec3& r_B = m.r_BF_B[l];
    view_.p_WF[l] = p + R_WB * r_B;
    view_.v_WF[l] = v + R_WB * (m.imu_gyro.cross(r_B) + m.J_BF_B[l] * m.qd.segment<3>(kJointsPerLeg * l));
    view_.J_F[l] = R_WB * m.J_BF_B[l];
  }
}

void KinematicInertialEstimator::update(const RobotMeasurement& m) noexcept {
  if (!initialized_) {
    reset(m);
    return;
  }
  const double dt = std::clamp(m.t - t_prev_, 0.0, settings_.max_dt);
  t_prev_ = m.t;
  attitude_.update(m.imu_gyro, m.imu_quat, dt);
  const Mat3 R_WB = attitude_.quat_WB().toRotationMatrix();
  update_trust(m, dt);
  update_compression(m, R_WB);
  if (dt > 0.0) predict(m, R_WB, dt);
  correct(m, R_WB);
  fill_outputs(m, R_WB);
}

const RobotMeasurement& KinematicInertialEstimator::measurement(const RobotMeasurement&) const noexcept {
  return view_;
}

std::unique_ptr<StateEstimator> make_state_estimator(const EstimatorSettings& settings, const RobotDescription& robot) {
  settings.validate();
  if (settings.kind == EstimatorKind::kf)
    return std::make_unique<KinematicInertialEstimator>(robot.foot_radius, settings.kf, robot.knee);
  return std::make_unique<GroundTruthEstimator>(true);
}

}  // namespace pinnpc::locomotion
