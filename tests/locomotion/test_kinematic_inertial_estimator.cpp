// KinematicInertialEstimator on synthetic data: a known smooth base trajectory, a trot whose
// stance feet stay fixed on the ground and whose swing feet move, and the IMU and leg
// kinematics generated from it exactly (leg Jacobian J_BF = I, so q̇_leg = ṙ_BF).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "locomotion/kinematic_inertial_estimator.hpp"
#include "support/alloc_counter.hpp"
#include "zero_measurement.hpp"

using namespace pinnpc;
using namespace pinnpc::locomotion;

namespace {

constexpr double kTick = 0.001;     // s
constexpr double kFootRadius = 0.02;  // m, foot sphere
constexpr double kPeriod = 0.4;   // s, trot period (duty 0.5)
const double kTwoPi = 2.0 * std::numbers::pi;

Vec3 base_position(double t) {
  return Vec3(1.0 + 0.2 * t, -0.5 + 0.03 * std::sin(kTwoPi * 0.5 * t), 0.38 + 0.01 * std::sin(kTwoPi * t));
}
Vec3 base_velocity(double t) {
  return Vec3(0.2, 0.03 * kTwoPi * 0.5 * std::cos(kTwoPi * 0.5 * t), 0.01 * kTwoPi * std::cos(kTwoPi * t));
}
Vec3 base_acceleration(double t) {
  const double w1 = kTwoPi * 0.5, w2 = kTwoPi;
  return Vec3(0.0, -0.03 * w1 * w1 * std::sin(w1 * t), -0.01 * w2 * w2 * std::sin(w2 * t));
}
Mat3 base_rotation(double t) {
  return rotation_from_rpy(Vec3(0.04 * std::sin(1.7 * t), -0.05 + 0.03 * std::sin(1.3 * t), 2.95 + 0.3 * t));
}
// rad/s, body frame: vee(Rᵀ Ṙ) by a central difference (error O(h²)).
Vec3 base_rate_B(double t) {
  constexpr double h = 1e-5;
  const Mat3 W = base_rotation(t).transpose() * (base_rotation(t + h) - base_rotation(t - h)) / (2.0 * h);
  return Vec3(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)), 0.5 * (W(1, 0) - W(0, 1)));
}

// The robot description the factory reads (its foot sphere and knees).
RobotDescription synthetic_robot() {
  RobotDescription r;
  r.foot_radius = kFootRadius;
  return r;
}

const Vec3 kFootNominal_B[kNumLegs] = {Vec3(0.3, 0.15, -0.36), Vec3(0.3, -0.15, -0.36), Vec3(-0.3, 0.15, -0.36),
                                       Vec3(-0.3, -0.15, -0.36)};

// Trot: LF+RH stand in the first half period, RF+LH in the second.
bool in_stance(int leg, double t) {
  const bool first_half = std::fmod(t, kPeriod) < 0.5 * kPeriod;
  return (leg == 0 || leg == 3) == first_half;
}

