// QP solver benchmarks: the quadruped MPC QPs of shared/qp-problems/mpc (cold QUADMPC0, then
// QUADMPC1 warm after updating q, l, u, as a control loop does) and generated MPC-shaped QPs
// (single-rigid-body dynamics, friction pyramids, box bounds: banded KKT), cold and warm.
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <random>

#include "qp/qps_reader.hpp"
#include "qp/solver.hpp"

namespace pinnpc::qp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

const QpData* mpc_problem(int k) {
  static const std::vector<QpData> data = [] {
    std::vector<QpData> d;
    const fs::path dir = fs::path(PINNPC_SHARED_DIR) / "qp-problems" / "mpc";
    for (const char* f : {"QUADMPC0.QPS", "QUADMPC1.QPS"})
      if (fs::exists(dir / f)) d.push_back(to_qp_data(read_qps((dir / f).string())));
    return d;
  }();
  return k < static_cast<int>(data.size()) ? &data[k] : nullptr;
}

void report(benchmark::State& state, const Result& r, const Solver& s) {
  state.counters["iterations"] = r.iterations;
  state.counters["objective"] = r.objective;
  state.counters["setup_ms"] = r.setup_ms;
  state.counters["nnz_L"] = s.kkt_factor().nnz_L();
  state.counters["solved"] = r.status == Status::solved;
}

// Cold: a fresh setup (not timed) and one solve (timed), as OSQP's first solve.
void BM_QuadMpc0Cold(benchmark::State& state) {
  const QpData* d = mpc_problem(0);
  if (!d) {
    state.SkipWithError("shared/qp-problems/mpc missing");
    return;
  }
  Solver solver;
  for (auto _ : state) {
    solver.setup(d->P, d->q, d->A, d->l, d->u);
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(solver.solve());
    state.SetIterationTime(seconds(t0, Clock::now()));
  }
  report(state, solver.result(), solver);
}
BENCHMARK(BM_QuadMpc0Cold)->UseManualTime()->Unit(benchmark::kMillisecond)->MinTime(2.0);

// Setup alone (scaling, AMD ordering, symbolic + numeric factorization).
void BM_QuadMpc0Setup(benchmark::State& state) {
  const QpData* d = mpc_problem(0);
  if (!d) {
    state.SkipWithError("shared/qp-problems/mpc missing");
    return;
  }
  Solver solver;
  for (auto _ : state) solver.setup(d->P, d->q, d->A, d->l, d->u);
}
BENCHMARK(BM_QuadMpc0Setup)->Unit(benchmark::kMillisecond);

// Warm: after solving QUADMPC0, update q, l, u to QUADMPC1 and solve from the last iterates
// (and the adapted ρ). Each benchmark iteration restores that state by copying (not timed).
void BM_QuadMpc1Warm(benchmark::State& state) {
  const QpData* d0 = mpc_problem(0);
  const QpData* d1 = mpc_problem(1);
  if (!d0 || !d1) {
    state.SkipWithError("shared/qp-problems/mpc missing");
    return;
  }
  Solver base;
  base.setup(d0->P, d0->q, d0->A, d0->l, d0->u);
  base.solve();
  base.update_q(d1->q);
  base.update_bounds(d1->l, d1->u);
  Solver solver = base;
  for (auto _ : state) {
    solver = base;
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(solver.solve());
    state.SetIterationTime(seconds(t0, Clock::now()));
  }
  report(state, solver.result(), solver);
}
BENCHMARK(BM_QuadMpc1Warm)->UseManualTime()->Unit(benchmark::kMicrosecond)->MinTime(1.0);

// One KKT solve (two triangular solves and the diagonal) of QUADMPC0's factorization.
void BM_QuadMpc0KktSolve(benchmark::State& state) {
  const QpData* d = mpc_problem(0);
  if (!d) {
    state.SkipWithError("shared/qp-problems/mpc missing");
    return;
  }
  Solver solver;
  solver.setup(d->P, d->q, d->A, d->l, d->u);
  std::vector<double> b(solver.n() + solver.m(), 1.0);
  for (auto _ : state) {
    solver.kkt_factor().solve(b.data());
    benchmark::DoNotOptimize(b.data());
  }
  state.counters["nnz_L"] = solver.kkt_factor().nnz_L();
}
BENCHMARK(BM_QuadMpc0KktSolve)->Unit(benchmark::kMicrosecond);

