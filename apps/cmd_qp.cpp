// pinnpc qp solve | qp bench — the QP solver on QPS files (docs/qp.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/commands.hpp"
#include "common/error.hpp"
#include "common/file_util.hpp"
#include "qp/qps_reader.hpp"
#include "qp/solver.hpp"

namespace pinnpc::cli {

namespace {

namespace fs = std::filesystem;

struct QpFlags {
  double eps_abs = qp::Settings{}.eps_abs;
  double eps_rel = qp::Settings{}.eps_rel;
  bool polish = false;
  int max_iter = qp::Settings{}.max_iter;
  std::string out;
};

void add_flags(CLI::App* sub, QpFlags& f) {
  sub->add_option("--eps-abs", f.eps_abs, "absolute tolerance (default 1e-3)");
  sub->add_option("--eps-rel", f.eps_rel, "relative tolerance (default 1e-3)");
  sub->add_flag("--polish", f.polish, "polish the solution on the guessed active set");
  sub->add_option("--max-iter", f.max_iter, "maximum ADMM iterations (default 4000)");
  sub->add_option("--out", f.out, "output directory")->required();
}

qp::Settings settings_of(const QpFlags& f) {
  qp::Settings s;
  s.eps_abs = f.eps_abs;
  s.eps_rel = f.eps_rel;
  s.polish = f.polish;
  s.max_iter = f.max_iter;
  s.validate();
  return s;
}

struct Outcome {
  qp::Result result;
  double objective = 0.0;  // including the constant of the file
  int n = 0, m = 0;
};

Outcome solve_problem(const qp::QpsProblem& prob, const qp::Settings& s) {
  const qp::QpData d = qp::to_qp_data(prob);
  qp::Solver solver;
  solver.setup(d.P, d.q, d.A, d.l, d.u, s);
  Outcome o;
  o.result = solver.solve();
  o.objective = o.result.objective + d.objective_constant;
  o.n = solver.n();
  o.m = solver.m();
  return o;
}

double finite_or_nan(double v) { return std::isfinite(v) ? v : std::nan(""); }

nlohmann::json settings_json(const qp::Settings& s) {
  return {{"eps_abs", s.eps_abs}, {"eps_rel", s.eps_rel}, {"polish", s.polish}, {"max_iter", s.max_iter}};
}

bool same_values(const qp::SparseMatrix& a, const qp::SparseMatrix& b) {
  return a.nonZeros() == b.nonZeros() &&
         std::equal(a.valuePtr(), a.valuePtr() + a.nonZeros(), b.valuePtr());
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

// One measured solve of FILE: cold (fresh setup), or warm: set up and solve WARM_FROM, update
// q, l, u (and P, A values if they differ) to FILE's and solve from the last iterates.
qp::Result timed_solve(const qp::QpData& d, const qp::QpData* warm_from, const qp::Settings& s,
                       const std::string& file, const std::string& warm_file) {
  qp::Solver solver;
  if (!warm_from) {
    solver.setup(d.P, d.q, d.A, d.l, d.u, s);
    return solver.solve();
  }
  const qp::QpData& d0 = *warm_from;
  solver.setup(d0.P, d0.q, d0.A, d0.l, d0.u, s);
  const double setup_ms = solver.solve().setup_ms;
  qp::UpdateStatus st = solver.update_q(d.q);
  if (st == qp::UpdateStatus::ok) st = solver.update_bounds(d.l, d.u);
  if (st == qp::UpdateStatus::ok && !(same_values(d.P, d0.P) && same_values(d.A, d0.A)))
    st = solver.update_P_A_values(d.P, d.A);
  if (st != qp::UpdateStatus::ok)
    throw InputError(file, "--warm-from",
                     "expected the dimensions and sparsity pattern of " + warm_file + ", got update status " +
                         std::string(qp::update_status_name(st)));
  qp::Result r = solver.solve();
  r.setup_ms = setup_ms;
  return r;
}

int run_solve(const std::string& file, const QpFlags& flags, const std::string& warm_file, int repeat) {
  const qp::Settings s = settings_of(flags);
  if (repeat < 1) throw InputError("qp solve", "--repeat", "expected an integer ≥ 1, got " + std::to_string(repeat));
  OutputCheck().input("file", file).input("--warm-from", warm_file).dir("--out", flags.out, {"metrics.json"}).check();
  const qp::QpsProblem prob = qp::read_qps(file);
  const qp::QpData d = qp::to_qp_data(prob);
  qp::QpData d0;
  if (!warm_file.empty()) d0 = qp::to_qp_data(qp::read_qps(warm_file));
  const qp::QpData* warm = warm_file.empty() ? nullptr : &d0;

  std::vector<double> setup_ms, solve_ms;
  qp::Result r;
  for (int k = 0; k < repeat; ++k) {
    r = timed_solve(d, warm, s, file, warm_file);
    setup_ms.push_back(r.setup_ms);
    solve_ms.push_back(r.solve_ms);
  }
  if (r.status == qp::Status::non_convex) {
    const std::string where = prob.quadobj_line > 0 ? file + ":" + std::to_string(prob.quadobj_line) : file;
    throw InputError(where, "", "expected a convex objective (symmetric positive semidefinite QUADOBJ), "
                                "got a non-convex one (solver status non_convex)");
  }
  const double objective = r.objective + d.objective_constant;
  nlohmann::json j = {
      {"problem", prob.name},
      {"status", std::string(qp::status_name(r.status))},
      {"objective", finite_or_nan(objective)},
      {"iterations", r.iterations},
      {"setup_ms", median(setup_ms)},
      {"solve_ms", median(solve_ms)},
      {"solve_ms_min", *std::min_element(solve_ms.begin(), solve_ms.end())},
      {"polish_ms", r.polish_ms},
      {"total_ms", median(setup_ms) + median(solve_ms) + r.polish_ms},
      {"prim_res", finite_or_nan(r.prim_res)},
      {"dual_res", finite_or_nan(r.dual_res)},
      {"duality_gap", finite_or_nan(r.duality_gap)},
      {"polished", r.polished},
      {"rho_updates", r.rho_updates},
      {"n", d.A.cols()},
      {"m", d.A.rows()},
      {"repeat", repeat},
      {"warm_start", warm != nullptr},
      {"settings", settings_json(s)},
  };
  write_file_atomic(fs::path(flags.out) / "metrics.json", j.dump(2) + "\n");
  std::printf("qp solve: %s%s: %s in %d iterations, objective %.8g, setup %.3f ms, solve %.3f ms%s\n",
              file.c_str(), warm ? " (warm)" : "", std::string(qp::status_name(r.status)).c_str(), r.iterations,
              objective, median(setup_ms), median(solve_ms), repeat > 1 ? " (medians)" : "");
  std::printf("qp solve: wrote %s/metrics.json\n", flags.out.c_str());
  return 0;
}

int run_bench(const std::string& dir, const QpFlags& flags) {
  const qp::Settings s = settings_of(flags);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "expected a directory of .qps files, got none");
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && ext == ".qps") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(dir, "", "expected .qps files, got none");
  OutputCheck check;
  for (const auto& f : files) check.input("dir", f);
  check.dir("--out", flags.out, {"results.csv", "metrics.json"}).check();
  std::vector<qp::QpsProblem> problems;
  for (const auto& f : files) problems.push_back(qp::read_qps(f.string()));
  std::map<std::string, double> opt;
  const fs::path readme = fs::path(dir) / "00README.QP";
  if (fs::exists(readme)) opt = qp::read_opt_table(readme.string());

