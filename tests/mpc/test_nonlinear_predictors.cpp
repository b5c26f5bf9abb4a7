// The NMPC's nonlinear predictors (SRB-RK4, PINN): their affine models are exact at the
// linearization point, first-order accurate around it (SRB-RK4), zero outside their declared
// structure, allocation-free; and the MPC solves a trot horizon with each, its prediction
// agreeing with the nonlinear model rolled out under the solution's forces.
#include <gtest/gtest.h>

#include <random>

#include "dynamics/rk4.hpp"
#include "mpc/mpc.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "mpc_test_util.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

namespace {

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-default.h5";

struct Point {
  State x;
  Input u;
};

// Trot-like points: the standing state perturbed, the weight of `mass` on the stance feet
// of step 0 plus lateral components.
std::vector<Point> random_points(const HorizonData& d, double mass, unsigned seed, int n) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<Point> pts;
  for (int i = 0; i < n; ++i) {
    Point p;
    p.x = standing_state();
    p.x(sx::p + 2) += 0.02 * U(rng);
    for (int j = 0; j < 3; ++j) {
      p.x(sx::theta + j) += 0.08 * U(rng);
      p.x(sx::v + j) += 0.3 * U(rng);
      p.x(sx::w + j) += 0.4 * U(rng);
    }
    p.u = weight_split(d, mass);
    for (int c = 0; c < 12; ++c)
      if (p.u(c - c % 3 + 2) != 0.0) p.u(c) += 40.0 * U(rng);
    pts.push_back(p);
  }
  return pts;
}

// Max |entry| of A and B outside the predictor's structure.
double outside_structure(const ModelStructure& s, const AffineModel& m) {
  double worst = 0.0;
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      if (!s.A(r, c)) worst = std::max(worst, std::abs(m.A(r, c)));
      if (!s.B(r, c)) worst = std::max(worst, std::abs(m.B(r, c)));
    }
  return worst;
}

dynamics::SrbParams params_with(bool gyroscopic) {
  dynamics::SrbParams p = kirin_params();
  p.gyroscopic = gyroscopic;
  return p;
}

}  // namespace

TEST(SrbRk4Predictor, AffineModelIsExactAtThePointAndSecondOrderAccurateAround) {
  for (bool gyro : {false, true}) {
    const SrbRk4Predictor pred(params_with(gyro));
    HorizonData d;
    fill_trot(d, 10, 0.03, 0.05);
    d.payload << 40.0, 0.5, -0.8, 0.1;
    const ModelStructure st = pred.structure();
    for (const Point& p : random_points(d, 90.0, 31 + gyro, 20)) {
      AffineModel m;
      pred.linearize(d, 0, 0.03, p.x, p.u, m);
      const State exact = dynamics::rk4_step(pred.model(), p.x, p.u, d.r_c[0], d.payload, 0.03);
      EXPECT_LT((m.A * p.x + m.B * p.u + m.c - exact).cwiseAbs().maxCoeff(), 1e-11);
      EXPECT_EQ(outside_structure(st, m), 0.0);
      // Around the point the error of the affine model shrinks as h² (ratio 4 per halving).
      State dx;
      Input du;
      for (int i = 0; i < 12; ++i) {
        dx(i) = 0.05 * std::sin(1.0 + i);
        du(i) = 20.0 * std::cos(2.0 + i);
      }
      const auto err = [&](double h) {
        const State xn = dynamics::rk4_step(pred.model(), p.x + h * dx, p.u + h * du, d.r_c[0], d.payload, 0.03);
        return (m.A * (p.x + h * dx) + m.B * (p.u + h * du) + m.c - xn).norm();
      };
      const double ratio = err(0.2) / err(0.1);
      EXPECT_GT(ratio, 3.5) << "gyro " << gyro;
      EXPECT_LT(ratio, 4.5) << "gyro " << gyro;
    }
  }
}

TEST(PinnPredictor, AffineModelIsExactAtThePointAndZeroOutsideItsStructure) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  const PinnPredictor pred(model);
  pinn::PinnWorkspace ws(*model);
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.05);
  d.payload << 60.0, 1.0, -2.0, 0.0;
  const ModelStructure st = pred.structure();
  for (const Point& p : random_points(d, 110.0, 41, 20)) {
    AffineModel m;
    pred.linearize(d, 3, 0.03, p.x, p.u, m);
    const State exact = model->predict(ws, p.x, p.u, d.r_c[3], 0.03, d.payload);
    EXPECT_LT((m.A * p.x + m.B * p.u + m.c - exact).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_EQ(outside_structure(st, m), 0.0);
  }
}

TEST(NonlinearPredictors, LinearizeAllocatesNothing) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  const PinnPredictor pinn_pred(model);
  const SrbRk4Predictor srb_pred(params_with(true));
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.0);
  const auto pts = random_points(d, 50.0, 51, 8);
  AffineModel m;
  test_support::AllocationCounter counter;
  for (const Point& p : pts) {
    pinn_pred.linearize(d, 1, 0.03, p.x, p.u, m);
    srb_pred.linearize(d, 1, 0.03, p.x, p.u, m);
  }
  EXPECT_EQ(counter.count(), 0);
}