// The synthetic robot: stance feet are fixed where they touched down (under their nominal
// position); a swing foot follows the base's nominal point plus a lift arc.
class SyntheticTrot {
 public:
  // switch_lag: s, the foot switch stays closed this long after the planned lift-off (the
  // loaded foot rising out of its compression) while the foot already follows its swing.
  // stance_force_W: N, world, the ground's force on every stance foot (from the legs' efforts,
  // J_BF = I); creep_rate: m/(s·N), a stance foot slides at creep_rate × its horizontal part.
  explicit SyntheticTrot(double switch_lag = 0.0, const Vec3& stance_force_W = Vec3::Zero(), double creep_rate = 0.0)
      : switch_lag_(switch_lag), force_W_(stance_force_W), creep_W_(creep_rate * Vec3(stance_force_W.x(), stance_force_W.y(), 0.0)) {
    for (int l = 0; l < kNumLegs; ++l) {
      anchor_[l] = touchdown_point(l, 0.0);
      was_stance_[l] = true;
    }
  }
  // The exact measurement at time t (t increasing by kTick between calls).
  RobotMeasurement at(double t) {
    RobotMeasurement m = test::zero_measurement();
    m.t = t;
    const Mat3 R = base_rotation(t);
    const Vec3 p = base_position(t), v = base_velocity(t), w_B = base_rate_B(t);
    m.p_WB = p;
    m.v_WB = v;
    m.quat_WB = Quat(R);
    m.imu_quat = m.quat_WB;
    m.imu_gyro = w_B;
    m.imu_acc = R.transpose() * (base_acceleration(t) + Vec3(0.0, 0.0, kGravity));
    for (int l = 0; l < kNumLegs; ++l) {
      const bool st = in_stance(l, t);
      if (st && !was_stance_[l]) anchor_[l] = touchdown_point(l, t), touchdown_t_[l] = t;
      was_stance_[l] = st;
      Vec3 pF, vF;
      if (st) {
        pF = anchor_[l] + creep_W_ * (t - touchdown_t_[l]);
        vF = creep_W_;
        m.tau.segment<3>(3 * l) = -R.transpose() * force_W_;  // J_BFᵀ F_B = τ_gravity − τ
      } else {
        const double s = std::fmod(t, 0.5 * kPeriod) / (0.5 * kPeriod);
        const Vec3 lift(0.0, 0.0, 0.08 * std::sin(std::numbers::pi * s));
        const Vec3 lift_d(0.0, 0.0, 0.08 * std::numbers::pi * std::cos(std::numbers::pi * s) / (0.5 * kPeriod));
        pF = p + R * kFootNominal_B[l] + lift;
        vF = v + R * w_B.cross(kFootNominal_B[l]) + lift_d;
      }
      const Vec3 r_B = R.transpose() * (pF - p);
      m.r_BF_B[l] = r_B;
      m.J_BF_B[l] = Mat3::Identity();
      m.qd.segment<3>(3 * l) = R.transpose() * (vF - v) - w_B.cross(r_B);  // ṙ_B
      m.p_WF[l] = pF;
      m.contact[l] = st || (t >= switch_lag_ && in_stance(l, t - switch_lag_));
      planned_[l] = st;
    }
    return m;
  }
  // The gait plan's stance flags of the last at().
  const std::array<bool, kNumLegs>& planned() const { return planned_; }

 private:
  static Vec3 touchdown_point(int leg, double t) {
    Vec3 p = base_position(t) + base_rotation(t) * kFootNominal_B[leg];
    p.z() = kFootRadius;
    return p;
  }
  double switch_lag_ = 0.0;
  Vec3 force_W_ = Vec3::Zero(), creep_W_ = Vec3::Zero();
  std::array<Vec3, kNumLegs> anchor_ = zero_per_leg<Vec3>();
  std::array<double, kNumLegs> touchdown_t_{};
  std::array<bool, kNumLegs> was_stance_{};
  std::array<bool, kNumLegs> planned_{};
};

// Sensor noise as the simulator adds it (docs/ident.md values; q̇ noise here is ṙ noise, J = I).
struct Noise {
  double gyro = 0.0055, acc = 0.04, qd = 0.02, orientation = 0.001;
  std::mt19937_64 rng{7};
  std::normal_distribution<double> n{0.0, 1.0};
  void apply(RobotMeasurement& m) {
    for (int a = 0; a < 3; ++a) m.imu_gyro(a) += gyro * n(rng);
    for (int a = 0; a < 3; ++a) m.imu_acc(a) += acc * n(rng);
    for (int k = 0; k < 12; ++k) m.qd(k) += qd * n(rng);
    const Vec3 d(orientation * n(rng), orientation * n(rng), orientation * n(rng));
    m.imu_quat = (m.imu_quat * Quat(Eigen::AngleAxisd(d.norm(), d.normalized()))).normalized();
  }
};

}  // namespace

