#include "control/stance_force_qp.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "common/error.hpp"
#include "common/rotation.hpp"

namespace pinnpc::control {

namespace {

constexpr const char* kStanceQpSettings = "stance force qp settings";

const SettingCheck require{kStanceQpSettings, "", 0};


void require_gains(const Vec3& g, const char* field, bool positive) {
  for (int i = 0; i < 3; ++i)
    require(std::isfinite(g(i)) && (positive ? g(i) > 0.0 : g(i) >= 0.0), std::string(field) + "[" + std::to_string(i) + "]",
            positive ? "a finite value > 0" : "a finite value ≥ 0", g(i));
}

// Index of entry (r, c) in the values of a compressed column-major matrix (it must exist).
int value_index(const qp::SparseMatrix& M, int r, int c) {
  for (int i = M.outerIndexPtr()[c]; i < M.outerIndexPtr()[c + 1]; ++i)
    if (M.innerIndexPtr()[i] == r) return i;
  throw std::logic_error("stance force qp: no entry (" + std::to_string(r) + ", " + std::to_string(c) + ")");
}

Eigen::Matrix<double, 6, 12> build_wrench_matrix(const FootVecs& r) {
  Eigen::Matrix<double, 6, 12> A = Eigen::Matrix<double, 6, 12>::Zero();
  for (int l = 0; l < kNumLegs; ++l) {
    A.block<3, 3>(0, 3 * l).setIdentity();
    A.block<3, 3>(3, 3 * l) = skew(r.segment<3>(3 * l));
  }
  return A;
}

}  // namespace

qp::Settings default_stance_force_qp_settings() {
  qp::Settings s;
  s.eps_abs = 1e-4;
  s.eps_rel = 1e-4;
  s.max_iter = 400;
  s.check_termination = 5;
  s.warm_start = true;
  s.polish = false;
  return s;
}

void StanceForceQpSettings::validate() const {
  require_gains(force_weight, "qp.force_weight", true);
  require_gains(moment_weight, "qp.moment_weight", true);
  require(std::isfinite(regularization) && regularization >= 0.0, "qp.regularization", "a value ≥ 0", regularization);
  require(std::isfinite(smoothing) && smoothing >= 0.0, "qp.smoothing", "a value ≥ 0", smoothing);
  require(std::isfinite(mu) && mu > 0.0 && mu <= 2.0, "qp.mu", "a friction coefficient in (0, 2]", mu);
  require(std::isfinite(fz_min) && fz_min >= 0.0, "qp.fz_min", "a force ≥ 0 N", fz_min);
  require(std::isfinite(fz_max) && fz_max > fz_min, "qp.fz_max", "a force > fz_min = " + format_value(fz_min) + " N", fz_max);
  require(std::isfinite(effort_margin) && effort_margin >= 0.0 && effort_margin < 1.0, "qp.effort_margin",
          "a share in [0, 1)", effort_margin);
  require(active_set_iterations >= 0, "qp.active_set_iterations", "a count ≥ 0", active_set_iterations);
  qp.validate();
}

StanceForceQp::StanceForceQp(const StanceForceQpSettings& settings) : settings_(settings) {
  settings_.validate();
  // P: the dense upper triangle (values from a nominal stance with zero lever arms).
  const FootVecs r0 = FootVecs::Zero();
  A_ = build_wrench_matrix(r0);
  Eigen::Matrix<double, 6, 1> S;
  S << settings_.force_weight, settings_.moment_weight;
  const Mat12 P_dense = A_.transpose() * S.asDiagonal() * A_ +
                        (settings_.regularization + settings_.smoothing + 1e-9) * Mat12::Identity();
  std::vector<Eigen::Triplet<double, int>> tp;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i <= j; ++i) tp.emplace_back(i, j, P_dense(i, j));
  P_.resize(12, 12);
  P_.setFromTriplets(tp.begin(), tp.end());
  P_.makeCompressed();
  // Constraints: per foot 5 rows (pyramid ×4, normal force), then per foot 3 effort rows.
  std::vector<Eigen::Triplet<double, int>> tc;
  const double mu = settings_.mu;
  for (int l = 0; l < kNumLegs; ++l) {
    const int r = force_row(l), c = 3 * l;
    tc.emplace_back(r + 0, c + 0, 1.0);
    tc.emplace_back(r + 0, c + 2, -mu);
    tc.emplace_back(r + 1, c + 0, 1.0);
    tc.emplace_back(r + 1, c + 2, mu);
    tc.emplace_back(r + 2, c + 1, 1.0);
    tc.emplace_back(r + 2, c + 2, -mu);
    tc.emplace_back(r + 3, c + 1, 1.0);
    tc.emplace_back(r + 3, c + 2, mu);
    tc.emplace_back(r + 4, c + 2, 1.0);
  }
  const int m = 5 * kNumLegs + (settings_.effort_limits ? 3 * kNumLegs : 0);
  if (settings_.effort_limits)  // M_leg's entries, written per solve (−I at setup: a representative scale)
    for (int l = 0; l < kNumLegs; ++l)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 3; ++a) tc.emplace_back(effort_row(l) + j, 3 * l + a, j == a ? -1.0 : 0.0);
  C_.resize(m, 12);
  C_.setFromTriplets(tc.begin(), tc.end());
  C_.makeCompressed();
  if (settings_.effort_limits)
    for (int l = 0; l < kNumLegs; ++l)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 3; ++a) effort_value_[9 * l + 3 * j + a] = value_index(C_, effort_row(l) + j, 3 * l + a);
  q_ = Eigen::VectorXd::Zero(12);
  l_ = Eigen::VectorXd::Constant(m, -qp::kInfinity);
  u_ = Eigen::VectorXd::Constant(m, qp::kInfinity);
  for (int l = 0; l < kNumLegs; ++l) {
    l_.segment<5>(force_row(l)) << -qp::kInfinity, 0.0, -qp::kInfinity, 0.0, settings_.fz_min;
    u_.segment<5>(force_row(l)) << 0.0, qp::kInfinity, 0.0, qp::kInfinity, settings_.fz_max;
  }
  solver_.setup(P_, q_, C_, l_, u_, settings_.qp);
  y_ = Eigen::VectorXd::Zero(m);
  x_warm_ = Eigen::VectorXd::Zero(12);
  if (settings_.active_set_iterations > 0) {
    as_.setup(12, m);
    H_.setZero(12, 12);
    for (Eigen::VectorXd* v : {&g_}) v->setZero(12);
    for (Eigen::VectorXd* v : {&ls_, &us_, &ys_}) v->setZero(m);
    rows_.assign(m, qp::ShortRow{});
  }
}

