// The libtorch side of the PINN: the SRB dynamics re-implemented in torch against the C++
// model, the heading-frame physics, the forward-mode time derivative of the network, the
// equivalence of the torch network and the Eigen kernel, and training itself on synthetic
// SRB data (loss reached, best weights kept, reproducibility, settings errors).
#include <gtest/gtest.h>

#include <numbers>

#include "dynamics/rk4.hpp"
#include "pinn/evaluation.hpp"
#include "pinn/pinn_model.hpp"
#include "pinn/torch_pinn.hpp"
#include "pinn/trainer.hpp"
#include "pinn_test_util.hpp"

using namespace pinnpc;
using namespace pinnpc::pinn;
namespace ti = pinnpc::pinn::torch_impl;
using test_util::Sampler;

namespace {

const auto kF64 = torch::TensorOptions().dtype(torch::kDouble);

template <int N>
torch::Tensor row(const Eigen::Matrix<double, N, 1>& v) {
  return torch::from_blob(const_cast<double*>(v.data()), {1, N}, kF64).clone();
}
Vec12 vec12(const torch::Tensor& t, std::int64_t i) {
  const auto c = t.to(torch::kDouble).contiguous();
  Vec12 v;
  for (int j = 0; j < 12; ++j) v(j) = c[i][j].item<double>();
  return v;
}

struct Batch {
  torch::Tensor x0, u, r, T, w;
  std::vector<State> x0s;
  std::vector<Input> us;
  std::vector<FootVecs> rs;
  std::vector<dynamics::Payload> ws;
  std::vector<double> Ts;
};

Batch random_batch(int n, unsigned seed, bool wide_angles) {
  Sampler s(seed);
  Batch b;
  std::vector<torch::Tensor> x0, u, r, w;
  for (int k = 0; k < n; ++k) {
    State x = s.state();
    if (wide_angles) x.segment<2>(sx::theta) = Eigen::Vector2d(s.uniform(-0.7, 0.7), s.uniform(-0.7, 0.7));
    const Input uk = s.forces(s.uniform(400.0, 1500.0), x(5));
    const FootVecs rk = s.feet(x(5));
    dynamics::Payload wk;
    wk << s.uniform(0.0, 100.0), s.vec3(-3.0, 3.0);
    b.x0s.push_back(x);
    b.us.push_back(uk);
    b.rs.push_back(rk);
    b.ws.push_back(wk);
    b.Ts.push_back(s.uniform(0.001, 0.03));
    x0.push_back(row<12>(x));
    u.push_back(row<12>(uk));
    r.push_back(row<12>(rk));
    w.push_back(row<4>(wk));
  }
  b.x0 = torch::cat(x0);
  b.u = torch::cat(u);
  b.r = torch::cat(r);
  b.w = torch::cat(w);
  b.T = torch::tensor(b.Ts, kF64);
  return b;
}

Normalization unit_norm(bool contact = false) {
  Normalization n;
  n.input_mean.assign(contact ? kMaxFeatures : kNumFeatures, 0.0);
  n.input_std.assign(contact ? kMaxFeatures : kNumFeatures, 1.0);
  n.input_std[feat::t] = 0.01;
  n.input_std[feat::m_p] = 30.0;
  for (int i = feat::F; i < feat::F + 12; ++i) n.input_std[i] = 200.0;
  n.output_mean.assign(kNumOutputs, 0.1);
  n.output_std.assign(kNumOutputs, 0.5);
  n.data_scale.assign(kNumOutputs, 0.01);
  return n;
}

TEST(TorchSrb, MatchesTheCppModelTo1e9) {
  for (bool com : {false, true})
    for (bool gyro : {false, true}) {
      const auto prm = test_util::kirin_like_srb(com, gyro);
      const dynamics::SrbModel model(prm);
      const Batch b = random_batch(64, 21, true);
      const auto f = ti::srb_f(prm, b.x0, b.u, b.r, b.w);
      for (int k = 0; k < 64; ++k) {
        const State ref = model.f(b.x0s[k], b.us[k], b.rs[k], b.ws[k]);
        const double err = ((vec12(f, k) - ref).array().abs() / (1.0 + ref.array().abs())).maxCoeff();
        EXPECT_LT(err, 1e-9) << "com " << com << " gyro " << gyro << " k " << k;
      }
    }
}

// The physics residual is evaluated in the heading frame of x₀: it must be the world
// dynamics at x(t) = x₀ + Q(ψ₀) Δ_H, turned into that frame.
TEST(TorchSrb, HeadingFrameDynamicsAreTheTurnedWorldDynamics) {
  const auto prm = test_util::kirin_like_srb(true, true);
  const dynamics::SrbModel model(prm);
  const Batch b = random_batch(32, 22, false);
  Sampler s(23);
  std::vector<torch::Tensor> deltas;
  for (int k = 0; k < 32; ++k) {
    Vec12 d;
    for (int j = 0; j < 12; ++j) d(j) = s.uniform(-0.05, 0.05);
    deltas.push_back(row<12>(d));
  }
  const auto delta = torch::cat(deltas);
  const auto phi = ti::features(b.x0, b.u, b.r, b.T, b.w);
  const auto fH = ti::heading_f(prm, phi, delta);
  const auto x = ti::compose_state(b.x0, delta);
  for (int k = 0; k < 32; ++k) {
    const State f = model.f(vec12(x, k), b.us[k], b.rs[k], b.ws[k]);
    const Mat3 RzT = rotation_from_rpy(Vec3(0, 0, b.x0s[k](5))).transpose();
    State expect = f;
    for (int blk : {sx::p, sx::v, sx::w}) expect.segment<3>(blk) = RzT * f.segment<3>(blk);
    EXPECT_LT((vec12(fH, k) - expect).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expect.cwiseAbs().maxCoeff())) << k;
  }
}