  std::ostringstream csv;
  csv.precision(10);
  csv << "name,n,m,status,iterations,objective,setup_ms,solve_ms,polish_ms,prim_res,dual_res,opt,rel_error\n";
  std::map<std::string, int> per_status;
  double log_sum = 0.0, total_sum = 0.0;
  constexpr double kShiftMs = 1.0;
  int solved = 0, within_opt = 0;
  for (std::size_t k = 0; k < problems.size(); ++k) {
    const std::string name = files[k].stem().string();
    const Outcome o = solve_problem(problems[k], s);
    const qp::Result& r = o.result;
    const std::string st(qp::status_name(r.status));
    ++per_status[st];
    solved += r.status == qp::Status::solved;
    const double total = r.setup_ms + r.solve_ms + r.polish_ms;
    total_sum += total;
    log_sum += std::log(total + kShiftMs);
    csv << name << ',' << o.n << ',' << o.m << ',' << st << ',' << r.iterations << ',' << o.objective << ','
        << r.setup_ms << ',' << r.solve_ms << ',' << r.polish_ms << ',' << r.prim_res << ',' << r.dual_res << ',';
    const auto it = opt.find(qp::problem_key(name));
    if (it != opt.end()) {
      const double rel = std::abs(o.objective - it->second) / std::max(1.0, std::abs(it->second));
      within_opt += rel <= 1e-4 && r.status == qp::Status::solved;
      csv << it->second << ',' << rel;
    } else {
      csv << ',';
    }
    csv << '\n';
    std::printf("qp bench: %-12s %-20s %6d it  %.3f ms\n", name.c_str(), st.c_str(), r.iterations, total);
  }
  const double count = static_cast<double>(problems.size());
  nlohmann::json j = {
      {"count", problems.size()},
      {"solved", solved},
      {"statuses", per_status},
      {"sgm_total_ms", std::exp(log_sum / count) - kShiftMs},
      {"sgm_shift_ms", kShiftMs},
      {"sum_total_ms", total_sum},
      {"settings", settings_json(s)},
  };
  if (!opt.empty()) j["solved_within_1e-4_of_opt"] = within_opt;
  write_files_atomic({{fs::path(flags.out) / "results.csv", csv.str()}, {fs::path(flags.out) / "metrics.json", j.dump(2) + "\n"}});
  std::printf("qp bench: %d of %zu solved; wrote %s/results.csv and %s/metrics.json\n", solved, problems.size(),
              flags.out.c_str(), flags.out.c_str());
  return 0;
}

}  // namespace

