// PinnModel, the Eigen inference kernel: the built-in initial condition, the heading-frame
// invariance, Jacobians against central finite differences, the horizon against chained
// single evaluations, and no heap allocation on the hot path.
#include <gtest/gtest.h>

#include <vector>

#include "dynamics/rk4.hpp"
#include "pinn/pinn_model.hpp"
#include "pinn_test_util.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;
using test_util::Sampler;

namespace {

struct Point {
  State x0;
  Input u;
  FootVecs r;
  dynamics::Payload w;
  double T;
};

Point random_point(Sampler& s) {
  Point p;
  p.x0 = s.state();
  const double yaw = p.x0(sx::theta + 2);
  p.u = s.forces(900.0, yaw);
  p.r = s.feet(yaw);
  p.w << s.uniform(0.0, 100.0), s.vec3(-2.0, 2.0);
  p.T = s.uniform(0.005, 0.03);
  return p;
}

// Largest |a − b| / (1 + |a|) elementwise.
// Plain loops: GCC 12 warns falsely on Eigen's vectorized maxCoeff under -march=native.
template <class M>
double max_abs(const M& m) {
  double worst = 0.0;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) worst = std::max(worst, std::abs(m(i, j)));
  return worst;
}
double scaled_error(const Mat12& a, const Mat12& b) {
  double worst = 0.0;
  for (int i = 0; i < 12; ++i)
    for (int j = 0; j < 12; ++j) worst = std::max(worst, std::abs(a(i, j) - b(i, j)) / (1.0 + std::abs(a(i, j))));
  return worst;
}

class PinnModelActivations : public ::testing::TestWithParam<Activation> {};

TEST_P(PinnModelActivations, ZeroWindowReturnsTheInitialStateExactly) {
  const PinnModel model(test_util::random_model(4, 32, GetParam(), 3));
  PinnWorkspace ws(model);
  Sampler s(5);
  for (int k = 0; k < 20; ++k) {
    const Point p = random_point(s);
    const State x = model.predict(ws, p.x0, p.u, p.r, 0.0, p.w);
    EXPECT_EQ(x, p.x0);
    PinnJacobians J;
    model.predict_jacobians(ws, p.x0, p.u, p.r, 0.0, p.w, J);
    EXPECT_EQ(J.A, Mat12::Identity());
    EXPECT_EQ(J.B, Mat12::Zero());
  }
}

// Turning the whole problem about the vertical by α and shifting it horizontally turns the
// prediction the same way (the features are heading-frame quantities).
TEST_P(PinnModelActivations, PredictionIsInvariantToHeadingAndPosition) {
  const PinnModel model(test_util::random_model(3, 48, GetParam(), 4));
  PinnWorkspace ws(model);
  Sampler s(6);
  for (int k = 0; k < 20; ++k) {
    const Point p = random_point(s);
    const double alpha = s.uniform(-3.0, 3.0);
    const Vec3 shift(s.uniform(-5, 5), s.uniform(-5, 5), 0.0);
    const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, alpha));
    auto turn = [&](const State& x) {
      State y = x;
      y.segment<3>(sx::p) = Rz * x.segment<3>(sx::p) + shift;
      y(sx::theta + 2) += alpha;
      y.segment<3>(sx::v) = Rz * x.segment<3>(sx::v);
      y.segment<3>(sx::w) = Rz * x.segment<3>(sx::w);
      return y;
    };
    Input u2;
    FootVecs r2;
    for (int i = 0; i < 4; ++i) {
      u2.segment<3>(3 * i) = Rz * p.u.segment<3>(3 * i);
      r2.segment<3>(3 * i) = Rz * p.r.segment<3>(3 * i);
    }
    dynamics::Payload w2 = p.w;
    w2.segment<3>(1) = Rz * p.w.segment<3>(1);
    const State a = turn(model.predict(ws, p.x0, p.u, p.r, p.T, p.w));
    const State b = model.predict(ws, turn(p.x0), u2, r2, p.T, w2);
    EXPECT_LT(max_abs(a - b), 1e-11) << "k = " << k;
  }
}

