// The convex MPC predictor against finite differences of the SRB model (src/dynamics) where
// the convex model applies (roll = pitch = 0 at the reference yaw, ω = 0, no gyroscopic
// term; the orientation columns are dropped by construction), its exact zero-order-hold
// discretization against a fine numerical integration, the payload terms and the declared
// sparsity.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "common/rotation.hpp"
#include "dynamics/srb_model.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

namespace {

constexpr double kDt = 0.03;

struct Case {
  State x_bar;
  Input u;
  HorizonData data;
};

// A linearization point of the convex model: level at the reference yaw, ω = 0; random
// position, velocity, forces, feet and payload.
Case sample(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Case c;
  const double yaw = 3.1 * U(rng);
  c.data.x_ref[0] = standing_state();
  c.data.x_ref[0](sx::theta + 2) = yaw;
  c.x_bar = State::Zero();
  c.x_bar.segment<3>(sx::p) = Vec3(U(rng), U(rng), 0.38 + 0.05 * U(rng));
  c.x_bar(sx::theta + 2) = yaw;
  c.x_bar.segment<3>(sx::v) = Vec3(U(rng), U(rng), 0.2 * U(rng));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    c.u.segment<3>(3 * leg) = Vec3(80.0 * U(rng), 80.0 * U(rng), 300.0 + 200.0 * U(rng));
    c.data.r_c[0].segment<3>(3 * leg) =
        Vec3((leg < 2 ? 0.3 : -0.3) + 0.05 * U(rng), (leg % 2 == 0 ? 0.22 : -0.22) + 0.05 * U(rng), -0.38);
  }
  c.data.payload = dynamics::Payload(60.0 * (1.0 + U(rng)), 2.0 * U(rng), 2.0 * U(rng), 0.5 * U(rng));
  return c;
}

template <int Cols, class F>
Eigen::Matrix<double, 12, Cols> central_difference(const Eigen::Matrix<double, Cols, 1>& z, F f, double h = 1e-6) {
  Eigen::Matrix<double, 12, Cols> J;
  for (int i = 0; i < Cols; ++i) {
    Eigen::Matrix<double, Cols, 1> zp = z, zm = z;
    zp[i] += h;
    zm[i] -= h;
    J.col(i) = (f(zp) - f(zm)) / (2.0 * h);
  }
  return J;
}

// The SRB's continuous linearization restricted to what the convex model keeps: ∂f/∂x with
// the orientation columns zeroed, ∂f/∂u, and the affine term g = f(x̄, 0) − A x̄.
struct Continuous {
  Mat12 A, B;
  State g;
};

// With analytic = true from the SRB's analytic Jacobians (themselves finite-difference
// tested in tests/dynamics), else by central differences of f.
Continuous srb_continuous(const dynamics::SrbModel& srb, const Case& c, bool analytic) {
  const FootVecs& r = c.data.r_c[0];
  const dynamics::Payload& w = c.data.payload;
  Continuous m;
  if (analytic) {
    dynamics::SrbJacobians J;
    srb.f_jacobians(c.x_bar, c.u, r, w, J);
    m.A = J.A;
    m.B = J.B;
  } else {
    m.A = central_difference<12>(c.x_bar, [&](const State& x) { return srb.f(x, c.u, r, w); });
    m.B = central_difference<12>(c.u, [&](const Input& u) { return srb.f(c.x_bar, u, r, w); });
  }
  m.A.middleCols<3>(sx::theta).setZero();
  m.g = srb.f(c.x_bar, Input::Zero(), r, w) - m.A * c.x_bar;
  return m;
}

double scaled_error(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

}  // namespace

TEST(ConvexPredictor, MatchesTheSrbLinearizationDiscretizedExactly) {
  const dynamics::SrbParams params = kirin_params();  // gyroscopic off: the convex model's
  const dynamics::SrbModel srb(params);
  const ConvexSrbPredictor pred(params);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Case c = sample(rng);
    AffineModel m;
    pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m);
    const Continuous ct = srb_continuous(srb, c, false);
    // Zero-order hold of ẋ = A x + B u + g with A² = 0: A_d = I + A dt, B_d = (dt + dt²/2 A) B.
    ASSERT_LT((ct.A * ct.A).cwiseAbs().maxCoeff(), 1e-8);
    const Mat12 S = kDt * Mat12::Identity() + 0.5 * kDt * kDt * ct.A;
    EXPECT_LT(scaled_error(m.A, Mat12::Identity() + kDt * ct.A), 1e-8) << trial;
    EXPECT_LT(scaled_error(m.B, S * ct.B), 1e-8) << trial;
    EXPECT_LT(scaled_error(m.c, S * ct.g), 1e-8) << trial;
  }
}