TEST(KinematicInertialEstimator, NoiseFreeErrorConvergesFromAWrongStart) {
  SyntheticTrot robot;
  KinematicInertialSettings s;
  s.rolling_foot = false;  // the synthetic feet do not roll (and J_BF = I has no joint axes)
  KinematicInertialEstimator est(kFootRadius, s);
  RobotMeasurement m0 = robot.at(0.0);
  m0.p_WB.z() += 0.05;  // the start pose is 5 cm too high; the velocity starts at 0 (truth 0.2 m/s)
  est.reset(m0);
  double max_v_err = 0.0, max_z_err = 0.0, xy_drift = 0.0;
  for (int k = 1; k <= 6000; ++k) {
    const RobotMeasurement m = robot.at(k * kTick);
    est.update(m);
    if (k % 500 == 0)
      std::printf("t %.1f s: |v err| %.5f m/s, z err %.5f m\n", k * kTick, (est.state().segment<3>(sx::v) - m.v_WB).norm(),
                  est.state()(sx::p + 2) - m.p_WB.z());
    if (k * kTick < 3.0) continue;
    const State& x = est.state();
    max_v_err = std::max(max_v_err, (x.segment<3>(sx::v) - m.v_WB).norm());
    max_z_err = std::max(max_z_err, std::abs(x(sx::p + 2) - m.p_WB.z()));
    xy_drift = std::max(xy_drift, (x.segment<2>(sx::p) - m.p_WB.head<2>()).norm());
    // the attitude filter's orientation, within its discretization error of the exact IMU's
    EXPECT_LT(wrap_angles(x.segment<3>(sx::theta) - rpy_from_quat(est.attitude().quat_WB())).norm(), 1e-12);
    EXPECT_LT((x.segment<3>(sx::theta) - rpy_from_quat(m.imu_quat)).head<2>().norm(), 1e-6);
  }
  // Exact kinematic velocity rows: the velocity error is the discretization's, O(|ȧ| dt) ≈ 1e-4.
  EXPECT_LT(max_v_err, 2e-3);
  // The stance-foot height rows make z observable: the 5 cm start error is removed.
  EXPECT_LT(max_z_err, 2e-3);
  // x, y are not observable (odometry): their error is what the start transient integrated,
  // ≤ 0.2 m/s × the velocity's settling time (tens of ms), and it stops growing.
  EXPECT_LT(xy_drift, 0.02);
}

TEST(KinematicInertialEstimator, NoisySteadyStateVelocityErrorMatchesTheCovariance) {
  SyntheticTrot robot;
  Noise noise;
  KinematicInertialSettings s;
  s.rolling_foot = false;
  // Settings matched to the noise: per tick var(v) grows by (σ_acc² + (g σ_θ)²) dt², i.e. a
  // random walk of density √((σ_acc² + (g σ_θ)²) dt); a stance leg's velocity row has σ ≈ σ_q̇
  // (plus |r| σ_gyro); the kinematic position rows have |r| σ_θ.
  s.process_velocity = std::sqrt((0.04 * 0.04 + std::pow(kGravity * 0.001, 2)) * kTick);
  s.meas_foot_velocity = std::hypot(0.02, 0.5 * 0.0055);
  s.meas_foot_position = 0.5 * 0.001 + 1e-4;
  s.process_foot_stance = 1e-4;
  KinematicInertialEstimator est(kFootRadius, s);
  est.reset(robot.at(0.0));
  double sum_sq = 0.0, sum_var = 0.0;
  int n = 0;
  for (int k = 1; k <= 6000; ++k) {
    RobotMeasurement m = robot.at(k * kTick);
    noise.apply(m);
    est.update(m);
    if (k * kTick < 1.0) continue;
    sum_sq += (est.state().segment<3>(sx::v) - m.v_WB).squaredNorm();
    sum_var += est.covariance().block<3, 3>(3, 3).trace();
    ++n;
  }
  const double rms = std::sqrt(sum_sq / n), predicted = std::sqrt(sum_var / n);
  EXPECT_GT(rms, 0.5 * predicted);
  EXPECT_LT(rms, 2.0 * predicted);
  EXPECT_LT(rms, 0.05);  // the closed-loop acceptance bound, with margin
}

