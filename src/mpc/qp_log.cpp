#include "mpc/qp_log.hpp"

#include <algorithm>
#include <chrono>

#include "common/error.hpp"
#include "common/file_util.hpp"
#include "mpc/mpc.hpp"
#include "pinn/h5.hpp"

namespace pinnpc::mpc {

namespace {

constexpr const char* kFormat = "pinnpc-mpc-qp-log";
constexpr std::int64_t kVersion = 1;

template <class M>
void append(std::vector<double>& v, const M& m) {  // row-major
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) v.push_back(m(r, c));
}

std::vector<double> to_vector(const auto& m) {
  std::vector<double> v;
  append(v, m);
  return v;
}

// A dataset of `rows` rows of `cols` doubles (rows = the log's size).
std::vector<double> read_rows(const h5::Group& g, const std::string& name, std::size_t rows, std::size_t cols) {
  std::size_t r = 0, c = 0;
  std::vector<double> v = g.read_matrix(name, r, c);
  if (r != rows || c != cols)
    g.fail(name, "expected " + std::to_string(rows) + " × " + std::to_string(cols) + ", got " + std::to_string(r) +
                     " × " + std::to_string(c));
  return v;
}

std::vector<std::int64_t> read_int_rows(const h5::Group& g, const std::string& name, std::size_t rows,
                                        std::size_t cols) {
  std::size_t r = 0, c = 0;
  std::vector<std::int64_t> v = g.read_int_matrix(name, r, c);
  if (r != rows || c != cols)
    g.fail(name, "expected " + std::to_string(rows) + " × " + std::to_string(cols) + ", got " + std::to_string(r) +
                     " × " + std::to_string(c));
  return v;
}

template <int N>
Eigen::Matrix<double, N, 1> attr_vec(const h5::Group& g, const std::string& name) {
  const std::vector<double> v = g.attr_doubles(name);
  if (v.size() != N) g.fail(name, "expected " + std::to_string(N) + " values, got " + std::to_string(v.size()));
  return Eigen::Matrix<double, N, 1>(v.data());
}

void write_settings(const h5::Group& f, const MpcSettings& s) {
  f.set_attr("horizon", static_cast<std::int64_t>(s.horizon));
  f.set_attr("dt", s.dt);
  f.set_attr("q_weights", std::vector<double>(s.q_weights.data(), s.q_weights.data() + 12));
  f.set_attr("r_weights", std::vector<double>(s.r_weights.data(), s.r_weights.data() + 3));
  f.set_attr("u_regularization", s.u_regularization);
  f.set_attr("step_weight", s.step_weight);
  f.set_attr("mu", s.mu);
  f.set_attr("fz_min", s.fz_min);
  f.set_attr("fz_max", s.fz_max);
  f.set_attr("du_max", std::vector<double>(s.du_max.data(), s.du_max.data() + 3));
  f.set_attr("effort_steps", static_cast<std::int64_t>(s.effort_steps));
  f.set_attr("effort_margin", s.effort_margin);
  f.set_attr("state_bounds", static_cast<std::int64_t>(s.state_bounds));
  f.set_attr("x_min", std::vector<double>(s.x_min.data(), s.x_min.data() + 12));
  f.set_attr("x_max", std::vector<double>(s.x_max.data(), s.x_max.data() + 12));
  f.set_attr("accept_iteration_limit", static_cast<std::int64_t>(s.accept_iteration_limit));
  f.set_attr("qp_backend", std::string(qp_backend_name(s.qp_backend)));
  f.set_attr("condensed_admm_iterations", static_cast<std::int64_t>(s.condensed_admm_iterations));
  f.set_attr("condensed_ipm_iterations", static_cast<std::int64_t>(s.condensed_ipm_iterations));
  f.set_attr("condensed_active_set_iterations", static_cast<std::int64_t>(s.condensed_active_set_iterations));
  const qp::Settings& q = s.qp;
  for (const auto& [k, v] : {std::pair{"qp.rho", q.rho}, {"qp.sigma", q.sigma}, {"qp.alpha", q.alpha},
                             {"qp.eps_abs", q.eps_abs}, {"qp.eps_rel", q.eps_rel}, {"qp.rho_min", q.rho_min},
                             {"qp.rho_max", q.rho_max}, {"qp.rho_eq_over_rho_ineq", q.rho_eq_over_rho_ineq},
                             {"qp.adaptive_rho_tolerance", q.adaptive_rho_tolerance}, {"qp.time_limit", q.time_limit}})
    f.set_attr(k, v);
  for (const auto& [k, v] : {std::pair{"qp.scaling", q.scaling}, {"qp.max_iter", q.max_iter},
                             {"qp.check_termination", q.check_termination},
                             {"qp.check_termination_from", q.check_termination_from},
                             {"qp.adaptive_rho_interval", q.adaptive_rho_interval},
                             {"qp.equilibrate_interval", q.equilibrate_interval}})
    f.set_attr(k, static_cast<std::int64_t>(v));
  for (const auto& [k, v] : {std::pair{"qp.adaptive_rho", q.adaptive_rho}, {"qp.warm_start", q.warm_start},
                             {"qp.polish", q.polish}, {"qp.check_dualgap", q.check_dualgap},
                             {"qp.scaled_termination", q.scaled_termination}})
    f.set_attr(k, static_cast<std::int64_t>(v));
}

MpcSettings read_settings(const h5::Group& f) {
  MpcSettings s;
  s.horizon = static_cast<int>(f.attr_int("horizon"));
  s.dt = f.attr_double("dt");
  s.q_weights = attr_vec<12>(f, "q_weights");
  s.r_weights = attr_vec<3>(f, "r_weights");
  s.u_regularization = f.attr_double("u_regularization");
  s.step_weight = f.attr_double("step_weight");
  s.mu = f.attr_double("mu");
  s.fz_min = f.attr_double("fz_min");
  s.fz_max = f.attr_double("fz_max");
  s.du_max = attr_vec<3>(f, "du_max");
  s.effort_steps = static_cast<int>(f.attr_int("effort_steps"));
  s.effort_margin = f.attr_double("effort_margin");
  s.state_bounds = f.attr_int("state_bounds") != 0;
  s.x_min = attr_vec<12>(f, "x_min");
  s.x_max = attr_vec<12>(f, "x_max");
  s.accept_iteration_limit = f.attr_int("accept_iteration_limit") != 0;
  if (!parse_qp_backend(f.attr_string("qp_backend"), s.qp_backend))
    f.fail("qp_backend", "expected sparse or condensed, got '" + f.attr_string("qp_backend") + "'");
  s.condensed_admm_iterations = static_cast<int>(f.attr_int("condensed_admm_iterations"));
  s.condensed_ipm_iterations = static_cast<int>(f.attr_int("condensed_ipm_iterations"));
  // Logs written before the active-set solve existed ran without it.
  if (f.has_attr("condensed_active_set_iterations"))
    s.condensed_active_set_iterations = static_cast<int>(f.attr_int("condensed_active_set_iterations"));
  qp::Settings& q = s.qp;
  q.rho = f.attr_double("qp.rho");
  q.sigma = f.attr_double("qp.sigma");
  q.alpha = f.attr_double("qp.alpha");
  q.eps_abs = f.attr_double("qp.eps_abs");
  q.eps_rel = f.attr_double("qp.eps_rel");
  q.rho_min = f.attr_double("qp.rho_min");
  q.rho_max = f.attr_double("qp.rho_max");
  q.rho_eq_over_rho_ineq = f.attr_double("qp.rho_eq_over_rho_ineq");
  q.adaptive_rho_tolerance = f.attr_double("qp.adaptive_rho_tolerance");
  q.time_limit = f.attr_double("qp.time_limit");
  q.scaling = static_cast<int>(f.attr_int("qp.scaling"));
  q.max_iter = static_cast<int>(f.attr_int("qp.max_iter"));
  q.check_termination = static_cast<int>(f.attr_int("qp.check_termination"));
  q.check_termination_from = static_cast<int>(f.attr_int("qp.check_termination_from"));
  q.adaptive_rho_interval = static_cast<int>(f.attr_int("qp.adaptive_rho_interval"));
  q.equilibrate_interval = static_cast<int>(f.attr_int("qp.equilibrate_interval"));
  q.adaptive_rho = f.attr_int("qp.adaptive_rho") != 0;
  q.warm_start = f.attr_int("qp.warm_start") != 0;
  q.polish = f.attr_int("qp.polish") != 0;
  q.check_dualgap = f.attr_int("qp.check_dualgap") != 0;
  q.scaled_termination = f.attr_int("qp.scaled_termination") != 0;
  try {
    s.validate();
  } catch (const InputError& e) {
    f.fail("", std::string("expected valid MPC settings: ") + e.what());
  }
  return s;
}

}  // namespace