// The composite payload model: the heading-frame physics with per-row composite bodies must
// be the C++ SrbModel of composite_srb_params (no p term), turned into the heading frame.
TEST(TorchSrb, CompositePayloadPhysicsMatchesTheCppCompositeBody) {
  for (bool gyro : {false, true}) {
    const auto prm = test_util::kirin_like_srb(true, gyro);
    dynamics::PayloadPhysics payload;
    payload.model = dynamics::PayloadModel::composite;
    payload.inertia_per_kg = dynamics::box_inertia_per_kg(Vec3(0.4, 0.3, 0.2));
    const Batch b = random_batch(32, 25, false);
    Sampler s(26);
    std::vector<torch::Tensor> deltas, rps;
    std::vector<Vec3> rp;
    for (int k = 0; k < 32; ++k) {
      Vec12 d;
      for (int j = 0; j < 12; ++j) d(j) = s.uniform(-0.05, 0.05);
      deltas.push_back(row<12>(d));
      rp.push_back(s.vec3(-0.08, 0.08));
      rps.push_back(row<3>(rp.back()));
    }
    const auto delta = torch::cat(deltas);
    const auto phi = ti::features(b.x0, b.u, b.r, b.T, b.w);
    const auto fH = ti::heading_f(prm, phi, delta, payload, torch::cat(rps));
    const auto x = ti::compose_state(b.x0, delta);
    for (int k = 0; k < 32; ++k) {
      const double m_p = b.ws[k](0);
      const dynamics::SrbModel body(dynamics::composite_srb_params(prm, m_p, rp[k], m_p * payload.inertia_per_kg));
      const State f = body.f(vec12(x, k), b.us[k], b.rs[k], dynamics::Payload::Zero());
      const Mat3 RzT = rotation_from_rpy(Vec3(0, 0, b.x0s[k](5))).transpose();
      State expect = f;
      for (int blk : {sx::p, sx::v, sx::w}) expect.segment<3>(blk) = RzT * f.segment<3>(blk);
      EXPECT_LT((vec12(fH, k) - expect).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expect.cwiseAbs().maxCoeff()))
          << "gyro " << gyro << " k " << k;
    }
  }
}

TEST(TorchSrb, HeadingDeltasInvertComposeAndWrapAngles) {
  const Batch b = random_batch(16, 24, false);
  const auto d = torch::randn({16, 12}, kF64) * 0.1;
  EXPECT_LT((ti::heading_deltas(b.x0, ti::compose_state(b.x0, d)) - d).abs().max().item<double>(), 1e-12);
  State x0 = State::Zero(), xT = State::Zero();
  x0(5) = 3.1;
  xT(5) = -3.1;  // crossed +π going forward by 2π − 6.2
  const auto dd = ti::heading_deltas(row<12>(x0), row<12>(xT));
  EXPECT_NEAR(dd[0][5].item<double>(), 2.0 * std::numbers::pi - 6.2, 1e-12);
}

class TorchNetActivations : public ::testing::TestWithParam<Activation> {};

// rate_and_dt propagates ∂/∂t through the layers: compare with central differences in t and
// with reverse-mode autograd of one output.
TEST_P(TorchNetActivations, TimeDerivativeMatchesFiniteDifferencesAndAutograd) {
  torch::manual_seed(3);
  ti::PinnNet net(3, 32, GetParam(), unit_norm(), torch::kDouble);
  const Batch b = random_batch(16, 25, false);
  auto phi = ti::features(b.x0, b.u, b.r, b.T, b.w);
  const auto [r, dr] = net->rate_and_dt(phi);
  EXPECT_LT((r - net->rate(phi)).abs().max().item<double>(), 1e-14);
  const double h = 1e-7;
  auto shifted = [&](double dt) {
    auto p = phi.clone();
    p.index_put_({torch::indexing::Slice(), feat::t}, phi.select(1, feat::t) + dt);
    return net->rate(p);
  };
  const auto fd = (shifted(h) - shifted(-h)) / (2 * h);
  EXPECT_LT(((fd - dr).abs() / (1.0 + dr.abs())).max().item<double>(), 1e-6);
  EXPECT_GT(dr.abs().max().item<double>(), 1e-2);  // not trivially zero

  auto p = phi.clone().requires_grad_(true);
  const auto out = net->rate(p).select(1, 4).sum();
  const auto g = torch::autograd::grad({out}, {p})[0].select(1, feat::t);
  EXPECT_LT((g - dr.select(1, 4)).abs().max().item<double>(), 1e-12);

  const auto [delta, ddelta] = net->delta_and_dt(phi);
  const auto t = phi.select(1, feat::t).unsqueeze(1);
  EXPECT_LT((delta - t * r).abs().max().item<double>(), 1e-15);
  EXPECT_LT((ddelta - (r + t * dr)).abs().max().item<double>(), 1e-12);
}