TEST(KinematicInertialEstimator, MeasurementViewComesFromTheEstimateAndKinematics) {
  SyntheticTrot robot;
  KinematicInertialSettings s;
  s.rolling_foot = false;
  KinematicInertialEstimator est(kFootRadius, s);
  est.reset(robot.at(0.0));
  for (int k = 1; k <= 500; ++k) est.update(robot.at(k * kTick));
  RobotMeasurement m = robot.at(501 * kTick);
  est.update(m);
  m.p_WB += Vec3(5.0, 5.0, 5.0);  // a view must not read the base truth: poison it afterwards
  const RobotMeasurement& v = est.measurement(m);
  const Mat3 R = est.attitude().quat_WB().toRotationMatrix();  // the fused attitude, ≈ the exact IMU's
  EXPECT_LT(Eigen::AngleAxisd(Quat(R).conjugate() * m.imu_quat).angle(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(v.quat_WB.conjugate() * Quat(R)).angle(), 1e-15);
  EXPECT_LT(Eigen::AngleAxisd(v.imu_quat.conjugate() * Quat(R)).angle(), 1e-15);
  const Vec3 p = est.state().segment<3>(sx::p);
  EXPECT_LT((v.p_WB - p).norm(), 1e-15);
  for (int l = 0; l < kNumLegs; ++l) {
    EXPECT_LT((v.p_WF[l] - (p + R * m.r_BF_B[l])).norm(), 1e-12);
    EXPECT_LT((v.p_WF[l] - m.p_WF[l]).norm(), 0.01);  // the estimate is close to the truth
    if (m.contact[l]) {
      EXPECT_LT(v.v_WF[l].norm(), 2e-3);  // stance feet at rest
    }
    EXPECT_LT((v.J_F[l] - R).norm(), 1e-12);               // R J_BF with J_BF = I
  }
}

// An estimator with a 20 ms trust ramp, reset at rest with every foot switch closed.
struct TrustRamp : ::testing::Test {
  static KinematicInertialSettings ramp_settings() {
    KinematicInertialSettings s;
    s.trust_ramp_time = 0.02;
    return s;
  }
  KinematicInertialSettings s = ramp_settings();
  KinematicInertialEstimator est{kFootRadius, s};
  RobotMeasurement m = test::zero_measurement();
  TrustRamp() {
    m.contact.fill(true);
    est.reset(m);
  }
};

TEST_F(TrustRamp, RampsInAfterTouchdown) {
  EXPECT_DOUBLE_EQ(est.trust(0), 1.0);
  m.contact[0] = false;
  m.t = 0.001;
  est.update(m);
  EXPECT_DOUBLE_EQ(est.trust(0), 0.0);
  m.contact[0] = true;
  for (int k = 2; k <= 11; ++k) {
    m.t = k * 0.001;
    est.update(m);
  }
  EXPECT_NEAR(est.trust(0), 0.5, 1e-9);  // 10 ms of 20 ms
  for (int k = 12; k <= 40; ++k) {
    m.t = k * 0.001;
    est.update(m);
  }
  EXPECT_DOUBLE_EQ(est.trust(0), 1.0);
}

TEST_F(TrustRamp, FollowsThePlannedStanceWhileTheSwitchStaysClosed) {
  std::array<bool, kNumLegs> plan{false, true, true, true};  // leg 0 planned in swing, switch closed
  est.set_planned_stance(plan);
  m.t = 0.001;
  est.update(m);
  EXPECT_DOUBLE_EQ(est.trust(0), 0.0);
  EXPECT_DOUBLE_EQ(est.trust(1), 1.0);
  // back in planned stance, the switch closed throughout: the ramp starts at the planned touchdown
  plan[0] = true;
  for (int k = 2; k <= 11; ++k) {
    m.t = k * 0.001;
    est.set_planned_stance(plan);
    est.update(m);
  }
  EXPECT_NEAR(est.trust(0), 0.5, 1e-9);  // 10 ms of 20 ms
  // planned stance but the switch open (a late touchdown): no trust
  m.contact[2] = false;
  m.t = 0.012;
  est.update(m);
  EXPECT_DOUBLE_EQ(est.trust(2), 0.0);
  // use_planned_stance = false: the switch alone
  s.use_planned_stance = false;
  KinematicInertialEstimator sw(kFootRadius, s);
  m.contact.fill(true);
  sw.reset(m);
  plan[0] = false;
  sw.set_planned_stance(plan);
  m.t = 0.013;
  sw.update(m);
  EXPECT_DOUBLE_EQ(sw.trust(0), 1.0);
}

// The foot switch stays closed 13 ms after the planned lift-off while the foot rises (as the
// Kirin's loaded foot does in MuJoCo): with the plan the filter drops the leg at the planned
// lift-off and keeps the noise-free velocity error at the discretization's; on the switch alone
// the lifting foot is taken for a stance foot.
TEST(KinematicInertialEstimator, PlannedLiftOffRemovesTheLiftingFootsVelocityBias) {
  const auto max_v_error = [](bool use_plan) {
    SyntheticTrot robot(0.013);
    KinematicInertialSettings s;
    s.rolling_foot = false;
    s.use_planned_stance = use_plan;
    KinematicInertialEstimator est(kFootRadius, s);
    est.reset(robot.at(0.0));
    double max_err = 0.0;
    for (int k = 1; k <= 4000; ++k) {
      const RobotMeasurement m = robot.at(k * kTick);
      est.set_planned_stance(robot.planned());
      est.update(m);
      if (k * kTick >= 1.0) max_err = std::max(max_err, (est.state().segment<3>(sx::v) - m.v_WB).norm());
    }
    return max_err;
  };
  const double with_plan = max_v_error(true), switch_only = max_v_error(false);
  std::printf("max |v error| from 1 s: with the plan %.5f m/s, switch only %.5f m/s\n", with_plan, switch_only);
  EXPECT_LT(with_plan, 2e-3);
  EXPECT_GT(switch_only, 10.0 * with_plan);  // the lag matters: the test exercises the plan
}

// Soft feet creep under the horizontal force they transmit (MuJoCo's soft friction): stance feet
// sliding at c F_h. A filter that models the creep (foot_creep_rate = c) reads the base velocity
// without bias; one that assumes the contact point at rest reads the body c |F_h| too fast.
TEST(KinematicInertialEstimator, CreepingStanceFeetAreReadWithTheCreepRate) {
  const Vec3 F_W(40.0, -15.0, 150.0);  // N: the ground pushes the feet forward and sideways
  constexpr double c = 2e-4;           // m/(s·N): the feet slide back at −c F_h = (−8, 3, 0) mm/s
  const auto mean_v_error = [&](double creep_rate) {
    SyntheticTrot robot(0.0, F_W, -c);
    KinematicInertialSettings s;
    s.rolling_foot = false;
    s.foot_stiffness = std::numeric_limits<double>::infinity();
    s.foot_creep_rate = creep_rate;
    s.attitude.meas_attitude = 0.0;  // R_WB the exact IMU's: the test rotates the force with the truth
    KinematicInertialEstimator est(kFootRadius, s);
    est.reset(robot.at(0.0));
    Vec3 sum = Vec3::Zero();
    int n = 0;
    for (int k = 1; k <= 4000; ++k) {
      const RobotMeasurement m = robot.at(k * kTick);
      est.set_planned_stance(robot.planned());
      est.update(m);
      if (k * kTick >= 1.0) sum += est.state().segment<3>(sx::v) - m.v_WB, ++n;
    }
    if (creep_rate != 0.0) {
      EXPECT_NEAR(est.creep_velocity_W(robot.planned()[0] ? 0 : 1).x(), creep_rate * F_W.x(), 1e-12);
      EXPECT_EQ(est.creep_velocity_W(robot.planned()[0] ? 0 : 1).z(), 0.0);
    }
    return Vec3(sum / n);
  };
  const Vec3 modelled = mean_v_error(-c), at_rest = mean_v_error(0.0);
  std::printf("mean v error from 1 s: creep modelled (%.5f %.5f) m/s, contact at rest (%.5f %.5f) m/s\n", modelled.x(),
              modelled.y(), at_rest.x(), at_rest.y());
  EXPECT_LT(modelled.head<2>().norm(), 2e-4);
  // at rest: the feet's slide (−c F_h) is read as the body moving the other way, + c F_h
  EXPECT_NEAR(at_rest.x(), c * F_W.x(), 0.3 * c * std::abs(F_W.x()));
  EXPECT_NEAR(at_rest.y(), c * F_W.y(), 0.3 * c * std::abs(F_W.y()));
}

// A standing robot whose loaded feet sink δ = F_n / k into the ground: the leg forces come from
// the joint efforts (J_BF = I: τ = −F_B), and the height rows read the compressed foot.
TEST(KinematicInertialEstimator, HeightRowsReadTheLoadedFootsCompression) {
  constexpr double k_foot = 4e5, F_n = 800.0;  // N/m, N per foot
  const double delta = F_n / k_foot;           // 2 mm
  const Mat3 R = rotation_from_rpy(Vec3(0.02, -0.05, 2.95));
  const Vec3 p(0.3, -0.2, 0.38);
  RobotMeasurement m = test::zero_measurement();
  m.p_WB = p;
  m.quat_WB = Quat(R);
  m.imu_quat = m.quat_WB;
  m.imu_acc = R.transpose() * Vec3(0.0, 0.0, kGravity);
  for (int l = 0; l < kNumLegs; ++l) {
    Vec3 pF = p + R * kFootNominal_B[l];
    pF.z() = kFootRadius - delta;
    m.p_WF[l] = pF;
    m.r_BF_B[l] = R.transpose() * (pF - p);
    m.J_BF_B[l] = Mat3::Identity();
    m.tau.segment<3>(3 * l) = -R.transpose() * Vec3(0.0, 0.0, F_n);  // J_BFᵀ F_B = τ_gravity − τ
    m.contact[l] = true;
  }
  const auto z_error = [&](double stiffness, double& compression) {
    KinematicInertialSettings s;
    s.foot_stiffness = stiffness;
    KinematicInertialEstimator est(kFootRadius, s);
    RobotMeasurement m0 = m;
    m0.p_WB.z() += 0.005;  // start 5 mm off, so that the height rows must bring z in
    est.reset(m0);
    for (int k = 1; k <= 3000; ++k) {
      m.t = k * kTick;
      est.update(m);
    }
    compression = est.compression(0);
    return est.state()(sx::p + 2) - p.z();
  };
  double c_model = 0.0, c_rigid = 0.0;
  const double e_model = z_error(k_foot, c_model);
  const double e_rigid = z_error(std::numeric_limits<double>::infinity(), c_rigid);
  std::printf("z error after 3 s: compression model %.6f m, rigid foot %.6f m (delta %.4f m)\n", e_model, e_rigid, delta);
  EXPECT_NEAR(c_model, delta, 1e-12);
  EXPECT_EQ(c_rigid, 0.0);
  EXPECT_LT(std::abs(e_model), 1e-4);
  EXPECT_NEAR(e_rigid, delta, 2e-4);  // a rigid-foot filter reads the base δ too high
}

TEST(KinematicInertialEstimator, UpdateAllocatesNothing) {
  SyntheticTrot robot;
  std::vector<RobotMeasurement> ms;
  for (int k = 0; k <= 300; ++k) ms.push_back(robot.at(k * kTick));
  auto est = make_state_estimator({EstimatorKind::kf, {}}, synthetic_robot());
  est->reset(ms[0]);
  test_support::AllocationCounter counter;
  for (int k = 1; k <= 300; ++k) {
    est->update(ms[k]);
    (void)est->measurement(ms[k]);
  }
  EXPECT_EQ(counter.count(), 0);
}

TEST(KinematicInertialEstimator, BadSettingsNameTheField) {
  KinematicInertialSettings s;
  s.meas_foot_velocity = -1.0;
  try {
    s.validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "meas_foot_velocity");
    EXPECT_NE(std::string(e.what()).find("expected"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("got -1"), std::string::npos);
  }
  s = {};
  s.swing_variance_scale = 0.5;
  EXPECT_THROW(s.validate(), InputError);
  s = {};
  s.process_foot_swing = 1e-6;  // below the stance value
  EXPECT_THROW(s.validate(), InputError);
  for (double k : {0.0, -1.0, std::nan("")}) {
    s = {};
    s.foot_stiffness = k;
    try {
      s.validate();
      FAIL() << "expected InputError for foot_stiffness " << k;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "foot_stiffness");
    }
  }
  s = {};
  s.foot_stiffness = std::numeric_limits<double>::infinity();  // rigid
  EXPECT_NO_THROW(s.validate());
  for (double c : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    s = {};
    s.foot_creep_rate = c;
    try {
      s.validate();
      FAIL() << "expected InputError for foot_creep_rate " << c;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "foot_creep_rate");
    }
  }
  s = {};
  s.foot_creep_rate = -5e-5;  // a soft foot sliding against its force
  EXPECT_NO_THROW(s.validate());
  for (double f : {-0.1, 1.5}) {
    s = {};
    s.rolling_compression_fraction = f;
    try {
      s.validate();
      FAIL() << "expected InputError for rolling_compression_fraction " << f;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "rolling_compression_fraction");
    }
  }
  EXPECT_THROW(KinematicInertialEstimator(-0.01), InputError);
}

