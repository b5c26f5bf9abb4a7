// The MPC step (N = 10, dt = 0.03 s) with each predictor — the cmpc controller's convex SRB
// (range(1) = 0), the NMPC's SRB-RK4 (1) and PINN (2, the shipped default model): building the horizon data
// (reference knots, trot contact schedule, contact points), the predictor's linearization,
// the QP update and the warm-started solve. A synthetic closed loop at 100 Hz: the plant is
// the convex model itself stepped 10 ms with the first input, so every solve sees a new
// state, a moving reference and a sliding contact schedule, as in the controller (for the
// nonlinear predictors the plant is their own affine model about the current point).
// Each iteration is timed on its own (manual time); the counters give the median, p99 and
// max per step in ms (wall clock), the median and p99 of the thread's CPU time per step
// (which leaves out preemption by other processes on a shared machine), the medians of the QP's data update (equilibration and KKT
// factorization) and of its ADMM solve, and the mean QP iterations.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <time.h>

#include "common/rotation.hpp"
#include "mpc/convex_predictor.hpp"
#include "mpc/mpc.hpp"
#include "mpc/pinn_predictor.hpp"
#include "mpc/srb_rk4_predictor.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;

namespace {

constexpr double kYaw = 2.95, kHeight = 0.38, kSpeed = 0.2;

dynamics::SrbParams kirin_params() {
  dynamics::SrbParams p;
  p.mass = 50.0;
  p.inertia_B << 1.38578, 0.0, -0.0230542, 0.0, 3.42356, 0.0, -0.0230542, 0.0, 4.19951;
  p.com_B = Vec3(-0.00328, 0.0, -0.02089);
  return p;
}

// s, CPU time of this thread (excludes time the thread was preempted).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

bool trot_stance(int leg, double t) {
  const double c = t / 0.4 - std::floor(t / 0.4);
  return (leg == 0 || leg == 3) ? c < 0.5 : c >= 0.5;
}

// What the controller writes before a solve at time t with the base at x.
void build(HorizonData& d, int N, double dt, double t, const State& x) {
  const Vec3 heading(std::cos(kYaw), std::sin(kYaw), 0.0);
  const Mat3 Rz = rotation_from_rpy(Vec3(0.0, 0.0, kYaw));
  for (int k = 0; k <= N; ++k) {
    State& r = d.x_ref[k];
    r.setZero();
    r.segment<3>(sx::p) = kSpeed * (t + k * dt) * heading + Vec3(0.0, 0.0, kHeight);
    r.segment<3>(sx::theta) = Vec3(0.0, -0.05, kYaw);
    r.segment<3>(sx::v) = kSpeed * heading;
  }
  for (int k = 0; k < N; ++k) {
    const double tk = k == 0 ? t : t + (k + 0.5) * dt;
    const Vec3 base = x.segment<3>(sx::p) + kSpeed * (k + 0.5) * dt * heading;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      d.stance[k][leg] = trot_stance(leg, tk);
      // Footholds on a grid that advances with the reference (a stand-in for Raibert).
      const double s = kSpeed * 0.2 * std::floor((tk + 0.2) / 0.2);
      const Vec3 foot = s * heading + Rz * Vec3(leg < 2 ? 0.3 : -0.3, leg % 2 == 0 ? 0.23 : -0.23, 0.0);
      d.r_c[k].segment<3>(3 * leg) = foot - base;
    }
  }
}

void BM_MpcStep(benchmark::State& state) {
  const double payload = static_cast<double>(state.range(0));
  const MpcSettings s;
  std::shared_ptr<const Predictor> pred;
  switch (state.range(1)) {
    case 0: pred = std::make_shared<const ConvexSrbPredictor>(kirin_params()); break;
    case 1: pred = std::make_shared<const SrbRk4Predictor>(kirin_params()); break;
    default:
      pred = std::make_shared<const PinnPredictor>(std::make_shared<const pinn::PinnModel>(
          pinn::PinnModel::load(std::string(PINNPC_SOURCE_DIR) + "/models/pinn/kirin-default.h5")));
  }
  state.SetLabel(pred->name());
  Mpc mpc(s, pred);
  State x = State::Zero();
  x(sx::p + 2) = kHeight;
  x(sx::theta + 2) = kYaw;
  Input u = Input::Zero();
  for (int leg = 0; leg < kNumLegs; ++leg) u(3 * leg + 2) = (50.0 + payload) * kGravity / 4.0;
  HorizonData plant;
  double t = 0.0;
  std::vector<double> ms, cpu, upd, sol;
  ms.reserve(1 << 16);
  cpu.reserve(1 << 16);
  upd.reserve(1 << 16);
  sol.reserve(1 << 16);
  long iterations = 0, failures = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_s();
    build(mpc.data(), s.horizon, s.dt, t, x);
    mpc.data().payload = dynamics::Payload(payload, 0.0, 0.0, 0.0);
    const MpcStatus st = mpc.solve(x, u);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu.push_back(1e3 * (thread_cpu_s() - c0));
    state.SetIterationTime(sec);
    ms.push_back(1e3 * sec);
    iterations += mpc.qp_result().iterations;
    upd.push_back(mpc.qp_result().update_ms);
    sol.push_back(mpc.qp_result().solve_ms);
    if (usable(st)) u = mpc.input(0);
    else ++failures;
    // Plant: the model itself over the 10 ms until the next update.
    plant = mpc.data();
    AffineModel m;
    pred->linearize(plant, 0, 0.01, x, u, m);  // the 10 ms step of the plant
    x = m.A * x + m.B * u + m.c;
    t += 0.01;
  }
  const auto at = [](std::vector<double>& v, double q) {
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
  };
  state.counters["median_ms"] = at(ms, 0.5);
  state.counters["p99_ms"] = at(ms, 0.99);
  state.counters["max_ms"] = ms.back();
  state.counters["cpu_median_ms"] = at(cpu, 0.5);
  state.counters["cpu_p99_ms"] = at(cpu, 0.99);
  state.counters["qp_update_median_ms"] = at(upd, 0.5);
  state.counters["qp_solve_median_ms"] = at(sol, 0.5);
  state.counters["qp_iters"] = static_cast<double>(iterations) / static_cast<double>(ms.size());
  state.counters["failures"] = static_cast<double>(failures);
}

}  // namespace

BENCHMARK(BM_MpcStep)
    ->Args({0, 0})
    ->Args({100, 0})
    ->Args({50, 1})
    ->Args({50, 2})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(3.0);

BENCHMARK_MAIN();