void QpLog::add(const Mpc& mpc, const State& x0, const Input& u_prev, bool first) {
  const int N = mpc.horizon();
  if (first_.empty()) {
    settings_ = mpc.settings();
    structure_ = mpc.predictor().structure();
  }
  const HorizonData& d = mpc.data();
  append(x0_, x0.transpose());
  append(u_prev_, u_prev.transpose());
  for (int k = 0; k <= N; ++k) append(x_ref_, d.x_ref[k].transpose());
  for (int k = 0; k < N; ++k) {
    for (int leg = 0; leg < kNumLegs; ++leg) stance_.push_back(d.stance[k][leg] ? 1 : 0);
    const AffineModel& m = mpc.model(k);
    append(A_, m.A);
    append(B_, m.B);
    append(c_, m.c.transpose());
  }
  for (int leg = 0; leg < kNumLegs; ++leg) append(eff_M_, d.efforts.M[leg]);
  append(eff_tau0_, d.efforts.tau_0.transpose());
  append(eff_tau_max_, d.efforts.tau_max.transpose());
  first_.push_back(first ? 1 : 0);
  status_.push_back(0);
  iterations_.push_back(0);
  ms_.push_back(0.0);
}

void QpLog::add_outcome(MpcStatus status, int iterations, double ms) {
  if (first_.empty()) return;
  status_.back() = static_cast<std::int64_t>(status);
  iterations_.back() = iterations;
  ms_.back() = ms;
}

