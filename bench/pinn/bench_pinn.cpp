// Cost of the PINN kernel on the MPC's hot path (single thread) next to the SRB model it
// replaces: one forward evaluation, forward + ∂x/∂x₀ + ∂x/∂u, and an N = 10 horizon of
// each, for the paper network (4 × 96, ReLU) and the smooth activations; one RK4 step of the
// SRB model and one with its Jacobians, T = 0.03 s. Argument: hidden width.
#include <benchmark/benchmark.h>

#include <array>
#include <string>
#include <vector>

#include "dynamics/rk4.hpp"
#include "pinn/pinn_model.hpp"
#include "pinn_test_util.hpp"  // tests/pinn: seeded random models and points

using namespace pinnpc;
using namespace pinnpc::pinn;

namespace {

constexpr int kSamples = 64;  // distinct arguments cycled through

struct Args {
  std::array<State, kSamples> x;
  std::array<Input, kSamples> u;
  std::array<FootVecs, kSamples> r;
  dynamics::Payload w;
};

Args make_args() {
  test_util::Sampler s(7);
  Args a;
  for (int k = 0; k < kSamples; ++k) {
    a.x[k] = s.state();
    a.u[k] = s.forces(900.0, a.x[k](5));
    a.r[k] = s.feet(a.x[k](5));
  }
  a.w << 50.0, 0.3, -0.5, 0.0;
  return a;
}

Activation act_of(int i) { return i == 0 ? Activation::relu : i == 1 ? Activation::tanh : Activation::silu; }

void BM_pinn_forward(benchmark::State& st) {
  const PinnModel m(test_util::random_model(4, static_cast<int>(st.range(0)), act_of(st.range(1)), 1));
  PinnWorkspace ws(m);
  const Args a = make_args();
  int k = 0;
  for (auto _ : st) {
    State x = m.predict(ws, a.x[k], a.u[k], a.r[k], 0.03, a.w);
    benchmark::DoNotOptimize(x);
    k = (k + 1) % kSamples;
  }
}

void BM_pinn_forward_jacobians(benchmark::State& st) {
  const PinnModel m(test_util::random_model(4, static_cast<int>(st.range(0)), act_of(st.range(1)), 1));
  PinnWorkspace ws(m);
  const Args a = make_args();
  PinnJacobians J;
  int k = 0;
  for (auto _ : st) {
    State x = m.predict_jacobians(ws, a.x[k], a.u[k], a.r[k], 0.03, a.w, J);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

// The model options, 4 × 96 ReLU: range(0) = 0 contact inputs, 1 residual (composite
// payload), 2 both; with the Jacobians.
void BM_pinn_options_jacobians(benchmark::State& st) {
  const bool contact = st.range(0) != 1, residual = st.range(0) != 0;
  const PinnModel m(test_util::random_model(4, 96, Activation::relu, 1,
                                            residual ? ModelForm::residual : ModelForm::direct, contact,
                                            dynamics::PayloadModel::composite));
  PinnWorkspace ws(m);
  const Args a = make_args();
  StepContext c;
  c.stance = {true, false, false, true};
  c.r_p_B = Vec3(0.05, 0.0, 0.1);
  PinnJacobians J;
  int k = 0;
  for (auto _ : st) {
    State x = m.predict_jacobians(ws, a.x[k], a.u[k], a.r[k], 0.03, a.w, J, c);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

// The MPC's linearization: roll out N = 10 steps of 0.03 s with the one-step Jacobians.
void BM_pinn_horizon10_jacobians(benchmark::State& st) {
  const PinnModel m(test_util::random_model(4, 96, Activation::relu, 1));
  PinnWorkspace ws(m);
  const Args a = make_args();
  std::vector<Input> u(a.u.begin(), a.u.begin() + 10);
  std::vector<FootVecs> r(10, a.r[0]);
  std::vector<State> x(10);
  std::vector<PinnJacobians> J(10);
  int k = 0;
  for (auto _ : st) {
    m.rollout(ws, a.x[k], u, r, 0.03, a.w, x, J);
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) % kSamples;
  }
}

// The MPC's default linearization of a residual model: the horizon of N = 10 points in one
// batch (the network's value, the rigid body's Jacobians), shipped default model, in the
// arithmetic range(0) (0: float64, 1: float32).
void BM_pinn_horizon10_body_batch(benchmark::State& st) {
  const PinnModel m = PinnModel::load(std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-default.h5");
  const Precision precision = st.range(0) == 1 ? Precision::float32 : Precision::float64;
  PinnWorkspace ws(m);
  const Args a = make_args();
  constexpr int N = 10;
  std::vector<State> x0(N), x(N);
  std::vector<Input> u(N);
  std::vector<FootVecs> r(N);
  std::vector<StepContext> c(N);
  std::vector<PinnJacobians> J(N);
  int k = 0;
  for (auto _ : st) {
    for (int i = 0; i < N; ++i) {
      x0[i] = a.x[(k + i) % kSamples];
      u[i] = a.u[(k + i) % kSamples];
      r[i] = a.r[(k + i) % kSamples];
    }
    m.predict_body_jacobians_batch(ws, x0, u, r, 0.03, a.w, c, x, J, precision);
    benchmark::DoNotOptimize(x.data());
    benchmark::DoNotOptimize(J.data());
    k = (k + 1) % kSamples;
  }
  st.SetLabel(precision == Precision::float32 ? "float32" : "float64");
}

void BM_srb_rk4_step(benchmark::State& st) {
  const dynamics::SrbModel model(test_util::kirin_like_srb());
  const Args a = make_args();
  int k = 0;
  for (auto _ : st) {
    State x = dynamics::rk4_step(model, a.x[k], a.u[k], a.r[k], a.w, 0.03);
    benchmark::DoNotOptimize(x);
    k = (k + 1) % kSamples;
  }
}

void BM_srb_rk4_step_jacobians(benchmark::State& st) {
  const dynamics::SrbModel model(test_util::kirin_like_srb());
  const Args a = make_args();
  dynamics::SrbJacobians J;
  int k = 0;
  for (auto _ : st) {
    State x = dynamics::rk4_step_jacobians(model, a.x[k], a.u[k], a.r[k], a.w, 0.03, J);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

}  // namespace

// Arguments: hidden width, activation (0 relu, 1 tanh, 2 silu).
BENCHMARK(BM_pinn_forward)->Args({96, 0})->Args({96, 1})->Args({96, 2})->Args({64, 0})->Args({128, 0});
BENCHMARK(BM_pinn_forward_jacobians)->Args({96, 0})->Args({96, 1})->Args({96, 2})->Args({64, 0})->Args({128, 0});
BENCHMARK(BM_pinn_options_jacobians)->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_pinn_horizon10_jacobians);
BENCHMARK(BM_pinn_horizon10_body_batch)->Arg(0)->Arg(1);
BENCHMARK(BM_srb_rk4_step);
BENCHMARK(BM_srb_rk4_step_jacobians);

BENCHMARK_MAIN();