// The Eigen kernel evaluates the libtorch network: exactly (to rounding) for a float64
// network, and to 1e-5 relative for the float32 network the trainer produces.
TEST_P(TorchNetActivations, EigenKernelAgreesWithTheTorchNetwork) {
  for (auto dtype : {torch::kDouble, torch::kFloat32}) {
    torch::manual_seed(4);
    ti::PinnNet net(4, 96, GetParam(), unit_norm(), dtype);
    ModelFile mf = test_util::random_model(4, 96, GetParam(), 1);
    mf.norm = unit_norm();
    mf.layers = net->export_layers();
    const PinnModel kernel(mf);
    PinnWorkspace ws(kernel);
    const Batch b = random_batch(200, 26, false);
    torch::NoGradGuard ng;
    const auto phi = ti::features(b.x0, b.u, b.r, b.T, b.w).to(dtype);
    const auto delta = phi.select(1, feat::t).unsqueeze(1) * net->rate(phi);
    const auto x = ti::compose_state(b.x0, delta.to(torch::kDouble));
    double worst_x = 0.0, worst_delta = 0.0;
    for (int k = 0; k < 200; ++k) {
      const State xk = kernel.predict(ws, b.x0s[k], b.us[k], b.rs[k], b.Ts[k], b.ws[k]);
      const State xt = vec12(x, k);
      worst_x = std::max(worst_x, ((xk - xt).array().abs() / xt.array().abs().max(1.0)).maxCoeff());
      const State dk = xk - b.x0s[k], dt = xt - b.x0s[k];
      worst_delta = std::max(worst_delta, (dk - dt).cwiseAbs().maxCoeff() / dt.cwiseAbs().maxCoeff());
    }
    const double bound = dtype == torch::kDouble ? 1e-12 : 1e-5;
    EXPECT_LT(worst_x, bound) << "dtype " << dtype;
    EXPECT_LT(worst_delta, bound) << "dtype " << dtype;
  }
}

// The residual form's SRB term in torch is one RK4 step of the C++ model (dynamics/rk4.hpp) in
// the heading frame of x₀: paper and composite payload, to 1e-9 (float64).
TEST(TorchSrb, ResidualSrbTermIsTheCppRk4StepInTheHeadingFrame) {
  const auto prm = test_util::kirin_like_srb(true, false);
  dynamics::PayloadPhysics composite;
  composite.model = dynamics::PayloadModel::composite;
  composite.inertia_per_kg = dynamics::box_inertia_per_kg(Vec3(0.4, 0.3, 0.2));
  const Batch b = random_batch(32, 27, false);
  Sampler s(28);
  std::vector<Vec3> r_p;
  std::vector<torch::Tensor> rp;
  for (int k = 0; k < 32; ++k) {
    r_p.push_back(Vec3(s.uniform(-0.05, 0.05), s.uniform(-0.05, 0.05), s.uniform(0.0, 0.15)));
    rp.push_back(row<3>(r_p.back()));
  }
  const auto r_p_t = torch::cat(rp);
  const auto phi = ti::features(b.x0, b.u, b.r, b.T, b.w);
  for (bool comp : {false, true}) {
    const ti::BodyRows body = comp ? ti::composite_rows(prm, composite, b.w.select(1, 0).unsqueeze(1), r_p_t) : ti::BodyRows{};
    const auto x = ti::compose_state(b.x0, ti::srb_rk4_delta(prm, phi, b.T, body));
    for (int k = 0; k < 32; ++k) {
      const double m = b.ws[k](0);
      const dynamics::SrbModel model(comp ? dynamics::composite_srb_params(prm, m, r_p[k], m * composite.inertia_per_kg) : prm);
      const State ref =
          dynamics::rk4_step(model, b.x0s[k], b.us[k], b.rs[k], comp ? dynamics::Payload::Zero() : b.ws[k], b.Ts[k]);
      const double err = ((vec12(x, k) - ref).array().abs() / (1.0 + ref.array().abs())).maxCoeff();
      EXPECT_LT(err, 1e-9) << "composite " << comp << " k " << k;
    }
  }
}