// The shank turns with the hip joints and, for a revolute knee, with the knee; the knee axis is
// the hip's y after the HAA rotation. Checked against the composition of the joint rotations
// R_x(q_HAA) R_y(q_HFE) R_y(q_KFE) differentiated numerically.
TEST(KinematicInertialEstimator, ShankRateHasTheKneeOnlyForARevoluteKnee) {
  Vec12 q = Vec12::Zero(), qd = Vec12::Zero();
  const int leg = 2, j = 3 * leg;
  q(j) = 0.31, q(j + 1) = 0.7, q(j + 2) = -1.4;
  qd(j) = 0.9, qd(j + 1) = -2.1, qd(j + 2) = 3.3;
  const Vec3 w_B(0.05, -0.2, 0.1);
  const auto R_leg = [&](double h, bool knee) {
    const Vec12 qh = q + h * qd;
    Mat3 R = (Eigen::AngleAxisd(qh(j), Vec3::UnitX()) * Eigen::AngleAxisd(qh(j + 1), Vec3::UnitY())).toRotationMatrix();
    if (knee) R = R * Eigen::AngleAxisd(qh(j + 2), Vec3::UnitY()).toRotationMatrix();
    return R;
  };
  for (const bool revolute : {false, true}) {
    constexpr double h = 1e-6;
    const Mat3 R = R_leg(0.0, revolute);
    const Mat3 W = (R_leg(h, revolute) - R_leg(-h, revolute)) / (2.0 * h) * R.transpose();  // [ω_leg]× in the torso
    const Vec3 expected = w_B + Vec3(W(2, 1), W(0, 2), W(1, 0));
    const Vec3 got = shank_angular_velocity_B(w_B, q, qd, leg, revolute ? KneeType::revolute : KneeType::prismatic);
    EXPECT_LT((got - expected).norm(), 1e-8) << (revolute ? "revolute" : "prismatic") << ": " << got.transpose()
                                             << " vs " << expected.transpose();
  }
}