void StanceForceQp::write_effort_rows(const std::array<bool, kNumLegs>& stance) noexcept {
  double* v = C_.valuePtr();
  for (int l = 0; l < kNumLegs; ++l) {
    const Mat3& M = efforts_.M[l];
    for (int j = 0; j < 3; ++j) {
      // In units of the motor's limit (as the MPC's rows): (M F)_j / τ_max,j; 1 for a free row.
      const int q = kJointsPerLeg * l + j, r = effort_row(l) + j;
      const double w = efforts_.tau_max[q] < qp::kInfinity ? 1.0 / efforts_.tau_max[q] : 1.0;
      for (int a = 0; a < 3; ++a) v[effort_value_[9 * l + 3 * j + a]] = w * M(j, a);
      mpc::effort_row_bounds(efforts_, settings_.effort_margin, l, j, stance[l], l_[r], u_[r]);
      if (l_[r] > -qp::kInfinity) l_[r] *= w;
      if (u_[r] < qp::kInfinity) u_[r] *= w;
    }
  }
}

int force_qp_path(ForceQpStatus st, const StanceForceQp& qp) noexcept {
  return st == ForceQpStatus::failed ? 2 : qp.solved_by_active_set() ? 0 : 1;
}

void StanceForceQp::reset(const Input& F) noexcept {
  F_ = F;
  solver_.cold_start();
  as_.forget();
  y_.setZero();
  by_active_set_ = false;
}

bool StanceForceQp::solve_active_set(const std::array<bool, kNumLegs>& stance) noexcept {
  // Variables: the stance feet's forces, in leg order; rows: their force rows and their effort
  // rows with a finite side, each keyed by its row in the full layout.
  int n = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    col_[l] = stance[l] ? n : -1;
    if (stance[l]) n += 3;
  }
  if (n == 0) {  // no foot in stance: every force is 0, nothing to solve
    F_.setZero();
    y_.setZero();
    as_.forget();
    return true;
  }
  for (int a = 0; a < kNumLegs; ++a) {
    if (col_[a] < 0) continue;
    g_.segment<3>(col_[a]) = q_.segment<3>(3 * a);
    for (int b = 0; b < kNumLegs; ++b)
      if (col_[b] >= 0) H_.block<3, 3>(col_[a], col_[b]) = Pd_.block<3, 3>(3 * a, 3 * b);
  }
  const int* outer = C_.outerIndexPtr();
  const int* inner = C_.innerIndexPtr();
  const double* val = C_.valuePtr();
  int m = 0;
  for (int l = 0; l < kNumLegs; ++l) {
    if (col_[l] < 0) continue;
    const int n_rows = settings_.effort_limits ? 8 : 5;
    for (int k = 0; k < n_rows; ++k) {
      const int r = k < 5 ? force_row(l) + k : effort_row(l) + (k - 5);
      if (!(l_[r] > -qp::kInfinity) && !(u_[r] < qp::kInfinity)) continue;
      qp::ShortRow& row = rows_[m];
      row.nnz = 0;
      row.key = r;
      for (int c = 3 * l; c < 3 * l + 3; ++c)  // the row's entries in this foot's columns
        for (int i = outer[c]; i < outer[c + 1]; ++i)
          if (inner[i] == r && val[i] != 0.0) {
            row.col[row.nnz] = col_[l] + (c - 3 * l);
            row.val[row.nnz++] = val[i];
          }
      ls_[m] = l_[r];
      us_[m] = u_[r];
      ++m;
    }
  }
  if (as_.solve(n, m, H_, g_, rows_, ls_, us_, settings_.active_set_iterations) != qp::ActiveSetStatus::solved) return false;
  const Eigen::VectorXd& x = as_.x();
  F_.setZero();
  for (int l = 0; l < kNumLegs; ++l)
    if (col_[l] >= 0) F_.segment<3>(3 * l) = x.segment<3>(col_[l]);
  as_.row_duals(m, ys_);
  y_.setZero();
  for (int k = 0; k < m; ++k) y_[rows_[k].key] = ys_[k];
  // The swing feet's rows (F = 0, the ADMM's layout) take their columns' gradient ∇ = (P F + q)_b,
  // so that duals() is a full KKT certificate: C_bᵀ y_b = −∇ with rows 0, 2 and 4 (f_x − μ f_z,
  // f_y − μ f_z, f_z).
  const Vec12 grad = Pd_ * F_ + Vec12(q_.head<12>());
  const double mu = settings_.mu;
  for (int l = 0; l < kNumLegs; ++l) {
    if (col_[l] >= 0) continue;
    const Vec3 gb = grad.segment<3>(3 * l);
    y_[force_row(l) + 0] = -gb.x();
    y_[force_row(l) + 2] = -gb.y();
    y_[force_row(l) + 4] = -gb.z() - mu * (gb.x() + gb.y());
  }
  return true;
}