void QpLog::fill(int i, HorizonData& d, std::vector<AffineModel>& models) const {
  const int N = horizon();
  const std::size_t s = static_cast<std::size_t>(i);
  for (int k = 0; k <= N; ++k)
    for (int c = 0; c < 12; ++c) d.x_ref[k][c] = x_ref_[(s * (N + 1) + k) * 12 + c];
  models.resize(N);
  for (int k = 0; k < N; ++k) {
    const std::size_t b = s * N + k;
    for (int leg = 0; leg < kNumLegs; ++leg) d.stance[k][leg] = stance_[b * kNumLegs + leg] != 0;
    for (int r = 0; r < 12; ++r) {
      for (int c = 0; c < 12; ++c) {
        models[k].A(r, c) = A_[b * 144 + 12 * r + c];
        models[k].B(r, c) = B_[b * 144 + 12 * r + c];
      }
      models[k].c[r] = c_[b * 12 + r];
    }
  }
  for (int leg = 0; leg < kNumLegs; ++leg)
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) d.efforts.M[leg](r, c) = eff_M_[s * 36 + 9 * leg + 3 * r + c];
  d.efforts.tau_0 = Vec12(&eff_tau0_[s * 12]);
  d.efforts.tau_max = Vec12(&eff_tau_max_[s * 12]);
}

void QpLog::write(const std::string& path) const {
  write_atomic_with(path, [&](const std::filesystem::path& tmp) {
    h5::File f = h5::File::create(tmp.string());
    const std::size_t S = static_cast<std::size_t>(size()), N = static_cast<std::size_t>(horizon());
    f.set_attr("format", std::string(kFormat));
    f.set_attr("version", kVersion);
    f.set_attr("source", source);
    f.set_attr("solves", static_cast<std::int64_t>(S));
    write_settings(f, settings_);
    std::vector<std::int64_t> mask;
    for (const Mask12* m : {&structure_.A, &structure_.B})
      for (int r = 0; r < 12; ++r)
        for (int c = 0; c < 12; ++c) mask.push_back((*m)(r, c) ? 1 : 0);
    f.write_int_matrix("structure", mask.data(), 2, 144);
    f.write_matrix("x0", x0_.data(), S, 12);
    f.write_matrix("u_prev", u_prev_.data(), S, 12);
    f.write_matrix("x_ref", x_ref_.data(), S, (N + 1) * 12);
    f.write_int_matrix("stance", stance_.data(), S, N * kNumLegs);
    f.write_matrix("A", A_.data(), S, N * 144);
    f.write_matrix("B", B_.data(), S, N * 144);
    f.write_matrix("c", c_.data(), S, N * 12);
    f.write_matrix("effort_M", eff_M_.data(), S, 36);
    f.write_matrix("effort_tau_0", eff_tau0_.data(), S, 12);
    f.write_matrix("effort_tau_max", eff_tau_max_.data(), S, 12);
    f.write_int_matrix("first", first_.data(), S, 1);
    f.write_int_matrix("loop_status", status_.data(), S, 1);
    f.write_int_matrix("loop_iterations", iterations_.data(), S, 1);
    f.write_matrix("loop_ms", ms_.data(), S, 1);
    f.close();
  });
}