TEST(KinematicInertialEstimator, FactoryMakesTheKindAsked) {
  EXPECT_NE(dynamic_cast<GroundTruthEstimator*>(make_state_estimator({}, synthetic_robot()).get()), nullptr);
  EXPECT_NE(dynamic_cast<KinematicInertialEstimator*>(make_state_estimator({EstimatorKind::kf, {}}, synthetic_robot()).get()),
            nullptr);
}

// A robot's calibration (robot map `estimator:`) replaces exactly the fields it sets: every key
// of the section names a field of the settings, and an empty calibration changes nothing.
TEST(KinematicInertialEstimator, CalibrationReplacesTheFieldsItSets) {
  KinematicInertialSettings defaults, s;
  apply_calibration(EstimatorCalibration{}, s);
  for (const auto& f : kEstimatorCalibrationFields)
    EXPECT_EQ(*kinematic_inertial_field(s, f.name), *kinematic_inertial_field(defaults, f.name))
        << f.name;
  double value = 0.25;
  for (const auto& f : kEstimatorCalibrationFields) {
    ASSERT_NE(kinematic_inertial_field(s, f.name), nullptr) << f.name;
    EstimatorCalibration c;
    c.*f.member = value;
    KinematicInertialSettings t;
    apply_calibration(c, t);
    EXPECT_EQ(*kinematic_inertial_field(t, f.name), value) << f.name;
    int changed = 0;
    for (const auto& g : kEstimatorCalibrationFields)
      changed += *kinematic_inertial_field(t, g.name) != *kinematic_inertial_field(s, g.name);
    EXPECT_EQ(changed, 1) << f.name;
    value += 0.01;
  }
  EXPECT_EQ(kinematic_inertial_field(s, "no_such_field"), nullptr);
}