// ---- generated MPC-shaped QPs -------------------------------------------------------------

struct MpcQp {
  SparseMatrix P, A;
  Eigen::VectorXd q, l, u;
  int first_dyn_row = 0;  // rows 0..11: x1 − A x0 − B u0 = A x0 terms (depend on x0)
  Eigen::MatrixXd Ad;
};

// Horizon N of the SRB convex MPC: variables [x1..xN (12 each), u0..uN−1 (12 each)],
// rows: dynamics (12N), friction pyramid + f_z bounds (20N), state box (12N), force box (12N).
MpcQp make_mpc_qp(int N, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int nx = 12, nu = 12, n = N * (nx + nu);
  const double dt = 0.03, mass = 100.0, mu = 0.6;
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Identity(nx, nx);
  Ad.block(0, 6, 3, 3) = dt * Eigen::Matrix3d::Identity();
  Ad.block(3, 9, 3, 3) = dt * Eigen::Matrix3d::Identity();
  const Eigen::Vector3d inertia_inv(1.0 / 2.0, 1.0 / 6.0, 1.0 / 6.5);
  std::vector<Eigen::Triplet<double, int>> a;
  std::vector<double> lo, up;
  auto xi = [&](int k, int i) { return k * nx + i; };            // x_{k+1}, k = 0..N−1
  auto ui = [&](int k, int i) { return N * nx + k * nu + i; };   // u_k
  int row = 0;
  for (int k = 0; k < N; ++k) {
    Eigen::MatrixXd Bd = Eigen::MatrixXd::Zero(nx, nu);
    for (int f = 0; f < 4; ++f) {
      const Eigen::Vector3d r(f < 2 ? 0.35 : -0.35, f % 2 ? -0.2 : 0.2, -0.38 + 0.02 * U(rng));
      Eigen::Matrix3d rx;
      rx << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
      Bd.block(6, 3 * f, 3, 3) = dt / mass * Eigen::Matrix3d::Identity();
      Bd.block(9, 3 * f, 3, 3) = dt * inertia_inv.asDiagonal() * rx;
    }
    for (int i = 0; i < nx; ++i) {
      a.emplace_back(row + i, xi(k, i), 1.0);
      if (k > 0)
        for (int j = 0; j < nx; ++j)
          if (Ad(i, j) != 0.0) a.emplace_back(row + i, xi(k - 1, j), -Ad(i, j));
      for (int j = 0; j < nu; ++j)
        if (Bd(i, j) != 0.0) a.emplace_back(row + i, ui(k, j), -Bd(i, j));
      const double g = i == 8 ? -9.81 * dt : 0.0;
      lo.push_back(g);
      up.push_back(g);
    }
    row += nx;
  }
  for (int k = 0; k < N; ++k)
    for (int f = 0; f < 4; ++f) {
      const bool stance = ((k / 4) % 2 == 0) == (f == 0 || f == 3);
      const int fx = ui(k, 3 * f), fy = fx + 1, fz = fx + 2;
      for (int s : {1, -1}) {
        a.emplace_back(row, fx, s);
        a.emplace_back(row, fz, -mu);
        lo.push_back(-1e30);
        up.push_back(0.0);
        ++row;
        a.emplace_back(row, fy, s);
        a.emplace_back(row, fz, -mu);
        lo.push_back(-1e30);
        up.push_back(0.0);
        ++row;
      }
      a.emplace_back(row, fz, 1.0);
      lo.push_back(stance ? 10.0 : 0.0);
      up.push_back(stance ? 2500.0 : 0.0);
      ++row;
    }
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < nx; ++i) {
      a.emplace_back(row++, xi(k, i), 1.0);
      lo.push_back(i == 2 ? 0.0 : -100.0);
      up.push_back(i == 2 ? 1.0 : 100.0);
    }
  for (int k = 0; k < N; ++k)
    for (int i = 0; i < nu; ++i) {
      a.emplace_back(row++, ui(k, i), 1.0);
      lo.push_back(i % 3 == 2 ? 0.0 : -1500.0);
      up.push_back(i % 3 == 2 ? 2500.0 : 1500.0);
    }
  MpcQp p;
  p.Ad = Ad;
  p.A.resize(row, n);
  p.A.setFromTriplets(a.begin(), a.end());
  p.A.makeCompressed();
  p.l = Eigen::Map<Eigen::VectorXd>(lo.data(), row);
  p.u = Eigen::Map<Eigen::VectorXd>(up.data(), row);
  const double wx[12] = {50, 50, 200, 100, 100, 50, 5, 5, 5, 1, 1, 1};
  std::vector<Eigen::Triplet<double, int>> pt;
  p.q = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd x_ref = Eigen::VectorXd::Zero(nx);
  x_ref << 0, 0, 0.38, 0, -0.05, 0, 0.2, 0, 0, 0, 0, 0;
  for (int k = 0; k < N; ++k) {
    for (int i = 0; i < nx; ++i) {
      pt.emplace_back(xi(k, i), xi(k, i), wx[i]);
      p.q[xi(k, i)] = -wx[i] * (x_ref[i] + (i == 0 ? 0.2 * dt * (k + 1) : 0.0));
    }
    for (int i = 0; i < nu; ++i) pt.emplace_back(ui(k, i), ui(k, i), 1e-5);
  }
  p.P.resize(n, n);
  p.P.setFromTriplets(pt.begin(), pt.end());
  p.P.makeCompressed();
  return p;
}