// The Eigen kernel evaluates the libtorch network of the model options: contact inputs (41
// features) and the residual form (SRB step + network) with the paper's and the composite
// payload, exactly for a float64 network and to 1e-5 relative for float32.
TEST(TorchNet, EigenKernelAgreesWithTheTorchNetworkForTheModelOptions) {
  const auto prm = test_util::kirin_like_srb(true, false);
  for (const auto& [form, contact, comp] : {std::tuple{ModelForm::direct, true, false},
                                            std::tuple{ModelForm::residual, false, false},
                                            std::tuple{ModelForm::residual, true, true}}) {
    for (auto dtype : {torch::kDouble, torch::kFloat32}) {
      torch::manual_seed(5);
      const int n_in = contact ? kMaxFeatures : kNumFeatures;
      ti::PinnNet net(4, 96, Activation::silu, unit_norm(contact), dtype, n_in);
      ModelFile mf = test_util::random_model(4, 96, Activation::silu, 1, form, contact,
                                             comp ? dynamics::PayloadModel::composite : dynamics::PayloadModel::paper);
      mf.srb = prm;
      mf.norm = unit_norm(contact);
      mf.layers = net->export_layers();
      const PinnModel kernel(mf);
      PinnWorkspace ws(kernel);
      const Batch b = random_batch(100, 29, false);
      Sampler s(30);
      std::vector<StepContext> ctx(100);
      std::vector<torch::Tensor> st, rp;
      for (auto& c : ctx) {
        for (int i = 0; i < kNumLegs; ++i) c.stance[i] = s.uniform(0.0, 1.0) < 0.5;
        c.r_p_B = Vec3(s.uniform(-0.05, 0.05), s.uniform(-0.05, 0.05), 0.1);
        Eigen::Vector4d f;
        for (int i = 0; i < kNumLegs; ++i) f(i) = c.stance[i] ? 1.0 : 0.0;
        st.push_back(row<4>(f));
        rp.push_back(row<3>(c.r_p_B));
      }
      torch::NoGradGuard ng;
      const auto phi64 = ti::features(b.x0, b.u, b.r, b.T, b.w, contact ? torch::cat(st) : torch::Tensor());
      const auto phi = phi64.to(dtype);
      auto delta = (phi.select(1, feat::t).unsqueeze(1) * net->rate(phi)).to(torch::kDouble);
      if (form == ModelForm::residual) {
        const ti::BodyRows body =
            comp ? ti::composite_rows(prm, mf.payload, b.w.select(1, 0).unsqueeze(1).clamp_min(0.0), torch::cat(rp))
                 : ti::BodyRows{};
        delta = delta + ti::srb_rk4_delta(prm, phi64, b.T, body);
      }
      const auto x = ti::compose_state(b.x0, delta);
      double worst = 0.0;
      for (int k = 0; k < 100; ++k) {
        const State xk = kernel.predict(ws, b.x0s[k], b.us[k], b.rs[k], b.Ts[k], b.ws[k], ctx[k]);
        const State dk = xk - b.x0s[k], dt = vec12(x, k) - b.x0s[k];
        worst = std::max(worst, (dk - dt).cwiseAbs().maxCoeff() / dt.cwiseAbs().maxCoeff());
      }
      EXPECT_LT(worst, dtype == torch::kDouble ? 1e-12 : 1e-5)
          << model_form_name(form) << " contact " << contact << " dtype " << dtype;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(All, TorchNetActivations, ::testing::Values(Activation::relu, Activation::tanh, Activation::silu),
                         [](const auto& info) { return std::string(activation_name(info.param)); });

TrainerSettings small_settings() {
  TrainerSettings s;
  s.hidden_layers = 2;
  s.hidden_width = 64;
  s.activation = Activation::silu;
  s.adam_epochs = 100;
  s.adam_lr = 5e-3;
  s.adam_lr_final = 5e-4;
  s.batch_size = 200;
  s.collocation_fraction = 0.5;
  s.lbfgs_iterations = 20;
  s.lbfgs_round = 10;
  s.threads = 1;
  return s;
}

// Mean over pairs and components of the squared error of x(T) in the heading frame of x₀,
// each component divided by its data_scale: the normalized data loss, from the kernel.
double normalized_data_loss(const PinnModel& m, const TrainingPairs& p) {
  PinnWorkspace ws(m);
  double sum = 0.0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const State x0 = Eigen::Map<const State>(&p.x0[12 * k]);
    const State x = m.predict(ws, x0, Eigen::Map<const Input>(&p.u[12 * k]), Eigen::Map<const FootVecs>(&p.r_c[12 * k]),
                              p.T[k], Eigen::Map<const dynamics::Payload>(&p.w[4 * k]));
    State e = x - Eigen::Map<const State>(&p.xT[12 * k]);
    const Mat3 RzT = rotation_from_rpy(Vec3(0, 0, x0(5))).transpose();
    for (int blk : {sx::p, sx::v, sx::w}) e.segment<3>(blk) = (RzT * e.segment<3>(blk)).eval();
    for (int i = 0; i < 12; ++i) sum += std::pow(e(i) / m.file().norm.data_scale[i], 2);
  }
  return sum / (12.0 * p.size());
}

TEST(Trainer, LearnsSrbDynamicsAndKeepsTheBestWeights) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const TrainingPairs train = test_util::synthetic_pairs(model, 2000, 31, 0.03);
  const TrainingPairs val = test_util::synthetic_pairs(model, 400, 32, 0.03);
  int calls = 0;
  const ModelFile m = train_pinn(train, val, prm, small_settings(), "synthetic", [&](const HistoryRow&) { ++calls; });
  EXPECT_GT(calls, 0);

  const auto& h = m.training.history;
  const std::size_t cols = m.training.history_columns.size();
  ASSERT_EQ(cols, 12u);
  const std::size_t rows = h.size() / cols;
  EXPECT_GE(rows, 101u);  // 100 Adam epochs + at least one L-BFGS round
  double best = 1e300;
  std::size_t best_row = 0;
  for (std::size_t r = 0; r < rows; ++r)
    if (h[r * cols + 8] < best) best = h[r * cols + 8], best_row = r;
  EXPECT_EQ(m.training.best_epoch, static_cast<std::int64_t>(best_row));
  EXPECT_EQ(m.training.losses.val_total, best);
  EXPECT_GT(m.training.iterations_lbfgs, 0);
  // Learned: the validation loss fell by more than 20× from the first epoch, to a data loss
  // of 2e-2 (RMS error 14 % of the labels' spread; measured 9e-3 on 2000 pairs).
  EXPECT_LT(best, h[8] / 20.0);
  EXPECT_LT(m.training.losses.val_data, 2e-2);
  EXPECT_LT(m.training.losses.val_physics, 3e-2);

  // The Eigen kernel reproduces the reported validation data loss (float32 training vs
  // double kernel: 1e-4 relative).
  const PinnModel kernel(m);
  const double loss = normalized_data_loss(kernel, val);
  EXPECT_NEAR(loss, m.training.losses.val_data, 1e-4 * m.training.losses.val_data);

  // The model file round trip keeps what the kernel needs.
  const std::string path = test_util::tmp_path("trained.h5");
  write_model_file(path, m);
  EXPECT_EQ(normalized_data_loss(PinnModel::load(path), val), loss);
  std::filesystem::remove(path);
}

TEST(Trainer, SameSeedGivesTheSameWeights) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const TrainingPairs train = test_util::synthetic_pairs(model, 500, 33, 0.03);
  const TrainingPairs val = test_util::synthetic_pairs(model, 100, 34, 0.03);
  TrainerSettings s = small_settings();
  s.adam_epochs = 5;
  s.lbfgs_iterations = 10;
  s.collocation_jitter = 0.5;
  const ModelFile a = train_pinn(train, val, prm, s, "synthetic");
  const ModelFile b = train_pinn(train, val, prm, s, "synthetic");
  for (std::size_t l = 0; l < a.layers.size(); ++l) {
    EXPECT_EQ(a.layers[l].W, b.layers[l].W) << l;
    EXPECT_EQ(a.layers[l].b, b.layers[l].b) << l;
  }
  EXPECT_EQ(a.training.history.size(), b.training.history.size());
  EXPECT_EQ(a.training.losses.val_total, b.training.losses.val_total);
  s.seed = 2;
  const ModelFile c = train_pinn(train, val, prm, s, "synthetic");
  EXPECT_NE(a.layers[0].W, c.layers[0].W);
}

