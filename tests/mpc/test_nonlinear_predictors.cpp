// The NMPC's nonlinear predictors (SRB-RK4, PINN): their affine models are exact at the
// linearization point, first-order accurate around it (SRB-RK4), zero outside their declared
// structure, allocation-free; and the MPC solves a trot horizon with each, its prediction
// agreeing with the nonlinear model rolled out under the solution's forces.
#include <gtest/gtest.h>

#include <random>

#include "common/error.hpp"
#include "dynamics/rk4.hpp"
#include "dynamics/srb_params.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"
#include "mpc_test_util.hpp"
#include "../pinn/pinn_test_util.hpp"
#include "support/alloc_counter.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::mpc::test_util;

namespace {

const std::string kModel = std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-paper.h5";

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

// The model options: a residual model with the composite payload and contact inputs (random
// weights). Its affine model is exact at the point with the step's context — the planned
// stance of step k and r̂_p recovered from ω̂ — and zero outside the (same) structure.
TEST(PinnPredictor, ResidualContactModelIsExactAtThePointWithTheStepsContext) {
  pinn::ModelFile f = pinn::test_util::random_model(4, 64, pinn::Activation::relu, 3, pinn::ModelForm::residual, true,
                                                    dynamics::PayloadModel::composite);
  f.srb = kirin_params();
  f.payload_offset_z = 0.1;
  auto model = std::make_shared<const pinn::PinnModel>(f);
  const PinnPredictor pred(model);
  pinn::PinnWorkspace ws(*model);
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.05);
  // ω̂ as the controller forms it: p̂ of a 60 kg payload at r̂_p at the attitude of the first knot.
  const Vec3 r_p(0.04, -0.03, 0.1);
  const dynamics::SrbModel srb(f.srb);
  d.payload = srb.payload_params(d.x_ref[0].segment<3>(sx::theta), 60.0, r_p - f.srb.com_B);
  d.payload_estimate = {60.0, Vec3(r_p.x(), r_p.y(), 0.0)};  // the height is the model's
  const pinn::StepContext c = pred.context(d, 3);
  EXPECT_LT((c.r_p_B - r_p).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(c.stance, d.stance[3]);
  const ModelStructure st = pred.structure();
  for (const Point& p : random_points(d, 110.0, 42, 10)) {
    AffineModel m;
    pred.linearize(d, 3, 0.03, p.x, p.u, m);
    const State exact = model->predict(ws, p.x, p.u, d.r_c[3], 0.03, d.payload, c);
    EXPECT_LT((m.A * p.x + m.B * p.u + m.c - exact).cwiseAbs().maxCoeff(), 1e-11);
    EXPECT_EQ(outside_structure(st, m), 0.0);
    // The stance flags are inputs: another step's schedule gives another model.
    HorizonData d2 = d;
    d2.stance[3] = {!d.stance[3][0], !d.stance[3][1], !d.stance[3][2], !d.stance[3][3]};
    AffineModel m2;
    pred.linearize(d2, 3, 0.03, p.x, p.u, m2);
    EXPECT_GT((m2.c - m.c).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Below 1 kg the offset is undefined: r̂_p = 0.
  d.payload << 0.5, 0.0, 0.0, 0.0;
  d.payload_estimate.mass_kg = 0.5;
  EXPECT_EQ(pred.context(d, 0).r_p_B, Vec3::Zero());

  // Allocation-free like the paper's model (the composite body is cached per payload).
  AffineModel m;
  pred.linearize(d, 1, 0.03, d.x_ref[1], weight_split(d, 110.0), m);
  const auto pts = random_points(d, 110.0, 43, 5);
  test_support::AllocationCounter counter;
  for (const Point& p : pts) pred.linearize(d, 1, 0.03, p.x, p.u, m);
  EXPECT_EQ(counter.count(), 0);
}

// The rigid body's Jacobians (JacobianSource::rigid_body): A_k and B_k are those of the RK4 step
// of the composite body of (m̂_p, r̂_p), the affine model is exact at the point with the step's
// context, zero outside the SRB-RK4 structure; the horizon (the network batched over its steps)
// is the step-by-step linearization to rounding, allocation-free; a direct-form model is refused.
TEST(PinnPredictor, RigidBodyJacobiansAreTheCompositeBodysAndTheHorizonIsTheSteps) {
  pinn::ModelFile f = pinn::test_util::random_model(4, 96, pinn::Activation::relu, 5, pinn::ModelForm::residual, true,
                                                    dynamics::PayloadModel::composite);
  f.srb = kirin_params();
  f.payload_offset_z = 0.1;
  auto model = std::make_shared<const pinn::PinnModel>(f);
  const PinnPredictor pred(model, JacobianSource::rigid_body);
  pinn::PinnWorkspace ws(*model);
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.05);
  const double m_p = 60.0;
  const Vec3 r_p(0.04, -0.03, 0.1);
  d.payload = dynamics::SrbModel(f.srb).payload_params(d.x_ref[0].segment<3>(sx::theta), m_p, r_p - f.srb.com_B);
  d.payload_estimate = {m_p, r_p};
  const SrbRk4Predictor body(dynamics::composite_srb_params(f.srb, m_p, r_p, m_p * f.payload.inertia_per_kg));
  HorizonData d_body = d;
  d_body.payload.setZero();  // the composite body carries the payload
  const ModelStructure st = srb_rk4_structure();
  const auto pts = random_points(d, 110.0, 44, 10);
  std::vector<State> xs;
  std::vector<Input> us;
  for (int k = 0; k < 10; ++k) {
    const Point& p = pts[k];
    xs.push_back(p.x);
    us.push_back(p.u);
    AffineModel m, mb;
    pred.linearize(d, k, 0.03, p.x, p.u, m);
    body.linearize(d_body, k, 0.03, p.x, p.u, mb);
    const State exact = model->predict(ws, p.x, p.u, d.r_c[k], 0.03, d.payload, pred.context(d, k));
    EXPECT_LT((m.A * p.x + m.B * p.u + m.c - exact).cwiseAbs().maxCoeff(), 1e-11) << k;
    EXPECT_LT((m.A - mb.A).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LT((m.B - mb.B).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_EQ(outside_structure(st, m), 0.0);
  }
  std::vector<AffineModel> horizon(10);
  {
    test_support::AllocationCounter counter;
    pred.linearize_horizon(d, 0.03, xs, us, horizon);
    EXPECT_EQ(counter.count(), 0);
  }
  for (int k = 0; k < 10; ++k) {
    AffineModel m;
    pred.linearize(d, k, 0.03, xs[k], us[k], m);
    EXPECT_EQ(horizon[k].A, m.A) << k;
    EXPECT_EQ(horizon[k].B, m.B) << k;
    EXPECT_LT((horizon[k].c - m.c).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
  const auto direct = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  EXPECT_THROW(PinnPredictor(direct, JacobianSource::rigid_body), InputError);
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

// What the NMPC needs of its model: the response to the forces. At a trot state of the
// 100 kg robot + payload, the shipped PINN's ∂v_z/∂F_z (mean over the stance feet) is within
// a factor 2 of the rigid body's (composite SRB-RK4 with the same payload) and its ∂(v, ω)/∂u
// rows within 50 % (relative Frobenius error); a network trained on the closed-loop data
// without force-jittered physics is off by 13× and 99 % (docs/opi-pinnpc.md).
TEST(PinnPredictor, ShippedModelRespondsToTheForcesAsTheRigidBody) {
  auto model = std::make_shared<const pinn::PinnModel>(pinn::PinnModel::load(kModel));
  const PinnPredictor pinn_pred(model);
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.05);
  const dynamics::SrbParams robot = kirin_params();
  const Vec3 r_p(0.05, 0.0, 0.0);
  d.payload = dynamics::SrbModel(robot).payload_params(Vec3(0.0, -0.05, kYaw), 50.0, r_p - robot.com_B);
  const State x = d.x_ref[0];
  const Input u = weight_split(d, 100.0);
  const SrbRk4Predictor body(
      dynamics::composite_srb_params(robot, 50.0, r_p, 50.0 * dynamics::box_inertia_per_kg(Vec3(0.4, 0.3, 0.2))));
  HorizonData d_body = d;
  d_body.payload.setZero();  // the composite body carries the payload
  AffineModel mp, mb;
  pinn_pred.linearize(d, 0, 0.03, x, u, mp);
  body.linearize(d_body, 0, 0.03, x, u, mb);
  double g_pinn = 0.0, g_body = 0.0, num_v = 0.0, den_v = 0.0, num_w = 0.0, den_w = 0.0;
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!d.stance[0][leg]) continue;
    ++n;
    g_pinn += mp.B(sx::v + 2, 3 * leg + 2);
    g_body += mb.B(sx::v + 2, 3 * leg + 2);
    for (int c = 3 * leg; c < 3 * leg + 3; ++c)
      for (int r = 0; r < 3; ++r) {
        num_v += std::pow(mp.B(sx::v + r, c) - mb.B(sx::v + r, c), 2);
        den_v += std::pow(mb.B(sx::v + r, c), 2);
        num_w += std::pow(mp.B(sx::w + r, c) - mb.B(sx::w + r, c), 2);
        den_w += std::pow(mb.B(sx::w + r, c), 2);
      }
  }
  ASSERT_EQ(n, 2);
  const double ratio = g_pinn / g_body, err_v = std::sqrt(num_v / den_v), err_w = std::sqrt(num_w / den_w);
  std::printf("shipped PINN: dvz/dFz %.3e (rigid body %.3e, ratio %.2f); relative error of the v rows %.3f, w rows %.3f\n",
              g_pinn / n, g_body / n, ratio, err_v, err_w);
  EXPECT_GT(ratio, 0.5);
  EXPECT_LT(ratio, 2.0);
  EXPECT_LT(err_v, 0.5);
  EXPECT_LT(err_w, 0.5);
}

// The payload as part of the body (HorizonData::payload_body, composite): the rigid-body
// predictors' affine models are those of predictors built on the composite body itself with no
// payload terms (exactly: the same arithmetic), `payload` is ignored, a zero mass is the robot,
// and it allocates nothing.
TEST(NonlinearPredictors, ACompositePayloadBodyIsThePredictorOfTheCompositeBody) {
  const dynamics::SrbParams robot = params_with(true);
  HorizonData d;
  fill_trot(d, 10, 0.03, 0.0);
  d.payload = dynamics::Payload(70.0, 1.5, -0.8, 0.2);  // ignored with a composite body
  d.payload_body.composite = true;
  d.payload_body.mass_kg = 70.0;
  d.payload_body.com_B = Vec3(0.04, -0.03, 0.12);
  d.payload_body.inertia_B = 70.0 * dynamics::box_inertia_per_kg(Vec3(0.4, 0.3, 0.2));
  const dynamics::SrbParams body =
      dynamics::composite_srb_params(robot, 70.0, d.payload_body.com_B, d.payload_body.inertia_B);
  HorizonData plain = d;
  plain.payload.setZero();
  plain.payload_body = HorizonData::PayloadBody{};
  const SrbRk4Predictor srb(robot), srb_body(body);
  const ConvexSrbPredictor convex(robot), convex_body(body);
  const auto pts = random_points(d, 120.0, 77, 6);
  for (const Point& p : pts) {
    AffineModel a, b;
    srb.linearize(d, 2, 0.03, p.x, p.u, a);
    srb_body.linearize(plain, 2, 0.03, p.x, p.u, b);
    EXPECT_EQ((a.A - b.A).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((a.B - b.B).cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ((a.c - b.c).cwiseAbs().maxCoeff(), 0.0);
    convex.linearize(d, 2, 0.03, p.x, p.u, a);
    convex_body.linearize(plain, 2, 0.03, p.x, p.u, b);
    EXPECT_LE((a.B - b.B).cwiseAbs().maxCoeff(), 1e-12 * b.B.cwiseAbs().maxCoeff());
    EXPECT_LE((a.c - b.c).cwiseAbs().maxCoeff(), 1e-12 * b.c.cwiseAbs().maxCoeff());
  }
  // The composite body differs from the paper's terms (the payload's inertia and the CoM shift).
  AffineModel a, b;
  HorizonData paper = d;
  paper.payload_body = HorizonData::PayloadBody{};
  srb.linearize(d, 2, 0.03, pts[0].x, pts[0].u, a);
  srb.linearize(paper, 2, 0.03, pts[0].x, pts[0].u, b);
  EXPECT_GT((a.B - b.B).cwiseAbs().maxCoeff(), 1e-6);
  // A zero mass: the robot with no payload terms.
  HorizonData empty = d;
  empty.payload_body.mass_kg = 0.0;
  srb.linearize(empty, 2, 0.03, pts[0].x, pts[0].u, a);
  srb.linearize(plain, 2, 0.03, pts[0].x, pts[0].u, b);  // plain: the robot, payload zero
  EXPECT_EQ((a.c - b.c).cwiseAbs().maxCoeff(), 0.0);
  test_support::AllocationCounter counter;
  for (const Point& p : pts) {
    srb.linearize(d, 1, 0.03, p.x, p.u, a);
    convex.linearize(d, 1, 0.03, p.x, p.u, a);
  }
  EXPECT_EQ(counter.count(), 0);
}
