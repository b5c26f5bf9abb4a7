// The p-estimator of the paper's eqs. (14)–(17) on the SRB model alone (no MuJoCo): the
// error z = p̂ − p + Ψ decays exponentially with rate K, and the auxiliary control law
// drives the orientation error to zero.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>
#include <vector>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"
#include "dynamics/srb_model.hpp"
#include "ident/torque_estimator.hpp"

using namespace pinnpc;
using pinnpc::ident::AdaptiveLawSettings;
using pinnpc::ident::TorqueEstimator;

namespace {

// Least-squares slope of y over t.
double slope(const std::vector<double>& t, const std::vector<double>& y) {
  const double n = static_cast<double>(t.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    st += t[i];
    sy += y[i];
    stt += t[i] * t[i];
    sty += t[i] * y[i];
  }
  return (n * sty - st * sy) / (n * stt - st * st);
}

// A Kirin-sized SRB (the paper's model: CoM at the base origin, no gyroscopic term) standing
// on four feet, whose torque is commanded by the auxiliary control law and realized exactly
// by least-norm foot forces; the estimator gets the measured u and ω each step.
struct ClosedLoop {
  dynamics::SrbParams params;
  dynamics::SrbModel model;
  FootVecs r_c;
  dynamics::Payload w;
  TorqueEstimator est;
  State x = State::Zero();
  Mat3 R_ref = Mat3::Identity();
  double m_p = 40.0;

  static dynamics::SrbParams make_params() {
    dynamics::SrbParams p;
    p.mass = 50.0;
    p.inertia_B = Vec3(1.39, 3.42, 4.20).asDiagonal();
    return p;
  }

  ClosedLoop(const Vec3& p_true, const AdaptiveLawSettings& law, double yaw)
      : params(make_params()), model(params), est(law) {
    x(sx::p + 2) = 0.38;
    x(sx::theta + 2) = yaw;
    R_ref = rotation_from_rpy(Vec3(0, 0, yaw));
    const double sx_[4] = {0.3, 0.3, -0.3, -0.3}, sy_[4] = {0.23, -0.23, 0.23, -0.23};
    for (int l = 0; l < 4; ++l) r_c.segment<3>(3 * l) = R_ref * Vec3(sx_[l], sy_[l], -0.38);
    w << m_p, p_true;
    est.reset(x.segment<3>(sx::w));
  }

  Vec3 orientation_error() const {
    const Eigen::AngleAxisd aa(rotation_from_rpy(x.segment<3>(sx::theta)) * R_ref.transpose());
    return aa.angle() * aa.axis();
  }

  // One step of dt: returns z = estimate − p after the step.
  Vec3 step(double dt) {
    const Mat3 R = rotation_from_rpy(x.segment<3>(sx::theta));
    const Mat3 I_W = R * params.inertia_B * R.transpose();
    const Vec3 u_aux = est.auxiliary_control(orientation_error(), x.segment<3>(sx::w), Vec3::Zero());
    Eigen::Matrix<double, 6, 12> A;
    for (int l = 0; l < 4; ++l) {
      A.block<3, 3>(0, 3 * l).setIdentity();
      A.block<3, 3>(3, 3 * l) = skew(r_c.segment<3>(3 * l));
    }
    Eigen::Matrix<double, 6, 1> wrench;
    wrench << 0.0, 0.0, (params.mass + m_p) * kGravity, I_W * u_aux;
    const Input F = A.transpose() * (A * A.transpose()).ldlt().solve(wrench);
    Vec3 moment = Vec3::Zero();
    for (int l = 0; l < 4; ++l) moment += r_c.segment<3>(3 * l).cross(F.segment<3>(3 * l));
    const Vec3 u_meas = I_W.inverse() * moment;
    x = dynamics::rk4_step(model, x, F, r_c, w, dt);
    est.update(u_meas, Vec3::Zero(), x.segment<3>(sx::w), dt);
    return est.estimate() - w.tail<3>();
  }
};

void expect_rate(const AdaptiveLawSettings& law, const Vec3& p_true, double yaw) {
  ClosedLoop cl(p_true, law, yaw);
  const double dt = 1e-3;
  std::vector<double> t;
  std::array<std::vector<double>, 3> logz;
  double e1_peak = 0.0;
  for (int k = 1; k <= 20000; ++k) {
    const Vec3 z = cl.step(dt);
    e1_peak = std::max(e1_peak, cl.orientation_error().norm());
    const double tk = k * dt;
    if (tk >= 0.2 && tk <= 4.0) {
      t.push_back(tk);
      for (int a = 0; a < 3; ++a) logz[a].push_back(std::log(std::abs(z(a))));
    }
  }
  for (int a = 0; a < 3; ++a) {
    if (p_true(a) == 0.0) continue;
    // Discrete law: z⁺ = (1 − K dt) z, i.e. a continuous rate −ln(1 − K dt)/dt = K (1 + K dt/2 + …).
    const double expected = -std::log(1.0 - law.K(a) * dt) / dt;
    EXPECT_NEAR(-slope(t, logz[a]), expected, 2e-3 * expected) << "axis " << a;
    EXPECT_NEAR(expected, law.K(a), 2e-3 * law.K(a));
  }
  // The auxiliary law brings the orientation back: after 20 s the error is < 1e-3 of its peak.
  EXPECT_GT(e1_peak, 1e-4);
  EXPECT_LT(e1_peak, 0.02);
  EXPECT_LT(cl.orientation_error().norm(), 1e-3 * e1_peak);
  EXPECT_LT(cl.x.segment<3>(sx::w).norm(), 1e-3);
  EXPECT_LT((cl.est.estimate() - p_true).norm(), 1e-6 * p_true.norm());
}

}  // namespace