// With few labelled pairs the physics loss is what generalizes, provided its collocation
// points cover the input domain beyond the labelled inputs (collocation_jitter): trained on
// 64 pairs, the PINN's held-out loss is well below the data-only network's (measured 0.12
// vs 0.57).
TEST(Trainer, PhysicsLossHelpsWithScarceData) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const TrainingPairs train = test_util::synthetic_pairs(model, 64, 41, 0.03);
  const TrainingPairs val = test_util::synthetic_pairs(model, 400, 42, 0.03);
  TrainerSettings s = small_settings();
  s.adam_epochs = 250;
  s.batch_size = 64;
  s.collocation_fraction = 1.0;
  s.collocation_jitter = 1.0;
  s.lbfgs_iterations = 0;
  const ModelFile pinn = train_pinn(train, val, prm, s, "synthetic");
  s.physics_weight = 0.0;
  const ModelFile data_only = train_pinn(train, val, prm, s, "synthetic");
  const double e_pinn = normalized_data_loss(PinnModel(pinn), val);
  const double e_data = normalized_data_loss(PinnModel(data_only), val);
  EXPECT_LT(e_pinn, 0.4 * e_data) << "pinn " << e_pinn << " data-only " << e_data;
}

// Closed-loop data — the forces a function of the state, as under a controller — says nothing
// about how the motion responds to the forces: a network fitted to it gets ∂x(T)/∂u wrong.
// Physics points with the forces moved off the recorded ones (collocation_jitter_forces)
// teach the response. Measured by the relative error of the v and ω rows of ∂x(T)/∂u
// against the SRB model's RK4 Jacobian at held-out closed-loop points. Measured: 0.145 with
// jitter 1σ against 0.708 for the data-only network (0.49 with 0.3σ: the physics points must
// cover the forces' range).
TEST(Trainer, ForceJitteredPhysicsTeachesTheResponseToTheForces) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const auto closed_loop = [&](std::size_t n, unsigned seed) {
    Sampler s(seed);
    TrainingPairs p;
    const double T = 0.03, m_p = 30.0;
    for (std::size_t k = 0; k < n; ++k) {
      const State x0 = s.state();
      const double yaw = x0(sx::theta + 2);
      const dynamics::Payload w = model.payload_params(x0.segment<3>(sx::theta), m_p, Vec3(0.03, 0.0, 0.1));
      const FootVecs r = s.feet(yaw);
      // A "controller": weight support plus feedback on the velocity and the attitude.
      Input u = Input::Zero();
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const double side = (leg % 2 == 0) ? 1.0 : -1.0, front = leg < 2 ? 1.0 : -1.0;
        u.segment<3>(3 * leg) = Vec3(-60.0 * x0(sx::v), -60.0 * x0(sx::v + 1),
                                     (prm.mass + m_p) * prm.gravity / 4.0 - 300.0 * x0(sx::v + 2) -
                                         400.0 * side * x0(sx::theta) + 400.0 * front * x0(sx::theta + 1) -
                                         80.0 * side * x0(sx::w) + 80.0 * front * x0(sx::w + 1));
      }
      const State xT = dynamics::rk4_step(model, x0, u, r, w, T);
      auto put = [](std::vector<double>& v, const auto& a) { v.insert(v.end(), a.data(), a.data() + a.size()); };
      put(p.x0, x0);
      put(p.u, u);
      put(p.r_c, r);
      p.T.push_back(T);
      put(p.w, w);
      put(p.w_true, w);
      put(p.xT, xT);
      p.instance.push_back(static_cast<std::int64_t>(k));
      p.k0.push_back(0);
    }
    return p;
  };
  const TrainingPairs train = closed_loop(800, 61), val = closed_loop(200, 62), test = closed_loop(50, 63);
  TrainerSettings s = small_settings();
  s.adam_epochs = 300;
  s.lbfgs_iterations = 0;
  s.collocation_fraction = 1.0;
  s.collocation_jitter_forces = 1.0;  // the data follow the SRB exactly: physics points over the force range
  const PinnModel pinn(train_pinn(train, val, prm, s, "synthetic closed loop"));
  s.physics_weight = 0.0;
  const PinnModel data_only(train_pinn(train, val, prm, s, "synthetic closed loop"));
  const auto force_response_error = [&](const PinnModel& net) {
    PinnWorkspace ws(net);
    double num = 0.0, den = 0.0;
    for (std::size_t k = 0; k < test.size(); ++k) {
      const State x0 = Eigen::Map<const State>(&test.x0[12 * k]);
      const Input u = Eigen::Map<const Input>(&test.u[12 * k]);
      const FootVecs r = Eigen::Map<const FootVecs>(&test.r_c[12 * k]);
      const dynamics::Payload w = Eigen::Map<const dynamics::Payload>(&test.w[4 * k]);
      PinnJacobians J;
      net.predict_jacobians(ws, x0, u, r, 0.03, w, J);
      dynamics::SrbJacobians Jt;
      dynamics::rk4_step_jacobians(model, x0, u, r, w, 0.03, Jt);
      num += (J.B.bottomRows<6>() - Jt.B.bottomRows<6>()).squaredNorm();
      den += Jt.B.bottomRows<6>().squaredNorm();
    }
    return std::sqrt(num / den);
  };
  const double e_pinn = force_response_error(pinn), e_data = force_response_error(data_only);
  std::printf("relative error of d(v, w)(T)/du on closed-loop data: pinn (force-jittered physics) %.3f, data-only %.3f\n",
              e_pinn, e_data);
  EXPECT_LT(e_pinn, 0.5 * e_data);
  EXPECT_LT(e_pinn, 0.5);
}