bool StanceForceQp::solve_admm(const std::array<bool, kNumLegs>& stance) noexcept {
  double* v = P_.valuePtr();
  int idx = 0;
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i <= j; ++i) v[idx++] = Pd_(i, j);
  if (solver_.update_P_values(P_) != qp::UpdateStatus::ok || solver_.update_q(q_) != qp::UpdateStatus::ok ||
      solver_.update_bounds(l_, u_) != qp::UpdateStatus::ok ||
      (settings_.effort_limits && solver_.update_A_values(C_) != qp::UpdateStatus::ok))
    return false;
  // From the last usable solution (the active set's, when it solved the ticks before; the
  // solver's own iterate can be many ticks old).
  for (int i = 0; i < 12; ++i) x_warm_[i] = F_(i);
  if (solver_.warm_start(x_warm_, y_) != qp::UpdateStatus::ok) return false;
  const qp::Result& res = solver_.solve();
  if (res.status != qp::Status::solved && res.status != qp::Status::solved_inaccurate) return false;
  for (int i = 0; i < 12; ++i) F_(i) = res.x(i);
  for (int l = 0; l < kNumLegs; ++l)
    if (!stance[l]) F_.segment<3>(3 * l).setZero();
  y_ = res.y;
  return true;
}

ForceQpStatus StanceForceQp::solve(const std::array<bool, kNumLegs>& stance, const FootVecs& r,
                                 const Eigen::Matrix<double, 6, 1>& w) noexcept {
  A_ = build_wrench_matrix(r);
  Eigen::Matrix<double, 6, 1> S;
  S << settings_.force_weight, settings_.moment_weight;
  const Eigen::Matrix<double, 12, 6> AtS = A_.transpose() * S.asDiagonal();
  const double diag = settings_.regularization + settings_.smoothing;
  // P = AᵀSA + (α + β) I (+ 1e-9 I, as at setup), q = −AᵀS w − β F_prev.
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i <= j; ++i) Pd_(i, j) = Pd_(j, i) = AtS.row(i).dot(A_.col(j)) + (i == j ? diag + 1e-9 : 0.0);
  const Vec12 qv = -AtS * w - settings_.smoothing * F_;
  for (int i = 0; i < 12; ++i) q_(i) = qv(i);
  for (int l = 0; l < kNumLegs; ++l) {
    if (stance[l]) {
      l_.segment<5>(force_row(l)) << -qp::kInfinity, 0.0, -qp::kInfinity, 0.0, settings_.fz_min;
      u_.segment<5>(force_row(l)) << 0.0, qp::kInfinity, 0.0, qp::kInfinity, settings_.fz_max;
    } else {
      l_.segment<5>(force_row(l)).setZero();
      u_.segment<5>(force_row(l)).setZero();
    }
  }
  if (settings_.effort_limits) write_effort_rows(stance);
  // Non-finite data (a NaN lever arm, wrench or effort map) fails here, as the ADMM's updates
  // refuse it: the previous forces stay. (The active set would take NaN for a free side.)
  if (!Pd_.allFinite() || !q_.allFinite() || l_.hasNaN() || u_.hasNaN() ||
      !Eigen::Map<const Eigen::VectorXd>(C_.valuePtr(), C_.nonZeros()).allFinite())
    return ForceQpStatus::failed;
  if (settings_.active_set_iterations > 0) {
    if (solve_active_set(stance)) {
      by_active_set_ = true;
      return ForceQpStatus::solved;
    }
    ++fallbacks_;
  }
  const Input F_prev = F_;
  if (!solve_admm(stance)) {
    F_ = F_prev;
    return ForceQpStatus::failed;
  }
  by_active_set_ = false;
  return solver_.result().status == qp::Status::solved ? ForceQpStatus::solved : ForceQpStatus::inaccurate;
}

}  // namespace pinnpc::control
