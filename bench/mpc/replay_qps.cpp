// replay_qps [--backend sparse|condensed|both] [--repeat R] LOG.h5...: replays the MPC QPs a
// closed loop logged (pinnpc sim --record-qps, mpc/qp_log.hpp) through Mpc with each backend,
// in order (warm starts as in the loop), R times, and prints per log and backend the median,
// p99 and max over the solves of each solve's median wall time over the R replays (Mpc::solve:
// the QP's build, factorization and iterations; the logged models stand in for the predictor,
// so a PINN's linearization is not in it), the QP iterations, the statuses, and with `both`
// the largest difference of the first-step forces and of the objectives between the backends;
// --accuracy: each backend's first-step forces against the exact optimum (the sparse solver at
// 1e-9 tolerances on the same QPs), and the condensed backend's exact optimum against it.
// --admm N, --ipm N, --eps E, --rho-interval N, --active-set N: the condensed backend's ADMM
// budget, interior-point limit, tolerances (eps_abs = eps_rel), ρ-adaptation interval and
// dual active-set limit (0: off) instead of the log's settings (MpcSettings::condensed_*, qp).
// The loop's own figures (its logged solve times, the predictor's linearization included) are
// printed beside them. docs/mpc.md "Closed-loop QP log".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>
#include <string>
#include <vector>

#include "mpc/mpc.hpp"
#include "mpc/qp_log.hpp"

using namespace pinnpc;

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1.0 - f) + v[i + 1] * f : v[i];
}

struct Replayed {
  std::vector<double> ms, iterations, objective, build_ms, update_ms, qp_ms;
  std::vector<int> ipm, nv;  // condensed: interior-point iterations and variables per QP
  std::vector<Input> u0;
  int unusable = 0, limit = 0;
};

Replayed replay(const mpc::QpLog& log, mpc::QpBackend backend, int repeat, const qp::Settings* qp = nullptr,
                int admm = -1, int ipm = -1, int active_set = -1) {
  Replayed out;
  const int S = log.size();
  std::vector<std::vector<double>> times(S);
  for (int r = 0; r < repeat; ++r) {
    mpc::QpLogReplay rp(log, backend, qp, admm, ipm, active_set);
    for (int i = 0; i < S; ++i) {
      const mpc::MpcStatus st = rp.solve(i);
      times[i].push_back(rp.last_ms());
      if (r > 0) continue;
      if (!mpc::usable(st)) ++out.unusable;
      if (st == mpc::MpcStatus::iteration_limit) ++out.limit;
      out.iterations.push_back(rp.mpc().step_times().qp_iterations);
      out.objective.push_back(backend == mpc::QpBackend::sparse ? rp.mpc().qp_result().objective
                                                                : rp.mpc().condensed_qp().result().objective);
      out.u0.push_back(rp.mpc().input(0));
      const mpc::MpcStepTimes& t = rp.mpc().step_times();
      out.build_ms.push_back(t.build_ms);
      out.update_ms.push_back(t.qp_update_ms);
      out.qp_ms.push_back(t.qp_solve_ms);
      if (backend == mpc::QpBackend::condensed) {
        out.ipm.push_back(rp.mpc().condensed_qp().result().ipm_iterations);
        out.nv.push_back(rp.mpc().condensed_qp().result().num_variables);
      }
    }
  }
  for (auto& t : times) out.ms.push_back(quantile(t, 0.5));
  return out;
}

// The first-step forces' distance (max over components, N) of `a` from `ref`, median p99 max.
void print_error(const char* what, const Replayed& a, const Replayed& ref) {
  std::vector<double> d;
  for (std::size_t i = 0; i < a.u0.size(); ++i) d.push_back((a.u0[i] - ref.u0[i]).cwiseAbs().maxCoeff());
  std::printf("  %-34s first-step force error median %.3f N, p99 %.3f N, max %.3f N\n", what, quantile(d, 0.5),
              quantile(d, 0.99), quantile(d, 1.0));
}

void print(const char* name, const Replayed& r) {
  std::printf("  %-9s solve ms median %.4f p99 %.4f max %.4f mean %.4f | iterations mean %.1f p99 %.0f max %.0f | "
              "unusable %d, at the iteration limit %d\n",
              name, quantile(r.ms, 0.5), quantile(r.ms, 0.99), quantile(r.ms, 1.0),
              std::accumulate(r.ms.begin(), r.ms.end(), 0.0) / std::max<std::size_t>(1, r.ms.size()),
              std::accumulate(r.iterations.begin(), r.iterations.end(), 0.0) / std::max<std::size_t>(1, r.iterations.size()),
              quantile(r.iterations, 0.99), quantile(r.iterations, 1.0), r.unusable, r.limit);
  std::printf("  %-9s medians ms: build %.4f, factorization (update) %.4f, iterations %.4f\n", "", quantile(r.build_ms, 0.5),
              quantile(r.update_ms, 0.5), quantile(r.qp_ms, 0.5));
  if (r.ipm.empty()) return;
  // The condensed solves split by whether the interior point ran, and by their size.
  std::vector<double> with, without, ipm_it, big;
  for (std::size_t i = 0; i < r.ipm.size(); ++i) {
    (r.ipm[i] > 0 ? with : without).push_back(r.ms[i]);
    if (r.ipm[i] > 0) ipm_it.push_back(r.ipm[i]);
    if (r.nv[i] > 60) big.push_back(r.ms[i]);
  }
  std::printf("  %-9s ADMM alone %zu QPs (median %.4f ms, p99 %.4f); interior point %zu QPs (median %.4f ms, p99 %.4f; "
              "its iterations median %.0f p99 %.0f); nv > 60: %zu QPs (median %.4f ms)\n",
              "", without.size(), quantile(without, 0.5), quantile(without, 0.99), with.size(), quantile(with, 0.5),
              quantile(with, 0.99), quantile(ipm_it, 0.5), quantile(ipm_it, 0.99), big.size(), quantile(big, 0.5));
}

}  // namespace