// Central differences with h = 1e-6 in every coordinate of x₀ and u. Truncation error is
// O(h²) (the network is smooth, or piecewise linear for ReLU, in the inputs; the heading
// rotation is smooth) and rounding error ≈ 1e-16 · |x| / h ≈ 1e-10, so 1e-6 relative is a
// strict bound. For ReLU a perturbation of 1e-6 crosses a kink (a pre-activation changes
// sign) with a probability of ~1e-6 per neuron and direction; the seeded points below do
// not, and the check would fail loudly if one did.
TEST_P(PinnModelActivations, JacobiansMatchFiniteDifferences) {
  const PinnModel model(test_util::random_model(4, 64, GetParam(), 7));
  PinnWorkspace ws(model);
  Sampler s(8);
  const double h = 1e-6;
  for (int k = 0; k < 10; ++k) {
    const Point p = random_point(s);
    PinnJacobians J;
    const State x = model.predict_jacobians(ws, p.x0, p.u, p.r, p.T, p.w, J);
    EXPECT_LT(max_abs(x - model.predict(ws, p.x0, p.u, p.r, p.T, p.w)), 1e-14);
    Mat12 A_fd, B_fd;
    for (int j = 0; j < 12; ++j) {
      State xp = p.x0, xm = p.x0;
      xp(j) += h;
      xm(j) -= h;
      A_fd.col(j) = (model.predict(ws, xp, p.u, p.r, p.T, p.w) - model.predict(ws, xm, p.u, p.r, p.T, p.w)) / (2 * h);
      Input up = p.u, um = p.u;
      up(j) += h;
      um(j) -= h;
      B_fd.col(j) = (model.predict(ws, p.x0, up, p.r, p.T, p.w) - model.predict(ws, p.x0, um, p.r, p.T, p.w)) / (2 * h);
    }
    EXPECT_LT(scaled_error(J.A, A_fd), 1e-6) << "k = " << k;
    EXPECT_LT(scaled_error(J.B, B_fd), 1e-6) << "k = " << k;
    // The Jacobians are not trivially I and 0: the network contributes.
    EXPECT_GT(max_abs(J.A - Mat12::Identity()), 1e-4);
    EXPECT_GT(max_abs(J.B), 1e-6);
  }
}

TEST_P(PinnModelActivations, RolloutChainsSingleSteps) {
  const PinnModel model(test_util::random_model(4, 32, GetParam(), 9));
  PinnWorkspace ws(model);
  Sampler s(10);
  const Point p = random_point(s);
  constexpr int N = 10;
  std::vector<Input> u(N);
  std::vector<FootVecs> r(N);
  for (int k = 0; k < N; ++k) {
    u[k] = s.forces(900.0, p.x0(sx::theta + 2));
    r[k] = s.feet(p.x0(sx::theta + 2));
  }
  std::vector<State> x(N), x_noj(N);
  std::vector<PinnJacobians> J(N);
  model.rollout(ws, p.x0, u, r, 0.03, p.w, x, J);
  model.rollout(ws, p.x0, u, r, 0.03, p.w, x_noj);
  State prev = p.x0;
  for (int k = 0; k < N; ++k) {
    PinnJacobians Jk;
    const State xk = model.predict_jacobians(ws, prev, u[k], r[k], 0.03, p.w, Jk);
    EXPECT_EQ(x[k], xk);
    EXPECT_EQ(x_noj[k], xk);
    EXPECT_EQ(J[k].A, Jk.A);
    EXPECT_EQ(J[k].B, Jk.B);
    prev = xk;
  }
}

// The model options (layout.hpp): contact inputs, the residual form on the paper's and the
// composite payload's SRB step, and both.
struct Options {
  const char* name;
  ModelForm form;
  bool contact;
  dynamics::PayloadModel payload;
};
class PinnModelOptions : public ::testing::TestWithParam<Options> {
 protected:
  ModelFile model_file(int layers, int width, Activation act, unsigned seed) const {
    return test_util::random_model(layers, width, act, seed, GetParam().form, GetParam().contact, GetParam().payload);
  }
  static StepContext random_context(Sampler& s) {
    StepContext c;
    for (int i = 0; i < kNumLegs; ++i) c.stance[i] = s.uniform(0.0, 1.0) < 0.5;
    c.r_p_B = Vec3(s.uniform(-0.06, 0.06), s.uniform(-0.06, 0.06), s.uniform(0.0, 0.15));
    return c;
  }
};