QpLog QpLog::read(const std::string& path) {
  h5::File f = h5::File::open(path);
  if (!f.has_attr("format") || f.attr_string("format") != kFormat)
    f.fail("format", std::string("expected a ") + kFormat + " file");
  if (f.attr_int("version") != kVersion) f.fail("version", "expected version " + std::to_string(kVersion));
  QpLog log;
  log.source = f.attr_string("source");
  log.settings_ = read_settings(f);
  const std::size_t S = static_cast<std::size_t>(f.attr_int("solves")), N = static_cast<std::size_t>(log.horizon());
  const std::vector<std::int64_t> mask = read_int_rows(f, "structure", 2, 144);
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      log.structure_.A(r, c) = mask[12 * r + c] != 0;
      log.structure_.B(r, c) = mask[144 + 12 * r + c] != 0;
    }
  log.x0_ = read_rows(f, "x0", S, 12);
  log.u_prev_ = read_rows(f, "u_prev", S, 12);
  log.x_ref_ = read_rows(f, "x_ref", S, (N + 1) * 12);
  log.stance_ = read_int_rows(f, "stance", S, N * kNumLegs);
  log.A_ = read_rows(f, "A", S, N * 144);
  log.B_ = read_rows(f, "B", S, N * 144);
  log.c_ = read_rows(f, "c", S, N * 12);
  log.eff_M_ = read_rows(f, "effort_M", S, 36);
  log.eff_tau0_ = read_rows(f, "effort_tau_0", S, 12);
  log.eff_tau_max_ = read_rows(f, "effort_tau_max", S, 12);
  log.first_ = read_int_rows(f, "first", S, 1);
  log.status_ = read_int_rows(f, "loop_status", S, 1);
  log.iterations_ = read_int_rows(f, "loop_iterations", S, 1);
  log.ms_ = read_rows(f, "loop_ms", S, 1);
  return log;
}

// The predictor of a replay: the logged models of the entry being replayed.
class QpLogReplay::Predictor final : public mpc::Predictor {
 public:
  explicit Predictor(const ModelStructure& s) : structure_(s) {}
  std::string name() const override { return "qp-log"; }
  ModelStructure structure() const override { return structure_; }
  void linearize(const HorizonData&, int k, double, const State&, const Input&, AffineModel& out) const noexcept override {
    out = models[static_cast<std::size_t>(k)];
  }
  std::vector<AffineModel> models;

 private:
  ModelStructure structure_;
};

QpLogReplay::QpLogReplay(const QpLog& log, QpBackend backend, const qp::Settings* qp_settings, int admm_iterations,
                         int ipm_iterations, int active_set_iterations)
    : log_(log), settings_(log.settings()), predictor_(std::make_shared<Predictor>(log.structure())) {
  settings_.qp_backend = backend;
  if (admm_iterations >= 0) settings_.condensed_admm_iterations = admm_iterations;
  if (ipm_iterations >= 0) settings_.condensed_ipm_iterations = ipm_iterations;
  if (active_set_iterations >= 0) settings_.condensed_active_set_iterations = active_set_iterations;
  if (qp_settings) settings_.qp = *qp_settings;
  predictor_->models.assign(static_cast<std::size_t>(log.horizon()), AffineModel{});
}

QpLogReplay::~QpLogReplay() = default;

MpcStatus QpLogReplay::solve(int i) {
  if (!mpc_ || log_.first(i)) mpc_ = std::make_unique<Mpc>(settings_, predictor_);
  HorizonData& d = mpc_->data();
  log_.fill(i, d, predictor_->models);
  const State x0 = log_.x0(i);
  const Input u_prev = log_.u_prev(i);
  const auto t0 = std::chrono::steady_clock::now();
  const MpcStatus st = mpc_->solve(x0, u_prev);
  last_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

}  // namespace pinnpc::mpc