// Pairs of the SRB dataset of the test utilities (windows of 3 samples at stride 3: chains of
// consecutive pairs), split into instances [0, n_train) and the rest.
std::pair<TrainingPairs, TrainingPairs> srb_chain_pairs(const dynamics::SrbModel& model, int instances, int n_train) {
  const std::string path = test_util::tmp_path("chains.h5");
  test_util::write_srb_dataset(path, model, instances, 71);
  const DatasetReader reader(path);
  PairSettings ps;
  ps.window_samples = {3};
  ps.stride = 3;
  std::vector<std::int64_t> tr, va;
  for (int i = 0; i < instances; ++i) (i < n_train ? tr : va).push_back(i);
  auto out = std::make_pair(read_pairs(reader, tr, ps), read_pairs(reader, va, ps));
  std::filesystem::remove(path);
  return out;
}

// selection.criterion keeps the weights of the history row with the lowest criterion; the
// metrics are computed every selection.every rows (NaN in between) and are what
// PairSelectionMetrics gives for the kept weights.
TEST(Trainer, SelectionKeepsTheWeightsWithTheLowestCriterion) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const auto [train, val] = srb_chain_pairs(model, 6, 4);
  for (SelectionCriterion c : {SelectionCriterion::rollout, SelectionCriterion::force_response,
                               SelectionCriterion::combined, SelectionCriterion::val_total}) {
    TrainerSettings s = small_settings();
    s.adam_epochs = 24;
    s.lbfgs_iterations = 0;
    s.selection = c;
    s.selection_every = c == SelectionCriterion::val_total ? 4 : 1;
    s.selection_rollout_steps = 5;
    const ModelFile m = train_pinn(train, val, prm, s, "synthetic chains");
    const auto& h = m.training.history;
    const std::size_t cols = m.training.history_columns.size();
    ASSERT_EQ(m.training.history_columns[10], "val_rollout");
    ASSERT_EQ(m.training.history_columns[11], "val_force");
    double best = 1e300;
    std::int64_t best_row = -1;
    for (std::size_t r = 0; r < h.size() / cols; ++r) {
      const double roll = h[r * cols + 10], force = h[r * cols + 11];
      const bool evaluated = (r + 1) % s.selection_every == 0;
      EXPECT_EQ(std::isfinite(roll) && std::isfinite(force), evaluated) << "row " << r;
      double score = h[r * cols + 8];
      if (c == SelectionCriterion::rollout) score = roll;
      if (c == SelectionCriterion::force_response) score = force;
      if (c == SelectionCriterion::combined) score = roll + force;
      if (std::isfinite(score) && score < best) best = score, best_row = static_cast<std::int64_t>(r);
    }
    EXPECT_EQ(m.training.best_epoch, best_row) << to_string(c);
    if (c != SelectionCriterion::val_total) {
      const PairSelectionMetrics metrics(val, m, m.norm.data_scale, 5, s.selection_rollout_starts,
                                         s.selection_force_points);
      EXPECT_GT(metrics.chains(), 50u);
      const SelectionMetrics e = metrics.evaluate(PinnModel(m));
      EXPECT_NEAR(c == SelectionCriterion::rollout ? e.rollout_ratio
                  : c == SelectionCriterion::force_response ? e.force.mean()
                                                            : e.rollout_ratio + e.force.mean(),
                  best, 1e-9 * best)
          << to_string(c);
    }
  }
}

