// Every QPS file of shared/qp-problems/maros-meszaros is read and solved (polished, eps 1e-6)
// to the objective of the OPT column of its 00README.QP within 1e-4 relative; and the two
// quadruped MPC QPs reach OSQP's objectives at the default settings, the second warm.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "qp/qps_reader.hpp"
#include "qp/solver.hpp"

namespace pinnpc::qp {
namespace {

namespace fs = std::filesystem;
const fs::path kShared = PINNPC_SHARED_DIR;

TEST(QpMarosMeszaros, EveryProblemSolvedToTheOptColumn) {
  const fs::path dir = kShared / "qp-problems" / "maros-meszaros";
  if (!fs::exists(dir / "00README.QP")) GTEST_SKIP() << "no " << dir;
  const auto opt = read_opt_table((dir / "00README.QP").string());
  ASSERT_GT(opt.size(), 100u);
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".QPS") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_FALSE(files.empty());
  for (const auto& file : files) {
    const std::string name = problem_key(file.stem().string());
    SCOPED_TRACE(name);
    ASSERT_TRUE(opt.count(name)) << "no OPT for " << name;
    const QpData d = to_qp_data(read_qps(file.string()));
    Settings s;
    s.polish = true;
    s.eps_abs = s.eps_rel = 1e-6;
    s.max_iter = 200000;
    Solver solver;
    solver.setup(d.P, d.q, d.A, d.l, d.u, s);
    const Result& r = solver.solve();
    EXPECT_EQ(r.status, Status::solved);
    const double obj = r.objective + d.objective_constant, ref = opt.at(name);
    EXPECT_LE(std::abs(obj - ref), 1e-4 * std::max(1.0, std::abs(ref)))
        << "objective " << obj << " vs OPT " << ref << ", " << r.iterations << " iterations";
  }
}

TEST(QpQuadMpc, ColdThenWarmReachOsqpObjectivesAtDefaultSettings) {
  const fs::path dir = kShared / "qp-problems" / "mpc";
  if (!fs::exists(dir / "QUADMPC0.QPS")) GTEST_SKIP() << "no " << dir;
  const QpData d0 = to_qp_data(read_qps((dir / "QUADMPC0.QPS").string()));
  const QpData d1 = to_qp_data(read_qps((dir / "QUADMPC1.QPS").string()));
  ASSERT_EQ(d0.A.rows(), 280);
  ASSERT_EQ(d0.A.cols(), 240);
  Solver solver;
  solver.setup(d0.P, d0.q, d0.A, d0.l, d0.u);
  const Result r0 = solver.solve();
  ASSERT_EQ(r0.status, Status::solved);
  EXPECT_GT(r0.rho_updates, 0);
  EXPECT_EQ(solver.rho(), r0.rho);
  EXPECT_NE(r0.rho, Settings{}.rho);  // adapted, and kept for the warm solve
  EXPECT_LE(std::abs(r0.objective - -127.48658), 1e-4 * 127.48658);
  ASSERT_EQ(solver.update_q(d1.q), UpdateStatus::ok);
  ASSERT_EQ(solver.update_bounds(d1.l, d1.u), UpdateStatus::ok);
  const Result& r1 = solver.solve();
  ASSERT_EQ(r1.status, Status::solved);
  EXPECT_LE(std::abs(r1.objective - -127.48258), 1e-4 * 127.48258);
  // OSQP 1.0 with the same defaults (shared/qp-problems/README.md): 725 then 25 iterations.
  EXPECT_EQ(r0.iterations, 725);
  EXPECT_EQ(r1.iterations, 25);
}

}  // namespace
}  // namespace pinnpc::qp