// The MPC with the SRB-RK4 predictor on a trot horizon with a 50 kg payload the model
// knows: the QP is solved, the stance forces carry the weight, and after a second real-time
// iteration (linearized about the first solution) the predicted states are the nonlinear
// model's own rollout of the solution's forces up to the linearization error.
TEST(NonlinearPredictors, MpcWithSrbRk4SolvesATrotHorizonAndItsPredictionMatchesTheModel) {
  const double m_payload = 50.0;
  const auto srb = std::make_shared<const SrbRk4Predictor>(params_with(false));
  MpcSettings s;
  Mpc mpc(s, srb);
  fill_trot(mpc.data(), s.horizon, s.dt, 0.05);
  mpc.data().payload << m_payload, 0.0, 0.0, 0.0;
  const State x0 = mpc.data().x_ref[0];
  const Input u = weight_split(mpc.data(), 50.0 + m_payload);
  ASSERT_TRUE(usable(mpc.solve(x0, u)));
  ASSERT_TRUE(usable(mpc.solve(x0, u)));
  double fz = 0.0;
  for (int leg = 0; leg < kNumLegs; ++leg) fz += mpc.input(0)(3 * leg + 2);
  const double weight = (50.0 + m_payload) * kGravity;
  EXPECT_NEAR(fz, weight, 0.05 * weight);
  State x = x0;
  double worst_p = 0.0, worst_th = 0.0;
  for (int k = 0; k < s.horizon; ++k) {
    x = dynamics::rk4_step(srb->model(), x, mpc.input(k), mpc.data().r_c[k], mpc.data().payload, s.dt);
    worst_p = std::max(worst_p, (x - mpc.state(k + 1)).segment<3>(sx::p).norm());
    worst_th = std::max(worst_th, (x - mpc.state(k + 1)).segment<3>(sx::theta).norm());
  }
  std::printf("srb-rk4: sum f_z %.1f N (weight %.1f N), prediction vs nonlinear rollout %.2e m, %.2e rad\n", fz,
              weight, worst_p, worst_th);
  EXPECT_LT(worst_p, 1e-4);
  EXPECT_LT(worst_th, 1e-3);
}

// With the PINN predictor the QP is solved and the MPC's prediction follows the network's
// affine models exactly (the equality rows). Repeated real-time iterations do not settle
// here (the ReLU network's linearization changes with the point: docs/mpc.md).
TEST(NonlinearPredictors, MpcWithThePinnSolvesATrotHorizonOnItsAffineModels) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  MpcSettings s = tight(MpcSettings{});
  Mpc mpc(s, std::make_shared<const PinnPredictor>(model));
  fill_trot(mpc.data(), s.horizon, s.dt, 0.05);
  mpc.data().payload << 50.0, 0.0, 0.0, 0.0;
  const State x0 = mpc.data().x_ref[0];
  const Input u = weight_split(mpc.data(), 100.0);
  for (int it = 0; it < 2; ++it) {
    ASSERT_EQ(mpc.solve(x0, u), MpcStatus::solved);
    for (int k = 0; k < s.horizon; ++k) {
      const AffineModel& m = mpc.model(k);
      const State pred = m.A * mpc.state(k) + m.B * mpc.input(k) + m.c;
      EXPECT_LT((pred - mpc.state(k + 1)).cwiseAbs().maxCoeff(), 1e-6) << "iteration " << it << " step " << k;
    }
  }
}

// Real-time iterations at a fixed state with the PINN: without damping the first-step
// vertical force jumps between iterations (the ReLU network's linearization changes with the
// point); the proximal term step_weight (docs/mpc.md) calms them.
TEST(NonlinearPredictors, StepWeightSettlesThePinnsRealTimeIterations) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  const auto spread = [&](double beta) {
    MpcSettings s;
    s.step_weight = beta;
    Mpc mpc(s, std::make_shared<const PinnPredictor>(model));
    fill_trot(mpc.data(), s.horizon, s.dt, 0.05);
    mpc.data().payload << 50.0, 0.0, 0.0, 0.0;
    const State x0 = mpc.data().x_ref[0];
    const Input u = weight_split(mpc.data(), 100.0);
    double lo = 1e9, hi = -1e9;
    for (int it = 0; it < 12; ++it) {
      EXPECT_TRUE(usable(mpc.solve(x0, u)));
      double fz = 0.0;
      for (int leg = 0; leg < kNumLegs; ++leg) fz += mpc.input(0)(3 * leg + 2);
      if (it >= 2) {
        lo = std::min(lo, fz);
        hi = std::max(hi, fz);
      }
    }
    return hi - lo;
  };
  const double free = spread(0.0), damped = spread(1e-3);
  std::printf("PINN RTI, spread of the first-step sum f_z over iterations 3-12: beta 0: %.1f N, beta 1e-3: %.1f N\n",
              free, damped);
  EXPECT_LT(damped, 0.25 * free);
}
