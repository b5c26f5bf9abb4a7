// mpc_steps PREDICTOR PAYLOAD_KG STEPS: runs STEPS updates of bench_mpc's synthetic loop
// (PREDICTOR 0 convex SRB, 1 SRB-RK4, 2 PINN) after 20 warm-up steps and prints the mean QP
// iterations, ρ updates and KKT factorizations per update, the mean step split and the size
// of the KKT factor. A fixed,
// deterministic workload for instruction counts (valgrind --tool=callgrind), which the load
// of a shared machine does not distort; wall-clock figures are bench_mpc's.
#include <cstdio>
#include <cstdlib>

#include "synthetic_loop.hpp"

using namespace pinnpc;

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: mpc_steps PREDICTOR(0|1|2) PAYLOAD_KG STEPS\n");
    return 2;
  }
  const int which = std::atoi(argv[1]);
  const double payload = std::atof(argv[2]);
  const int steps = std::atoi(argv[3]);
  bench::SyntheticLoop loop(mpc::MpcSettings{}, bench::make_predictor(which), payload);
  for (int i = 0; i < 20; ++i) {
    loop.solve();
    loop.advance();
  }
  long iters = 0, rho = 0, fact = 0, failures = 0;
  double lin = 0.0, bld = 0.0, upd = 0.0, sol = 0.0;
  for (int i = 0; i < steps; ++i) {
    if (!mpc::usable(loop.solve())) ++failures;
    const mpc::MpcStepTimes& t = loop.mpc().step_times();
    iters += t.qp_iterations;
    rho += loop.mpc().qp_result().rho_updates;
    fact += t.factorizations;
    lin += t.linearize_ms;
    bld += t.build_ms;
    upd += t.qp_update_ms;
    sol += t.qp_solve_ms;
    loop.advance();
  }
  const double n = steps;
  std::printf("%s (n = %d, m = %d, nnz(L) = %d): %d steps, %ld failures; per step: %.2f QP iterations, %.3f rho updates, %.3f KKT factorizations; "
              "mean ms: linearize %.4f, build %.4f, qp update %.4f, qp solve %.4f\n",
              loop.predictor().name().c_str(), loop.mpc().num_variables(), loop.mpc().num_constraints(),
              loop.mpc().qp_solver().kkt_factor().nnz_L(), steps, failures, iters / n, rho / n, fact / n, lin / n, bld / n, upd / n,
              sol / n);
  return failures == 0 ? 0 : 1;
}