TEST_P(PinnModelOptions, ZeroWindowReturnsTheInitialStateExactly) {
  for (Activation act : {Activation::relu, Activation::tanh}) {
    const PinnModel model(model_file(3, 32, act, 21));
    PinnWorkspace ws(model);
    Sampler s(22);
    for (int k = 0; k < 10; ++k) {
      const Point p = random_point(s);
      const StepContext c = random_context(s);
      EXPECT_EQ(model.predict(ws, p.x0, p.u, p.r, 0.0, p.w, c), p.x0);
      PinnJacobians J;
      EXPECT_EQ(model.predict_jacobians(ws, p.x0, p.u, p.r, 0.0, p.w, J, c), p.x0);
      EXPECT_EQ(J.A, Mat12::Identity());
      EXPECT_EQ(J.B, Mat12::Zero());
    }
  }
}

// As for the paper's form: r̂_p is a torso-frame quantity and the stance flags are scalars,
// both unchanged by the turn.
TEST_P(PinnModelOptions, PredictionIsInvariantToHeadingAndPosition) {
  const PinnModel model(model_file(3, 48, Activation::silu, 23));
  PinnWorkspace ws(model);
  Sampler s(24);
  for (int k = 0; k < 10; ++k) {
    const Point p = random_point(s);
    const StepContext c = random_context(s);
    const double alpha = s.uniform(-3.0, 3.0);
    const Vec3 shift(s.uniform(-5, 5), s.uniform(-5, 5), 0.0);
    const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, alpha));
    auto turn = [&](const State& x) {
      State y = x;
      y.segment<3>(sx::p) = Rz * x.segment<3>(sx::p) + shift;
      y(sx::theta + 2) += alpha;
      y.segment<3>(sx::v) = Rz * x.segment<3>(sx::v);
      y.segment<3>(sx::w) = Rz * x.segment<3>(sx::w);
      return y;
    };
    Input u2;
    FootVecs r2;
    for (int i = 0; i < 4; ++i) {
      u2.segment<3>(3 * i) = Rz * p.u.segment<3>(3 * i);
      r2.segment<3>(3 * i) = Rz * p.r.segment<3>(3 * i);
    }
    dynamics::Payload w2 = p.w;
    w2.segment<3>(1) = Rz * p.w.segment<3>(1);
    const State a = turn(model.predict(ws, p.x0, p.u, p.r, p.T, p.w, c));
    const State b = model.predict(ws, turn(p.x0), u2, r2, p.T, w2, c);
    EXPECT_LT(max_abs(a - b), 1e-11) << "k = " << k;
  }
}

// Central differences as for the paper's form (same h and bound). The residual form's SRB
// part is smooth; its Jacobians are the exact discrete ones of dynamics/rk4.hpp.
TEST_P(PinnModelOptions, JacobiansMatchFiniteDifferences) {
  for (Activation act : {Activation::relu, Activation::silu}) {
    const PinnModel model(model_file(4, 64, act, 25));
    PinnWorkspace ws(model);
    Sampler s(26);
    const double h = 1e-6;
    for (int k = 0; k < 8; ++k) {
      const Point p = random_point(s);
      const StepContext c = random_context(s);
      PinnJacobians J;
      const State x = model.predict_jacobians(ws, p.x0, p.u, p.r, p.T, p.w, J, c);
      EXPECT_LT(max_abs(x - model.predict(ws, p.x0, p.u, p.r, p.T, p.w, c)), 1e-14);
      Mat12 A_fd, B_fd;
      for (int j = 0; j < 12; ++j) {
        State xp = p.x0, xm = p.x0;
        xp(j) += h;
        xm(j) -= h;
        A_fd.col(j) = (model.predict(ws, xp, p.u, p.r, p.T, p.w, c) - model.predict(ws, xm, p.u, p.r, p.T, p.w, c)) / (2 * h);
        Input up = p.u, um = p.u;
        up(j) += h;
        um(j) -= h;
        B_fd.col(j) = (model.predict(ws, p.x0, up, p.r, p.T, p.w, c) - model.predict(ws, p.x0, um, p.r, p.T, p.w, c)) / (2 * h);
      }
      EXPECT_LT(scaled_error(J.A, A_fd), 1e-6) << activation_name(act) << " k = " << k;
      EXPECT_LT(scaled_error(J.B, B_fd), 1e-6) << activation_name(act) << " k = " << k;
    }
  }
}