TEST(TorqueEstimator, ErrorDecaysWithRateKOnTheSrbModelPaperGains) {
  AdaptiveLawSettings law;  // K = 1.7 I, W = 0.6 I, V = 0.8 I
  // p small enough that the soft auxiliary law (poles 0.6 and 0.8 s⁻¹) keeps the attitude
  // within ~10 mrad, where the SRB's I_W(Θ) is constant to 1e-4 and ẋ₂₂ = u + k + p holds.
  expect_rate(law, Vec3(0.002, -0.0035, 0.0004), 0.0);
}

TEST(TorqueEstimator, ErrorDecaysWithRateKPerAxisAtAHeading) {
  AdaptiveLawSettings law;
  law.K = Vec3(1.0, 2.5, 1.7);
  expect_rate(law, Vec3(-0.0012, 0.0007, -0.0003), 2.95);
}

TEST(TorqueEstimator, EulerConsistentMeasurementsGiveTheGeometricError) {
  // With x22⁺ = x22 + dt (u + k + p) exactly, z⁺ = (1 − K dt) z to rounding, for any u and k.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-5.0, 5.0);
  AdaptiveLawSettings law;
  law.K = Vec3(1.7, 0.9, 3.0);
  TorqueEstimator est(law);
  const Vec3 p(1.5, -2.0, 0.25);
  Vec3 x22(0.1, -0.2, 0.05);
  est.reset(x22, Vec3(0.3, 0.3, 0.3));
  const double dt = 2e-3;
  Vec3 z = est.estimate() - p;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 u(U(rng), U(rng), U(rng)), kk(U(rng), U(rng), U(rng));
    x22 += dt * (u + kk + p);
    est.update(u, kk, x22, dt);
    z = (Vec3::Ones() - dt * law.K).cwiseProduct(z);
    ASSERT_LT((est.estimate() - p - z).norm(), 1e-9) << k;
  }
  EXPECT_NEAR((est.estimate() - p).x(), (0.3 - 1.5) * std::pow(1.0 - 1.7 * dt, 2000), 1e-9);
}

TEST(TorqueEstimator, AuxiliaryLawGivesTheAuxiliaryErrorDynamics) {
  // ē = ė₁ + W e₁ with ė₁ = x22 and ẋ22 = u + k + p:  dē/dt = u + k + p + W x22 = −z − V ē.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  AdaptiveLawSettings law;
  TorqueEstimator est(law);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec3 x22(U(rng), U(rng), U(rng)), e1(U(rng), U(rng), U(rng)), k(U(rng), U(rng), U(rng));
    const Vec3 p(U(rng), U(rng), U(rng));
    est.reset(x22, Vec3(U(rng), U(rng), U(rng)));
    const Vec3 u = est.auxiliary_control(e1, x22, k);
    const Vec3 z = est.estimate() - p;
    const Vec3 e_bar = x22 + law.W.cwiseProduct(e1);
    const Vec3 e_bar_dot = u + k + p + law.W.cwiseProduct(x22);
    EXPECT_LT((e_bar_dot - (-z - law.V.cwiseProduct(e_bar))).norm(), 1e-12);
  }
}

TEST(TorqueEstimator, ResetStartsTheEstimateAtP0AndGainsAreValidated) {
  TorqueEstimator est;
  est.reset(Vec3(0.5, -0.2, 0.1), Vec3(1.0, 2.0, 3.0));
  EXPECT_LT((est.estimate() - Vec3(1.0, 2.0, 3.0)).norm(), 1e-15);
  EXPECT_LT((est.p_hat() - (Vec3(1.0, 2.0, 3.0) - 1.7 * Vec3(0.5, -0.2, 0.1))).norm(), 1e-15);
  AdaptiveLawSettings bad;
  bad.K.y() = 0.0;
  try {
    TorqueEstimator e(bad);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "identification.K");
  }
  bad = AdaptiveLawSettings{};
  bad.V.z() = std::nan("");
  EXPECT_THROW(bad.validate(), InputError);
}

// The faster re-convergence after a detected payload change (docs/ident.md): set_gain keeps the
// estimate p̂ + K x₂₂ where it is, and from then on the error decays with the new gain —
// z⁺ = (1 − K' dt) z with Euler-consistent data — and with K again after switching back.
TEST(TorqueEstimator, SetGainKeepsTheEstimateAndChangesTheRate) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-5.0, 5.0);
  AdaptiveLawSettings law;
  TorqueEstimator est(law);
  const Vec3 p(-3.0, 4.0, 0.5);
  Vec3 x22(0.2, -0.1, 0.03);
  est.reset(x22);
  const double dt = 1e-3;
  Vec3 z = est.estimate() - p;
  for (const double factor : {3.0, 1.0}) {
    const Vec3 before = est.estimate();
    est.set_gain(factor * law.K);
    EXPECT_LT((est.estimate() - before).norm(), 1e-12) << factor;
    EXPECT_EQ(est.gain(), factor * law.K);
    for (int k = 0; k < 500; ++k) {
      const Vec3 u(U(rng), U(rng), U(rng)), kk(U(rng), U(rng), U(rng));
      x22 += dt * (u + kk + p);
      est.update(u, kk, x22, dt);
      z = (Vec3::Ones() - dt * factor * law.K).cwiseProduct(z);
      ASSERT_LT((est.estimate() - p - z).norm(), 1e-9) << factor << " " << k;
    }
  }
}
