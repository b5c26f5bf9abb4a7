#include "ident/payload_identifier.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "common/error.hpp"

namespace pinnpc::ident {

namespace {

const SettingCheck require{"", "identification.", 6};

}  // namespace

void IdentificationSettings::validate() const {
  law.validate();
  mass.validate();
  forces.validate();
  require(std::isfinite(max_time) && max_time >= 0.0, "max_time", "a time ≥ 0 s", max_time);
  require(std::isfinite(e_threshold) && e_threshold > 0.0, "e_threshold", "a moment > 0 N·m", e_threshold);
  require(std::isfinite(mass_threshold) && mass_threshold > 0.0, "mass_threshold", "a mass > 0 kg", mass_threshold);
  require(std::isfinite(settle_window) && settle_window > 0.0, "settle_window", "a time > 0 s", settle_window);
  require(std::isfinite(min_time) && min_time >= 0.0, "min_time", "a time ≥ 0 s", min_time);
  require(std::isfinite(min_payload_mass) && min_payload_mass > 0.0, "min_payload_mass", "a mass > 0 kg",
          min_payload_mass);
  require(std::isfinite(offset_z) && std::abs(offset_z) <= 1.0, "offset_z", "a height within ±1 m", offset_z);
  trot_mass.validate();
  require(std::isfinite(trot_calibration_delay) && trot_calibration_delay >= 0.0, "trot_calibration_delay",
          "a time ≥ 0 s", trot_calibration_delay);
  require(std::isfinite(trot_calibration_time) && trot_calibration_time > 0.0, "trot_calibration_time", "a time > 0 s",
          trot_calibration_time);
  require(std::isfinite(change_threshold) && change_threshold > 0.0, "change_threshold", "a mass > 0 kg",
          change_threshold);
  require(std::isfinite(reconverge_gain) && reconverge_gain >= 1.0, "reconverge_gain", "a factor ≥ 1",
          reconverge_gain);
  require(std::isfinite(reconverge_time) && reconverge_time >= 0.0, "reconverge_time", "a time ≥ 0 s",
          reconverge_time);
}

Vec3 offset_from_payload_p(const Vec3& p, double m_p, const Mat3& R, const Mat3& I_W, const Vec3& com_B,
                           double offset_z, double gravity) noexcept {
  // I_W p = (R r) × (−m_p g e_z) = m_p g [e_z]× R r,  r = offset − com_B (torso frame).
  const Vec3 b = I_W * p / (m_p * gravity);
  Mat3 ez_x;
  ez_x << 0.0, -1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0;
  const Mat3 M = ez_x * R;
  const double r_z = offset_z - com_B.z();
  const Eigen::Matrix<double, 3, 2> A = M.leftCols<2>();
  const Vec3 rhs = b - M.col(2) * r_z;
  const Eigen::Vector2d r_xy = (A.transpose() * A).inverse() * (A.transpose() * rhs);
  return Vec3(r_xy.x() + com_B.x(), r_xy.y() + com_B.y(), offset_z);
}

Vec3 legs_weight_moment(double robot_mass, const Mat3& R, const Vec3& com_robot_B, const Vec3& com_B,
                        double gravity) noexcept {
  return (robot_mass * (R * (com_robot_B - com_B))).cross(Vec3(0.0, 0.0, -gravity));
}

PayloadIdentifier::PayloadIdentifier(const RobotDescription& robot, const IdentificationSettings& settings)
    : settings_(settings),
      robot_mass_(robot.mass_total),
      inertia_B_(robot.inertia_B),
      com_B_(robot.com_B),
      mass_(robot.mass_total, settings.mass),
      trot_mass_(robot.mass_total, settings.trot_mass),
      torque_(settings.law) {
  settings_.validate();
  if (!(inertia_B_.allFinite() && std::abs(inertia_B_.determinant()) > 0.0))
    throw InputError(robot.model_file, "inertia_B", "expected an invertible robot inertia");
}

void PayloadIdentifier::measure_terms(const RobotMeasurement& m) noexcept {
  R_WB_ = m.imu_quat.normalized().toRotationMatrix();
  inertia_W_ = R_WB_ * inertia_B_ * R_WB_.transpose();
  inertia_W_inv_ = inertia_W_.inverse();
  omega_W_ = R_WB_ * m.imu_gyro;
  estimate_foot_forces(m, settings_.forces, forces_);
  const Vec3 c_W = R_WB_ * com_B_;
  Vec3 moment = Vec3::Zero();
  for (int l = 0; l < kNumLegs; ++l)
    if (forces_.counted[l]) moment += (m.p_WF[l] - m.p_WB - c_W).cross(forces_.F_W[l]);
  u_ = inertia_W_inv_ * moment;
  k_ = inertia_W_inv_ * legs_weight_moment(robot_mass_, R_WB_, m.com_robot_B, com_B_, gravity_);
}

void PayloadIdentifier::reset(const RobotMeasurement& m) noexcept {
  measure_terms(m);
  mass_.reset();
  torque_.reset(omega_W_);
  t0_ = t_prev_ = support_since_ = m.t;
  first_ = true;
  done_ = settings_.max_time <= 0.0;
  settled_time_ = -1.0;
  done_time_ = done_ ? m.t : -1.0;
  blocks_stored_ = block_head_ = 0;
  acc_p_.setZero();
  acc_m_ = acc_t_ = 0.0;
  acc_t0_ = m.t;
  z_est_.setZero();
  e_ = std::numeric_limits<double>::infinity();
  p_BP_B_.setZero();
  trot_ = calibrated_ = false;
  t_end_ = m_end_ = cal_sum_ = bias_ = m_trot_ = m_acc_ = 0.0;
  cal_n_ = 0;
  change_time_ = boost_until_ = -1.0;
  trot_mass_.reset();
  torque_.set_gain(settings_.law.K);
}

double PayloadIdentifier::payload_mass() const noexcept {
  if (!trot_) return mass_.payload_mass();
  return calibrated_ ? m_trot_ : m_end_;
}

dynamics::PayloadEstimate PayloadIdentifier::estimate() const noexcept {
  return {std::max(0.0, payload_mass()), p_BP_B_};
}

void PayloadIdentifier::start_trot(double t) noexcept {
  trot_ = true;
  calibrated_ = false;
  t_end_ = t;
  m_end_ = m_acc_ = m_trot_ = mass_.payload_mass();
  cal_sum_ = 0.0;
  cal_n_ = 0;
  bias_ = 0.0;
  trot_mass_.reset();
}

void PayloadIdentifier::update_trot(double t, double sum_Fz, double f_z, double dt, bool counted) noexcept {
  if (boost_until_ >= 0.0 && t >= boost_until_ - 1e-9) {  // re-converged: back to K
    torque_.set_gain(settings_.law.K);
    boost_until_ = -1.0;
    m_acc_ = m_trot_;
  }
  if (counted) trot_mass_.update(sum_Fz, f_z, dt, settings_.mass.min_specific_force);
  if (!trot_mass_.block_completed() || !trot_mass_.full()) return;
  const double raw = trot_mass_.payload_mass();
  const double since = t - t_end_;
  if (!calibrated_) {
    if (std::abs(raw - m_end_) > settings_.change_threshold) {
      calibrated_ = true;  // a change during the calibration: no bias, follow at once
      bias_ = 0.0;
    } else if (since >= settings_.trot_calibration_delay + settings_.trot_calibration_time - 1e-9) {
      calibrated_ = true;
      bias_ = cal_n_ > 0 ? cal_sum_ / cal_n_ - m_end_ : 0.0;
    } else {
      if (since >= settings_.trot_calibration_delay - 1e-9) {
        cal_sum_ += raw;
        ++cal_n_;
      }
      return;
    }
  }
  m_trot_ = raw - bias_;
  if (boost_until_ < 0.0 && std::abs(m_trot_ - m_acc_) > settings_.change_threshold) {
    change_time_ = t;
    if (settings_.reconverge_time > 0.0) {
      torque_.set_gain(settings_.reconverge_gain * settings_.law.K);
      boost_until_ = t + settings_.reconverge_time;
    } else {
      m_acc_ = m_trot_;
    }
  }
}

void PayloadIdentifier::update(const RobotMeasurement& m) noexcept {
  if (done_ && !settings_.continuous) return;
  const double dt = first_ ? 0.0 : m.t - t_prev_;
  if (!(dt >= 0.0)) return;
  first_ = false;
  t_prev_ = m.t;
  measure_terms(m);
  int counted = 0;
  for (bool c : forces_.counted) counted += c ? 1 : 0;
  const double sum_Fz = forces_.sum().z(), f_z = (R_WB_ * m.imu_acc).z();
  if (trot_) update_trot(m.t, sum_Fz, f_z, dt, counted > 0);
  if (counted > 0) {
    mass_.update(sum_Fz, f_z, dt);
    torque_.update(u_, k_, omega_W_, dt);
  } else {
    support_since_ = m.t;
  }
  update_offset();
  update_settling(m.t, dt);
  if (done_ && settings_.continuous && !trot_) start_trot(m.t);
}

void PayloadIdentifier::update_offset() noexcept {
  const double m_p = payload_mass();
  if (!(m_p >= settings_.min_payload_mass)) {
    p_BP_B_.setZero();
    return;
  }
  p_BP_B_ = offset_from_payload_p(torque_.estimate(), m_p, R_WB_, inertia_W_, com_B_, settings_.offset_z, gravity_);
}

void PayloadIdentifier::update_settling(double t, double dt) noexcept {
  acc_p_ += dt * torque_.estimate();
  acc_m_ += dt * mass_.payload_mass();
  acc_t_ += dt;
  const double T_block = settings_.settle_window / kBlocks;
  if (acc_t_ >= T_block - 1e-12) {
    block_p_[block_head_] = acc_p_ / acc_t_;
    block_m_[block_head_] = acc_m_ / acc_t_;
    block_t_[block_head_] = acc_t0_ + 0.5 * acc_t_;
    const int newest = block_head_;
    block_head_ = (block_head_ + 1) % (kBlocks + 1);
    if (blocks_stored_ < kBlocks + 1) ++blocks_stored_;
    acc_p_.setZero();
    acc_m_ = acc_t_ = 0.0;
    acc_t0_ = t;
    if (blocks_stored_ == kBlocks + 1) {
      const int oldest = block_head_;  // the slot the next block overwrites
      const double T = block_t_[newest] - block_t_[oldest];
      const Vec3 dp = block_p_[newest] - block_p_[oldest];
      // p̂ + Ψ − p = z with ż = −K z: the newer mean minus the older is z_new (1 − e^{K T}).
      for (int a = 0; a < 3; ++a) z_est_(a) = dp(a) / (1.0 - std::exp(settings_.law.K(a) * T));
      e_ = (inertia_W_ * z_est_).norm();
      const double dm = std::abs(block_m_[newest] - block_m_[oldest]);
      const bool supported = t - support_since_ >= settings_.settle_window - 1e-9;
      if (!done_ && supported && t - t0_ >= settings_.min_time && e_ <= settings_.e_threshold &&
          dm <= settings_.mass_threshold) {
        settled_time_ = t;
        done_ = true;
        done_time_ = t;
      }
    }
  }
  if (!done_ && t - t0_ >= settings_.max_time - 1e-9) {
    done_ = true;
    done_time_ = t;
  }
}

Vec3 PayloadIdentifier::auxiliary_control(const Vec3& e1) const noexcept {
  return torque_.auxiliary_control(e1, omega_W_, k_);
}

}  // namespace pinnpc::ident