// What the options change: the stance flags move the prediction (contact inputs) or not; the
// residual form is the SRB step plus the network's term of the same weights in the direct form.
TEST_P(PinnModelOptions, OptionsEnterThePredictionAsDocumented) {
  const ModelFile f = model_file(3, 32, Activation::tanh, 27);
  const PinnModel model(f);
  ModelFile fd = f;
  fd.form = ModelForm::direct;
  const PinnModel direct(fd);
  PinnWorkspace ws(model), wd(direct);
  Sampler s(28);
  for (int k = 0; k < 5; ++k) {
    const Point p = random_point(s);
    StepContext c = random_context(s), c2 = c;
    c2.stance[k % 4] = !c.stance[k % 4];
    const State a = model.predict(ws, p.x0, p.u, p.r, p.T, p.w, c), b = model.predict(ws, p.x0, p.u, p.r, p.T, p.w, c2);
    if (GetParam().contact)
      EXPECT_GT(max_abs(a - b), 1e-8);
    else
      EXPECT_EQ(a, b);
    if (GetParam().form == ModelForm::residual) {
      const bool composite = GetParam().payload == dynamics::PayloadModel::composite;
      const double m = std::max(0.0, p.w(0));
      const dynamics::SrbModel body(composite ? dynamics::composite_srb_params(f.srb, m, c.r_p_B, m * f.payload.inertia_per_kg)
                                              : f.srb);
      const State x_srb = dynamics::rk4_step(body, p.x0, p.u, p.r, composite ? dynamics::Payload::Zero() : p.w, p.T);
      EXPECT_LT(max_abs(a - (x_srb + direct.predict(wd, p.x0, p.u, p.r, p.T, p.w, c) - p.x0)), 1e-12);
    }
  }
}

TEST_P(PinnModelOptions, RolloutChainsSingleStepsAndAllocatesNothing) {
  const PinnModel model(model_file(4, 96, Activation::relu, 29));
  PinnWorkspace ws(model);
  Sampler s(30);
  const Point p = random_point(s);
  constexpr int N = 10;
  std::vector<Input> u(N);
  std::vector<FootVecs> r(N);
  std::vector<StepContext> c(N);
  for (int k = 0; k < N; ++k) {
    u[k] = s.forces(900.0, p.x0(sx::theta + 2));
    r[k] = s.feet(p.x0(sx::theta + 2));
    c[k] = random_context(s);
    c[k].r_p_B = c[0].r_p_B;
  }
  std::vector<State> x(N), x_noj(N);
  std::vector<PinnJacobians> J(N);
  {
    test_support::AllocationCounter counter;
    for (int rep = 0; rep < 3; ++rep) {
      model.rollout(ws, p.x0, u, r, 0.03, p.w, x, J, c);
      model.rollout(ws, p.x0, u, r, 0.03, p.w, x_noj, {}, c);
    }
    EXPECT_EQ(counter.count(), 0);
  }
  // With Jacobians the steps are predict_jacobians', without them predict's (the SRB step's
  // two evaluations agree to rounding only, so each chain is checked against its own).
  State prev = p.x0, prev_noj = p.x0;
  for (int k = 0; k < N; ++k) {
    PinnJacobians Jk;
    const State xk = model.predict_jacobians(ws, prev, u[k], r[k], 0.03, p.w, Jk, c[k]);
    EXPECT_EQ(x[k], xk);
    EXPECT_EQ(J[k].A, Jk.A);
    EXPECT_EQ(J[k].B, Jk.B);
    prev = xk;
    const State xn = model.predict(ws, prev_noj, u[k], r[k], 0.03, p.w, c[k]);
    EXPECT_EQ(x_noj[k], xn);
    EXPECT_LT(max_abs(x_noj[k] - x[k]), 1e-12);
    prev_noj = xn;
  }
}