void add_qp_commands(CLI::App& app) {
  auto* qp_cmd = app.add_subcommand("qp", "QP solver (OSQP's algorithm) on QPS files");
  qp_cmd->require_subcommand(1);

  auto* solve = qp_cmd->add_subcommand("solve", "Solve one QPS file; writes metrics.json to --out");
  auto file = std::make_shared<std::string>();
  auto warm_file = std::make_shared<std::string>();
  auto repeat = std::make_shared<int>(1);
  auto solve_flags = std::make_shared<QpFlags>();
  solve->add_option("FILE", *file, "problem in QPS format")->required();
  add_flags(solve, *solve_flags);
  solve->add_option("--warm-from", *warm_file,
                    "solve this QPS file first, then FILE warm after updating q, l, u (same pattern)");
  solve->add_option("--repeat", *repeat, "repeat the measurement N times, report medians (default 1)");
  set_command(solve, [=] { return run_solve(*file, *solve_flags, *warm_file, *repeat); });

  auto* bench = qp_cmd->add_subcommand("bench", "Solve every .qps file of a folder; writes results.csv and metrics.json");
  auto dir = std::make_shared<std::string>();
  auto bench_flags = std::make_shared<QpFlags>();
  bench->add_option("DIR", *dir, "folder of QPS files (a 00README.QP there adds its OPT column)")->required();
  add_flags(bench, *bench_flags);
  set_command(bench, [=] { return run_bench(*dir, *bench_flags); });
}

}  // namespace pinnpc::cli