int main(int argc, char** argv) {
  std::string backend = "both";
  int repeat = 5;
  bool accuracy = false;
  int admm = -1, ipm = -1, active_set = -1;
  double eps = 0.0;
  int rho_interval = 0;
  std::vector<std::string> files;
  for (int a = 1; a < argc; ++a) {
    if (!std::strcmp(argv[a], "--backend") && a + 1 < argc) backend = argv[++a];
    else if (!std::strcmp(argv[a], "--repeat") && a + 1 < argc) repeat = std::max(1, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--accuracy")) accuracy = true;
    else if (!std::strcmp(argv[a], "--admm") && a + 1 < argc) admm = std::max(1, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--ipm") && a + 1 < argc) ipm = std::max(0, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--active-set") && a + 1 < argc) active_set = std::max(0, std::atoi(argv[++a]));
    else if (!std::strcmp(argv[a], "--eps") && a + 1 < argc) eps = std::atof(argv[++a]);
    else if (!std::strcmp(argv[a], "--rho-interval") && a + 1 < argc) rho_interval = std::max(1, std::atoi(argv[++a]));
    else files.emplace_back(argv[a]);
  }
  if (files.empty() || (backend != "sparse" && backend != "condensed" && backend != "both")) {
    std::fprintf(stderr, "usage: replay_qps [--backend sparse|condensed|both] [--repeat R] [--accuracy] [--admm N] [--ipm N] [--eps E] [--rho-interval N] [--active-set N] LOG.h5...\n");
    return 2;
  }
  try {
    for (const std::string& f : files) {
      const mpc::QpLog log = mpc::QpLog::read(f);
      std::vector<double> loop_ms, loop_it;
      for (int i = 0; i < log.size(); ++i) {
        loop_ms.push_back(log.loop_ms(i));
        loop_it.push_back(log.loop_iterations(i));
      }
      std::printf("%s: %s, %d QPs (max_iter %d, logged with %s)\n", f.c_str(), log.source.c_str(), log.size(),
                  log.settings().qp.max_iter, std::string(mpc::qp_backend_name(log.settings().qp_backend)).c_str());
      std::printf("  loop      solve ms median %.4f p99 %.4f max %.4f (linearization included) | iterations mean %.1f "
                  "p99 %.0f max %.0f\n",
                  quantile(loop_ms, 0.5), quantile(loop_ms, 0.99), quantile(loop_ms, 1.0),
                  std::accumulate(loop_it.begin(), loop_it.end(), 0.0) / std::max<std::size_t>(1, loop_it.size()),
                  quantile(loop_it, 0.99), quantile(loop_it, 1.0));
      Replayed sp, co;
      if (backend != "condensed") print("sparse", sp = replay(log, mpc::QpBackend::sparse, repeat));
      qp::Settings cq = log.settings().qp;
      if (eps > 0.0) cq.eps_abs = cq.eps_rel = eps;
      if (rho_interval > 0) cq.adaptive_rho_interval = rho_interval;
      if (backend != "sparse") print("condensed", co = replay(log, mpc::QpBackend::condensed, repeat, &cq, admm, ipm, active_set));
      if (backend == "both") {
        double du = 0.0, dobj = 0.0;
        std::vector<double> du_all;
        for (int i = 0; i < log.size(); ++i) {
          const double d = (sp.u0[i] - co.u0[i]).cwiseAbs().maxCoeff();
          du_all.push_back(d);
          du = std::max(du, d);
          dobj = std::max(dobj, std::abs(sp.objective[i] - co.objective[i]) / std::max(1.0, std::abs(sp.objective[i])));
        }
        std::printf("  agreement first-step forces |du| median %.3f N p99 %.3f N max %.3f N; objective max rel diff %.2e\n",
                    quantile(du_all, 0.5), quantile(du_all, 0.99), du, dobj);
      }
      if (accuracy) {
        // Each backend at the log's settings against the exact optimum of the same QPs (the
        // sparse solver at 1e-9; the QPs are the log's, the warm starts each replay's own).
        qp::Settings tight = log.settings().qp;
        tight.eps_abs = tight.eps_rel = 1e-9;
        tight.max_iter = 200000;
        tight.check_termination = 25;
        const Replayed exact = replay(log, mpc::QpBackend::sparse, 1, &tight);
        const Replayed exact_c = replay(log, mpc::QpBackend::condensed, 1, &tight, 200000, 0);  // ADMM to 1e-9
        print_error("condensed at 1e-9 vs sparse at 1e-9", exact_c, exact);
        if (backend != "condensed") print_error("sparse at the log's settings", sp, exact);
        if (backend != "sparse") print_error("condensed at the log's settings", co, exact);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