// The rigid body's Jacobians (residual form): x(T) is the whole model's, J the SRB step's own;
// the horizon batch (one matrix product per layer for all points) is the single evaluations
// to the rounding of the products' summation order, allocation-free.
TEST_P(PinnModelOptions, BodyJacobiansAreTheSrbStepsAndTheBatchIsTheSingleEvaluations) {
  for (Activation act : {Activation::relu, Activation::tanh, Activation::silu}) {
    const PinnModel model(model_file(4, 96, act, 31));
    PinnWorkspace ws(model);
    Sampler s(32);
    constexpr int N = 10;
    std::vector<State> x0(N), x(N);
    std::vector<Input> u(N);
    std::vector<FootVecs> r(N);
    std::vector<StepContext> c(N);
    std::vector<PinnJacobians> J(N);
    const Point p = random_point(s);
    for (int k = 0; k < N; ++k) {
      x0[k] = s.state();
      u[k] = s.forces(900.0, x0[k](sx::theta + 2));
      r[k] = s.feet(x0[k](sx::theta + 2));
      c[k] = random_context(s);
    }
    if (GetParam().form != ModelForm::residual) {
      // A direct-form model has no rigid body: the batch leaves its outputs untouched.
      const State sentinel = State::Constant(7.0);
      std::fill(x.begin(), x.end(), sentinel);
      model.predict_body_jacobians_batch(ws, x0, u, r, p.T, p.w, c, x, J);
      for (int k = 0; k < N; ++k) EXPECT_EQ(x[k], sentinel);
      return;
    }
    {
      test_support::AllocationCounter counter;
      model.predict_body_jacobians_batch(ws, x0, u, r, p.T, p.w, c, x, J);
      EXPECT_EQ(counter.count(), 0);
    }
    for (int k = 0; k < N; ++k) {
      PinnJacobians Jk, Jfull;
      const State xk = model.predict_body_jacobians(ws, x0[k], u[k], r[k], p.T, p.w, Jk, c[k]);
      EXPECT_LT(max_abs(x[k] - xk), 1e-12) << activation_name(act) << " " << k;
      EXPECT_EQ(J[k].A, Jk.A);
      EXPECT_EQ(J[k].B, Jk.B);
      // The value is the whole model's (predict's); the Jacobians differ from the whole
      // model's by the network's term only, which predict_jacobians adds.
      EXPECT_LT(max_abs(xk - model.predict(ws, x0[k], u[k], r[k], p.T, p.w, c[k])), 1e-12);
      model.predict_jacobians(ws, x0[k], u[k], r[k], p.T, p.w, Jfull, c[k]);
      EXPECT_GT(max_abs(Jfull.B - Jk.B), 0.0);
    }
  }
}