// The residual form starts from the physics: on data that follow the SRB model (the
// identified payload 1.5 kg off the truth) its network only has to learn the small rest, and
// after a few epochs its validation data loss is far below the direct form's (measured after
// 20 epochs: 1.05e-3 against 1.91).
TEST(Trainer, ResidualFormLearnsWhatTheSrbStepLeaves) {
  const auto prm = test_util::kirin_like_srb();
  const dynamics::SrbModel model(prm);
  const auto [train, val] = srb_chain_pairs(model, 6, 4);
  TrainerSettings s = small_settings();
  s.adam_epochs = 20;
  s.lbfgs_iterations = 0;
  const ModelFile direct = train_pinn(train, val, prm, s, "synthetic");
  s.form = ModelForm::residual;
  const ModelFile residual = train_pinn(train, val, prm, s, "synthetic");
  std::printf("val data loss after 20 epochs: direct %.3e, residual %.3e\n", direct.training.losses.val_data,
              residual.training.losses.val_data);
  EXPECT_LT(residual.training.losses.val_data, 0.1 * direct.training.losses.val_data);
  // The kernel reproduces the residual model's validation data loss (as for the direct form).
  EXPECT_NEAR(normalized_data_loss(PinnModel(residual), val), residual.training.losses.val_data,
              1e-4 * residual.training.losses.val_data);

  // Without force inputs the first layer's force columns stay zero through Adam and L-BFGS,
  // and the model's ∂x/∂u is the SRB step's exactly.
  s.force_inputs = false;
  s.lbfgs_iterations = 10;
  const ModelFile noforce = train_pinn(train, val, prm, s, "synthetic");
  EXPECT_FALSE(noforce.force_inputs);
  const DenseLayer& L0 = noforce.layers.front();
  double force_cols = 0.0, other_cols = 0.0;
  for (int r = 0; r < L0.rows; ++r)
    for (int c = 0; c < L0.cols; ++c)
      (c >= feat::F && c < feat::F + 12 ? force_cols : other_cols) += std::abs(L0.W[r * L0.cols + c]);
  EXPECT_EQ(force_cols, 0.0);
  EXPECT_GT(other_cols, 1.0);
  const PinnModel kernel(noforce);
  PinnWorkspace ws(kernel);
  for (std::size_t k = 0; k < 5; ++k) {
    const State x0 = Eigen::Map<const State>(&val.x0[12 * k]);
    const Input u = Eigen::Map<const Input>(&val.u[12 * k]);
    const FootVecs r = Eigen::Map<const FootVecs>(&val.r_c[12 * k]);
    const dynamics::Payload w = Eigen::Map<const dynamics::Payload>(&val.w[4 * k]);
    PinnJacobians J;
    kernel.predict_jacobians(ws, x0, u, r, val.T[k], w, J);
    dynamics::SrbJacobians Js;
    dynamics::rk4_step_jacobians(model, x0, u, r, w, val.T[k], Js);
    EXPECT_EQ(J.B, Js.B) << k;
  }
}