TEST(ConvexPredictor, DiscreteStepEqualsFineIntegration) {
  // Integrate the continuous convex model with 3000 RK4 substeps from a state with ω ≠ 0 and
  // compare with the closed-form step (independent of the closed form's derivation).
  const dynamics::SrbParams params = kirin_params();
  const dynamics::SrbModel srb(params);
  const ConvexSrbPredictor pred(params);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 5; ++trial) {
    const Case c = sample(rng);
    const Continuous ct = srb_continuous(srb, c, true);
    State x0 = c.x_bar;
    x0.segment<3>(sx::w) = Vec3(0.3, -0.2, 0.5);
    x0(sx::theta) = 0.02;
    auto f = [&](const State& x) -> State { return ct.A * x + ct.B * c.u + ct.g; };
    State x = x0;
    const int n = 3000;
    const double h = kDt / n;
    for (int i = 0; i < n; ++i) {
      const State k1 = f(x), k2 = f(x + 0.5 * h * k1), k3 = f(x + 0.5 * h * k2), k4 = f(x + h * k3);
      x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
    AffineModel m;
    pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m);
    EXPECT_LT((m.A * x0 + m.B * c.u + m.c - x).cwiseAbs().maxCoeff(), 1e-9) << trial;
  }
}

TEST(ConvexPredictor, UsesTheReferenceYawNotTheLinearizationPoint) {
  const ConvexSrbPredictor pred(kirin_params());
  std::mt19937 rng(3);
  Case c = sample(rng);
  AffineModel m1, m2, m3;
  pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m1);
  State other = c.x_bar;
  other.segment<3>(sx::theta) = Vec3(0.2, -0.1, 1.0);
  other.segment<3>(sx::w) = Vec3(1.0, 2.0, 3.0);
  pred.linearize(c.data, 0, kDt, other, 2.0 * c.u, m2);
  EXPECT_EQ(m1.A, m2.A);
  EXPECT_EQ(m1.B, m2.B);
  EXPECT_EQ(m1.c, m2.c);
  c.data.x_ref[0](sx::theta + 2) += 0.5;
  pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m3);
  EXPECT_GT((m3.B - m1.B).cwiseAbs().maxCoeff(), 1e-6);
  // Θ̇ = Rz(ψ)ᵀ ω: the yaw-rate row is the world z rate whatever ψ.
  EXPECT_DOUBLE_EQ(m3.A(sx::theta + 2, sx::w + 2), kDt);
}

TEST(ConvexPredictor, PayloadEntersMassAndTorque) {
  dynamics::SrbParams params = kirin_params();
  params.com_B.setZero();  // base origin = CoM: the terms separate
  const ConvexSrbPredictor pred(params);
  std::mt19937 rng(5);
  Case c = sample(rng);
  const dynamics::Payload w = c.data.payload;
  AffineModel m;
  pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m);
  for (int leg = 0; leg < kNumLegs; ++leg)
    EXPECT_LT((m.B.block<3, 3>(sx::v, 3 * leg) - kDt / (params.mass + w(0)) * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(m.c.segment<3>(sx::w).isApprox(kDt * w.segment<3>(1), 1e-12));
  EXPECT_TRUE(m.c.segment<3>(sx::v).isApprox(Vec3(0.0, 0.0, -kGravity * kDt), 1e-12));
  c.data.payload.setZero();
  AffineModel m0;
  pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m0);
  EXPECT_LT((m0.B.block<3, 3>(sx::v, 0) - kDt / params.mass * Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_TRUE(m0.c.segment<3>(sx::w).isZero(0.0));
}

TEST(ConvexPredictor, StructureCoversEveryNonZero) {
  const ConvexSrbPredictor pred(kirin_params());
  const ModelStructure st = pred.structure();
  EXPECT_EQ(st.A.count(), 12 + 3 + 5);  // identity, p ← v, Θ ← ω (pattern of Rzᵀ)
  std::mt19937 rng(9);
  for (int trial = 0; trial < 20; ++trial) {
    const Case c = sample(rng);
    AffineModel m;
    pred.linearize(c.data, 0, kDt, c.x_bar, c.u, m);
    for (int r = 0; r < 12; ++r)
      for (int col = 0; col < 12; ++col) {
        if (!st.A(r, col)) {
          EXPECT_EQ(m.A(r, col), 0.0) << r << "," << col;
        }
        if (!st.B(r, col)) {
          EXPECT_EQ(m.B(r, col), 0.0) << r << "," << col;
        }
      }
  }
}

TEST(ConvexPredictor, RejectsInvalidParameters) {
  dynamics::SrbParams p = kirin_params();
  p.mass = -1.0;
  EXPECT_THROW(ConvexSrbPredictor{p}, InputError);
}
