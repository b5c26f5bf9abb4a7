// Cost of the SRB model on the MPC's hot path: f, f with Jacobians, one RK4 step, one RK4
// step with its Jacobians, and a whole N = 10 horizon of the latter (T = 0.03 s).
#include <benchmark/benchmark.h>

#include <array>
#include <random>

#include "common/rotation.hpp"
#include "dynamics/rk4.hpp"

using namespace pinnpc;
using namespace pinnpc::dynamics;

namespace {

constexpr int kSamples = 64;  // distinct arguments cycled through, so no call sees a repeat

struct Args {
  std::array<State, kSamples> x;
  std::array<Input, kSamples> u;
  std::array<FootVecs, kSamples> r;
  Payload w;
};

SrbModel make_model(bool gyro) {
  SrbParams p;
  p.mass = 50.0;
  p.inertia_B << 1.1, 0.02, -0.03,
                 0.02, 2.4, 0.01,
                 -0.03, 0.01, 2.9;
  p.com_B = Vec3(0.01, 0.0, -0.03);
  p.gyroscopic = gyro;
  return SrbModel(p);
}

Args make_args() {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Args a;
  for (int k = 0; k < kSamples; ++k) {
    for (int i = 0; i < 12; ++i) a.x[k](i) = 0.5 * U(rng);
    for (int i = 0; i < 4; ++i) {
      a.u[k].segment<3>(3 * i) = Vec3(30.0 * U(rng), 30.0 * U(rng), 180.0 + 40.0 * U(rng));
      a.r[k].segment<3>(3 * i) = Vec3(i < 2 ? 0.35 : -0.35, i % 2 ? -0.2 : 0.2, -0.38);
    }
  }
  a.w << 50.0, 0.3, -0.5, 0.0;
  return a;
}

void BM_f(benchmark::State& st) {
  const SrbModel model = make_model(st.range(0) != 0);
  const Args a = make_args();
  int k = 0;
  for (auto _ : st) {
    State xdot = model.f(a.x[k], a.u[k], a.r[k], a.w);
    benchmark::DoNotOptimize(xdot);
    k = (k + 1) % kSamples;
  }
}

void BM_f_jacobians(benchmark::State& st) {
  const SrbModel model = make_model(st.range(0) != 0);
  const Args a = make_args();
  SrbJacobians J;
  int k = 0;
  for (auto _ : st) {
    State xdot = model.f_jacobians(a.x[k], a.u[k], a.r[k], a.w, J);
    benchmark::DoNotOptimize(xdot);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

void BM_rk4_step(benchmark::State& st) {
  const SrbModel model = make_model(st.range(0) != 0);
  const Args a = make_args();
  int k = 0;
  for (auto _ : st) {
    State x = rk4_step(model, a.x[k], a.u[k], a.r[k], a.w, 0.03);
    benchmark::DoNotOptimize(x);
    k = (k + 1) % kSamples;
  }
}

void BM_rk4_step_jacobians(benchmark::State& st) {
  const SrbModel model = make_model(st.range(0) != 0);
  const Args a = make_args();
  SrbJacobians J;
  int k = 0;
  for (auto _ : st) {
    State x = rk4_step_jacobians(model, a.x[k], a.u[k], a.r[k], a.w, 0.03, J);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

// The linearization the MPC needs per iteration: roll out N = 10 steps with Jacobians.
void BM_horizon10_rk4_jacobians(benchmark::State& st) {
  const SrbModel model = make_model(st.range(0) != 0);
  const Args a = make_args();
  std::array<SrbJacobians, 10> J;
  int k = 0;
  for (auto _ : st) {
    State x = a.x[k];
    for (int i = 0; i < 10; ++i) x = rk4_step_jacobians(model, x, a.u[(k + i) % kSamples], a.r[k], a.w, 0.03, J[i]);
    benchmark::DoNotOptimize(x);
    benchmark::DoNotOptimize(J);
    k = (k + 1) % kSamples;
  }
}

}  // namespace

// Argument: 0 = without, 1 = with the gyroscopic term.
BENCHMARK(BM_f)->Arg(0)->Arg(1);
BENCHMARK(BM_f_jacobians)->Arg(0)->Arg(1);
BENCHMARK(BM_rk4_step)->Arg(0)->Arg(1);
BENCHMARK(BM_rk4_step_jacobians)->Arg(0)->Arg(1);
BENCHMARK(BM_horizon10_rk4_jacobians)->Arg(1);

BENCHMARK_MAIN();