TEST(Trainer, SettingsErrorsNameTheFileAndKey) {
  auto error_of = [](const std::string& yaml) {
    try {
      const ConfigNode root = ConfigNode::from_string(yaml, "cfg.yaml");
      read_trainer_settings(root);
      root.finish();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error_of("network: {hidden_width: 0}"), "cfg.yaml: network.hidden_width: expected an integer in [1, 4096], got 0");
  EXPECT_EQ(error_of("network: {activation: gelu}"), "cfg.yaml: network.activation: expected relu, tanh or silu, got 'gelu'");
  EXPECT_EQ(error_of("adam: {lr: fast}"), "cfg.yaml: adam.lr: expected a number, got 'fast'");
  EXPECT_EQ(error_of("adam: {epochs: 10, learning_rate: 0.1}"), "cfg.yaml: adam.learning_rate: unknown key");
  EXPECT_EQ(error_of("loss: {collocation_fraction: 1.5}"),
            "cfg.yaml: loss.collocation_fraction: expected a number in (0, 1], got 1.5");
  EXPECT_EQ(error_of("threads: 8"), "cfg.yaml: threads: expected 1 or 2 (the machine is shared), got 8");
  EXPECT_EQ(error_of("loss: {collocation_jitter_forces: -1}"),
            "cfg.yaml: loss.collocation_jitter_forces: expected a number >= 0, got -1");
  EXPECT_EQ(error_of("seed: 3\nsed: 4"), "cfg.yaml: sed: unknown key");
  EXPECT_EQ(error_of("network: {form: hybrid}"), "cfg.yaml: network.form: expected direct or residual, got 'hybrid'");
  EXPECT_EQ(error_of("network: {inputs: {phase: true}}"), "cfg.yaml: network.inputs.phase: unknown key");
  EXPECT_EQ(error_of("network: {inputs: {forces: false}}"),
            "cfg.yaml: network.inputs.forces: expected true with the direct form (the network is then the whole force "
            "response), got false");
  EXPECT_EQ(error_of("selection: {criterion: best}"),
            "cfg.yaml: selection.criterion: expected val_total, rollout, force_response or combined, got 'best'");
  EXPECT_EQ(error_of("selection: {every: 0}"), "cfg.yaml: selection.every: expected an integer >= 1, got 0");
  EXPECT_EQ(error_of("selection: {force_weight: -1}"), "cfg.yaml: selection.force_weight: expected a number >= 0, got -1");
  EXPECT_EQ(error_of("selection: {rollout_steps: 0}"),
            "cfg.yaml: selection.rollout_steps: expected an integer in [1, 1000], got 0");
  EXPECT_EQ(error_of("network: {hidden_layers: 2}\nadam: {epochs: 7}"), "");

  const ConfigNode root = ConfigNode::from_string(
      "network: {hidden_layers: 3, activation: silu, form: residual, inputs: {contact: true}}\nadam: {lr: 0.002}\n"
      "selection: {criterion: combined, every: 3, force_weight: 0.5}",
      "c");
  const TrainerSettings s = read_trainer_settings(root);
  EXPECT_EQ(s.form, ModelForm::residual);
  EXPECT_TRUE(s.contact_inputs);
  EXPECT_EQ(s.selection, SelectionCriterion::combined);
  EXPECT_EQ(s.selection_every, 3);
  EXPECT_EQ(s.selection_force_weight, 0.5);
  EXPECT_EQ(s.selection_rollout_steps, 10);
  EXPECT_EQ(s.hidden_layers, 3);
  EXPECT_EQ(s.activation, Activation::silu);
  EXPECT_EQ(s.adam_lr, 0.002);
  EXPECT_EQ(s.adam_lr_final, 0.002);  // defaults to lr: a constant rate
  EXPECT_EQ(s.hidden_width, 96);
  // The stored YAML reads back to the same settings.
  const TrainerSettings back = read_trainer_settings(ConfigNode::from_string(to_yaml(s), "stored"));
  EXPECT_EQ(to_yaml(back), to_yaml(s));
}

}  // namespace
