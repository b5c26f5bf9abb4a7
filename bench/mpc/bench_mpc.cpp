// The MPC step (N = 10, dt = 0.03 s) with each predictor — the cmpc controller's convex SRB
// (range(1) = 0), the NMPC's SRB-RK4 (1) and PINN (2: the shipped default model with the rigid
// body's Jacobians, its default; 3: with the network's; 4: the paper's PINN; 5: 2 with the float32
// network): building the horizon data
// (reference knots, trot contact schedule, contact points), the predictor's linearization,
// the QP update and the warm-started solve. A synthetic closed loop at 100 Hz: the plant is
// the convex model itself stepped 10 ms with the first input, so every solve sees a new
// state, a moving reference and a sliding contact schedule, as in the controller (for the
// nonlinear predictors the plant is their own affine model about the current point).
// Each iteration is timed on its own (manual time); the counters give the median, p99 and
// max per step in ms (wall clock), the median and p99 of the thread's CPU time per step
// (which leaves out preemption by other processes on a shared machine), the split of the step
// (Mpc::step_times(): medians of the predictor's linearization, of writing the QP data, of the
// QP's data update — equilibration and KKT factorization — and of its ADMM solve), the mean
// QP iterations and the mean KKT factorizations per step (data update + ρ updates).
// range(2): MpcSettings::effort_steps, the steps with the motors' effort rows (Kirin-like legs
// and limits, inactive: synthetic_loop.hpp) — all (kMaxHorizon, the default), the first only,
// none (the problem before the rows).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include <time.h>

#include "mpc/online_residual.hpp"
#include "synthetic_loop.hpp"

using namespace pinnpc;
using namespace pinnpc::mpc;
using namespace pinnpc::bench;

namespace {

// s, CPU time of this thread (excludes time the thread was preempted).
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_MpcStep(benchmark::State& state) {
  const double payload = static_cast<double>(state.range(0));
  MpcSettings s;
  s.effort_steps = static_cast<int>(state.range(2));
  SyntheticLoop loop(s, make_predictor(static_cast<int>(state.range(1))), payload);
  const Mpc& mpc = loop.mpc();
  state.SetLabel(loop.predictor().name());
  std::vector<double> ms, cpu, upd, sol, lin, bld;
  ms.reserve(1 << 16);
  cpu.reserve(1 << 16);
  upd.reserve(1 << 16);
  sol.reserve(1 << 16);
  lin.reserve(1 << 16);
  bld.reserve(1 << 16);
  long iterations = 0, failures = 0, factorizations = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = thread_cpu_s();
    const MpcStatus st = loop.solve();
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu.push_back(1e3 * (thread_cpu_s() - c0));
    state.SetIterationTime(sec);
    ms.push_back(1e3 * sec);
    iterations += mpc.qp_result().iterations;
    const MpcStepTimes& tm = mpc.step_times();
    upd.push_back(tm.qp_update_ms);
    sol.push_back(tm.qp_solve_ms);
    lin.push_back(tm.linearize_ms);
    bld.push_back(tm.build_ms);
    factorizations += tm.factorizations;
    if (!usable(st)) ++failures;
    loop.advance();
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
  state.counters["linearize_median_ms"] = at(lin, 0.5);
  state.counters["build_median_ms"] = at(bld, 0.5);
  state.counters["qp_iters"] = static_cast<double>(iterations) / static_cast<double>(ms.size());
  state.counters["factorizations"] = static_cast<double>(factorizations) / static_cast<double>(ms.size());
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["kkt_dim"] = mpc.qp_solver().kkt_factor().size();
  state.counters["kkt_nnz_L"] = mpc.qp_solver().kkt_factor().nnz_L();
}

// The online adaptation's part of an MPC update (opi-pinnpc `adaptation: rls`,
// mpc/online_residual.hpp): one RLS update and the residuals of the N = 10 horizon steps, with
// range(0) features. (The prediction it compares with is one more linearization of the step's
// model: BM_MpcStep's linearize_median_ms / N.)
void BM_OnlineResidualStep(benchmark::State& state) {
  OnlineResidualSettings s;
  s.features = static_cast<int>(state.range(0));
  OnlineResidual r(s);
  ResidualInput in;
  in.weight_N = 1000.0;
  State xm = State::Zero(), xp = State::Zero();
  long k = 0;
  for (auto _ : state) {
    const double t = 0.01 * static_cast<double>(k++);
    in.x(sx::v) = 0.2 + 0.01 * std::sin(7.0 * t);
    in.x(sx::w) = 0.1 * std::sin(15.7 * t);
    in.stance = {k % 40 < 20, k % 40 >= 20, k % 40 >= 20, k % 40 < 20};
    xm(9) = 0.001 * std::sin(15.7 * t);
    const Vec6 applied = r.residual(in);
    r.update(in, applied, xm, xp, 0.01);
    Vec6 sum = Vec6::Zero();
    for (int step = 0; step < 10; ++step) sum += r.residual(in);
    benchmark::DoNotOptimize(sum);
  }
}

}  // namespace

BENCHMARK(BM_OnlineResidualStep)->Arg(0)->Arg(48)->Arg(128)->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_MpcStep)
    ->Args({0, 0, kMaxHorizon})
    ->Args({100, 0, kMaxHorizon})
    ->Args({50, 1, kMaxHorizon})
    ->Args({50, 2, kMaxHorizon})
    ->Args({50, 3, kMaxHorizon})
    ->Args({50, 4, kMaxHorizon})
    ->Args({50, 5, kMaxHorizon})
    ->Args({100, 0, 1})
    ->Args({50, 2, 1})
    ->Args({100, 0, 0})
    ->Args({50, 2, 0})
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(3.0);

BENCHMARK_MAIN();