// The float32 batch: the same J (the SRB step's, double), the network's term to float rounding
// (relative to the term's own size), allocation-free; a direct-form model is left untouched.
TEST_P(PinnModelOptions, Float32BatchIsTheFloat64BatchToFloatRounding) {
  if (GetParam().form != ModelForm::residual) return;
  for (Activation act : {Activation::relu, Activation::tanh, Activation::silu}) {
    const PinnModel model(model_file(4, 96, act, 33));
    PinnWorkspace ws(model);
    Sampler s(34);
    constexpr int N = 10;
    std::vector<State> x0(N), x64(N), x32(N);
    std::vector<Input> u(N);
    std::vector<FootVecs> r(N);
    std::vector<StepContext> c(N);
    std::vector<PinnJacobians> J64(N), J32(N);
    const Point p = random_point(s);
    for (int k = 0; k < N; ++k) {
      x0[k] = s.state();
      u[k] = s.forces(900.0, x0[k](sx::theta + 2));
      r[k] = s.feet(x0[k](sx::theta + 2));
      c[k] = random_context(s);
    }
    model.predict_body_jacobians_batch(ws, x0, u, r, p.T, p.w, c, x64, J64, Precision::float64);
    {
      test_support::AllocationCounter counter;
      model.predict_body_jacobians_batch(ws, x0, u, r, p.T, p.w, c, x32, J32, Precision::float32);
      EXPECT_EQ(counter.count(), 0);
    }
    ModelFile fd = model.file();
    fd.form = ModelForm::direct;
    const PinnModel direct(fd);
    PinnWorkspace wd(direct);
    for (int k = 0; k < N; ++k) {
      EXPECT_EQ(J32[k].A, J64[k].A);
      EXPECT_EQ(J32[k].B, J64[k].B);
      // The network's term of step k (the direct model of the same weights minus x₀).
      const double term = max_abs(direct.predict(wd, x0[k], u[k], r[k], p.T, p.w, c[k]) - x0[k]);
      ASSERT_GT(term, 0.0);
      const double rel = max_abs(x32[k] - x64[k]) / term;
      EXPECT_LT(rel, 1e-5) << activation_name(act) << " " << k;
      EXPECT_GT(max_abs(x32[k] - x64[k]), 0.0) << "float32 must round somewhere";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    All, PinnModelOptions,
    ::testing::Values(Options{"contact", ModelForm::direct, true, dynamics::PayloadModel::paper},
                      Options{"residual_paper", ModelForm::residual, false, dynamics::PayloadModel::paper},
                      Options{"residual_composite", ModelForm::residual, false, dynamics::PayloadModel::composite},
                      Options{"residual_composite_contact", ModelForm::residual, true,
                              dynamics::PayloadModel::composite}),
    [](const auto& info) { return std::string(info.param.name); });

INSTANTIATE_TEST_SUITE_P(All, PinnModelActivations,
                         ::testing::Values(Activation::relu, Activation::tanh, Activation::silu),
                         [](const auto& info) { return std::string(activation_name(info.param)); });

TEST(PinnModel, FeaturesFollowTheDocumentedLayout) {
  Sampler s(11);
  const Point p = random_point(s);
  const auto phi = PinnModel::features(p.x0, p.u, p.r, p.T, p.w);
  const double c = std::cos(p.x0(5)), sn = std::sin(p.x0(5));
  EXPECT_EQ(phi(feat::roll), p.x0(3));
  EXPECT_EQ(phi(feat::pitch), p.x0(4));
  EXPECT_NEAR(phi(feat::v), c * p.x0(6) + sn * p.x0(7), 1e-15);
  EXPECT_NEAR(phi(feat::v + 1), -sn * p.x0(6) + c * p.x0(7), 1e-15);
  EXPECT_EQ(phi(feat::w + 2), p.x0(11));
  EXPECT_NEAR(phi(feat::F + 9), c * p.u(9) + sn * p.u(10), 1e-12);
  EXPECT_NEAR(phi(feat::r + 4), -sn * p.r(3) + c * p.r(4), 1e-15);
  EXPECT_EQ(phi(feat::t), p.T);
  EXPECT_EQ(phi(feat::m_p), p.w(0));
  EXPECT_NEAR(phi(feat::p), c * p.w(1) + sn * p.w(2), 1e-15);
  EXPECT_EQ(kFeatureNames[feat::t], "t");
  EXPECT_EQ(kFeatureNames[feat::p + 2], "pH_z");
  EXPECT_EQ(kFeatureNames[feat::F + 11], "FH_RH_z");
}

TEST(PinnModel, HotPathAllocatesNothingAndIsNoexcept) {
  const PinnModel model(test_util::random_model(4, 96, Activation::relu, 12));
  PinnWorkspace ws(model);
  Sampler s(13);
  const Point p = random_point(s);
  PinnJacobians J;
  std::vector<Input> u(10, p.u);
  std::vector<FootVecs> r(10, p.r);
  std::vector<State> x(10);
  std::vector<PinnJacobians> Js(10);
  static_assert(noexcept(model.predict(ws, p.x0, p.u, p.r, p.T, p.w)));
  static_assert(noexcept(model.predict_jacobians(ws, p.x0, p.u, p.r, p.T, p.w, J)));
  static_assert(noexcept(model.rollout(ws, p.x0, u, r, p.T, p.w, x, Js)));

  test_support::AllocationCounter probe_counter;
  std::vector<double> probe(16, 1.0);
  ASSERT_GE(probe_counter.count(), 1);  // the counter works
  ASSERT_EQ(probe.size(), 16u);

  for (Activation act : {Activation::relu, Activation::tanh, Activation::silu}) {
    const PinnModel m(test_util::random_model(4, 96, act, 14));
    PinnWorkspace w(m);
    test_support::AllocationCounter counter;
    State acc = State::Zero();
    for (int k = 0; k < 5; ++k) {
      acc += m.predict(w, p.x0, p.u, p.r, p.T, p.w);
      acc += m.predict_jacobians(w, p.x0, p.u, p.r, p.T, p.w, J);
      m.rollout(w, p.x0, u, r, p.T, p.w, x, Js);
      m.rollout(w, p.x0, u, r, p.T, p.w, x);
      acc += x.back();
    }
    EXPECT_EQ(counter.count(), 0) << activation_name(act);
    EXPECT_TRUE(acc.allFinite());
  }
}

}  // namespace