// Sets the initial-state terms: rows 0..11 are x1 − B u0 = A x0 + g.
void set_initial_state(MpcQp& p, const Eigen::VectorXd& x0) {
  const Eigen::VectorXd ax0 = p.Ad * x0;
  for (int i = 0; i < 12; ++i) {
    const double g = i == 8 ? -9.81 * 0.03 : 0.0;
    p.l[i] = p.u[i] = ax0[i] + g;
  }
}

Eigen::VectorXd initial_state(double t) {
  Eigen::VectorXd x0(12);
  x0 << 0.01 * t, 0.0, 0.37 + 0.01 * std::sin(t), 0.02 * std::sin(3 * t), -0.05, 0.0, 0.18, 0.01 * t, 0.0,
      0.05 * std::cos(t), 0.0, 0.0;
  return x0;
}

void BM_MpcShapedCold(benchmark::State& state) {
  MpcQp p = make_mpc_qp(static_cast<int>(state.range(0)), 1);
  set_initial_state(p, initial_state(0.0));
  Solver solver;
  for (auto _ : state) {
    solver.setup(p.P, p.q, p.A, p.l, p.u);
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(solver.solve());
    state.SetIterationTime(seconds(t0, Clock::now()));
  }
  state.counters["n"] = solver.n();
  state.counters["m"] = solver.m();
  report(state, solver.result(), solver);
}
BENCHMARK(BM_MpcShapedCold)->Arg(5)->Arg(10)->UseManualTime()->Unit(benchmark::kMillisecond);

// Warm: a control loop; each step moves the initial state a little, updates the bounds and
// solves from the previous solution.
void BM_MpcShapedWarm(benchmark::State& state) {
  MpcQp p = make_mpc_qp(static_cast<int>(state.range(0)), 1);
  set_initial_state(p, initial_state(0.0));
  Solver solver;
  solver.setup(p.P, p.q, p.A, p.l, p.u);
  solver.solve();
  double t = 0.0;
  long iters = 0, solves = 0, solved = 0;
  for (auto _ : state) {
    t += 0.01;
    set_initial_state(p, initial_state(t));
    const auto t0 = Clock::now();
    solver.update_bounds(p.l, p.u);
    const Result& r = solver.solve();
    state.SetIterationTime(seconds(t0, Clock::now()));
    iters += r.iterations;
    solved += r.status == Status::solved;
    ++solves;
  }
  state.counters["n"] = solver.n();
  state.counters["m"] = solver.m();
  state.counters["mean_iterations"] = static_cast<double>(iters) / std::max(1L, solves);
  state.counters["solved_fraction"] = static_cast<double>(solved) / std::max(1L, solves);
}
BENCHMARK(BM_MpcShapedWarm)->Arg(5)->Arg(10)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace pinnpc::qp

BENCHMARK_MAIN();
