#include "mpc/mpc.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "common/error.hpp"
#include "common/stopwatch.hpp"
#include "mpc/qp_log.hpp"

namespace pinnpc::mpc {

namespace {

using Triplet = Eigen::Triplet<double, int>;
using Clock = std::chrono::steady_clock;


// Index of entry (r, c) in the values of a compressed column-major matrix (it must exist).
int value_index(const qp::SparseMatrix& M, int r, int c) {
  const int* inner = M.innerIndexPtr();
  const int b = M.outerIndexPtr()[c], e = M.outerIndexPtr()[c + 1];
  const int* it = std::lower_bound(inner + b, inner + e, r);
  if (it == inner + e || *it != r) throw InputError("mpc", "pattern", "expected entry (" + std::to_string(r) + ", " +
                                                                          std::to_string(c) + ") in the QP matrix");
  return static_cast<int>(it - inner);
}

// The effort rows are written in units of the motor's limit: row (M F)_j / τ_max,j (1 for a free row).
double effort_scale(const LegEffortLimits& e, int q) {
  return e.tau_max[q] < qp::kInfinity ? 1.0 / e.tau_max[q] : 1.0;
}

}  // namespace

std::string_view mpc_status_name(MpcStatus s) {
  switch (s) {
    case MpcStatus::not_solved: return "not_solved";
    case MpcStatus::solved: return "solved";
    case MpcStatus::solved_inaccurate: return "solved_inaccurate";
    case MpcStatus::iteration_limit: return "iteration_limit";
    case MpcStatus::infeasible: return "infeasible";
    case MpcStatus::failed: return "failed";
    case MpcStatus::invalid_data: return "invalid_data";
    case MpcStatus::time_limit: return "time_limit";
  }
  return "unknown";
}

Mpc::Mpc(const MpcSettings& settings, std::shared_ptr<const Predictor> predictor)
    : settings_(settings), predictor_(std::move(predictor)) {
  settings_.validate();
  if (!predictor_) throw InputError("mpc", "predictor", "expected a predictor, got none");
  N_ = settings_.horizon;
  n_ = 24 * N_;
  E_ = std::min(settings_.effort_steps, N_);
  m_ = 44 * N_ + (settings_.state_bounds ? 12 * N_ : 0) + 12 * E_;
  structure_ = predictor_->structure();
  models_.assign(N_, AffineModel{});
  x_bar_.assign(N_, State::Zero());
  x_sol_.assign(N_ + 1, State::Zero());
  u_bar_.assign(N_, Input::Zero());
  u_sol_.assign(N_, Input::Zero());
  q_.setZero(n_);
  l_.setZero(m_);
  u_.setZero(m_);
  warm_x_.setZero(n_);
  warm_y_.setZero(m_);
  for (auto& x : data_.x_ref) x.setZero();  // (Eigen leaves fixed-size members uninitialized)
  for (auto& r : data_.r_c) r.setZero();
  for (auto& s : data_.stance) s.fill(true);
  data_.payload.setZero();
  build_pattern();
  if (settings_.qp_backend == QpBackend::condensed) condensed_.setup(settings_);
}

void Mpc::build_cost() {
  const int N = N_;
  const MpcSettings& s = settings_;

  // P (upper triangle): 2Q on every x_i; the Δu differences and α‖u‖² on the u_j.
  std::vector<Triplet> pt;
  for (int i = 1; i <= N; ++i)
    for (int c = 0; c < 12; ++c) pt.emplace_back(x_index(i) + c, x_index(i) + c, 2.0 * s.q_weights[c]);
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < 12; ++c) {
      const double r = s.r_weights[c % 3];
      const double diag = 2.0 * r * (j < N - 1 ? 2.0 : 1.0) + 2.0 * s.u_regularization + 2.0 * s.step_weight;
      pt.emplace_back(u_index(j) + c, u_index(j) + c, kForceUnitSquared * diag);
      if (j < N - 1) pt.emplace_back(u_index(j) + c, u_index(j + 1) + c, -2.0 * kForceUnitSquared * r);
    }
  P_.resize(n_, n_);
  P_.setFromTriplets(pt.begin(), pt.end());
  P_.makeCompressed();
}

void Mpc::build_constraints() {
  const int N = N_;
  const MpcSettings& s = settings_;

  // A: explicit entries for every structural non-zero (values are written per solve).
  for (int r = 0; r < 12; ++r)
    for (int c = 0; c < 12; ++c) {
      if (structure_.A(r, c)) a_entries_.emplace_back(r, c);
      if (structure_.B(r, c)) b_entries_.emplace_back(r, c);
    }
  std::vector<Triplet> at;
  for (int k = 0; k < N; ++k) {
    const int row = dynamics_row(k);
    for (int i = 0; i < 12; ++i) at.emplace_back(row + i, x_index(k + 1) + i, 1.0);
    if (k >= 1)
      for (const auto& [r, c] : a_entries_) at.emplace_back(row + r, x_index(k) + c, 0.0);
    for (const auto& [r, c] : b_entries_) at.emplace_back(row + r, u_index(k) + c, 0.0);
  }
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int row = force_row(k, leg);
      const int fx = u_index(k) + 3 * leg, fy = fx + 1, fz = fx + 2;
      at.emplace_back(row + 0, fx, 1.0);
      at.emplace_back(row + 0, fz, -s.mu);
      at.emplace_back(row + 1, fx, 1.0);
      at.emplace_back(row + 1, fz, s.mu);
      at.emplace_back(row + 2, fy, 1.0);
      at.emplace_back(row + 2, fz, -s.mu);
      at.emplace_back(row + 3, fy, 1.0);
      at.emplace_back(row + 3, fz, s.mu);
      at.emplace_back(row + 4, fz, 1.0);
    }
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < 12; ++c) {
      at.emplace_back(rate_row(j) + c, u_index(j) + c, 1.0);
      if (j >= 1) at.emplace_back(rate_row(j) + c, u_index(j - 1) + c, -1.0);
    }
  if (s.state_bounds)
    for (int i = 1; i <= N; ++i)
      for (int c = 0; c < 12; ++c) at.emplace_back(state_row(i) + c, x_index(i) + c, 1.0);
  for (int k = 0; k < E_; ++k)  // M_leg per foot and step: 3 rows × the foot's 3 force columns
      for (int leg = 0; leg < kNumLegs; ++leg)
        for (int j = 0; j < 3; ++j)
          for (int a = 0; a < 3; ++a) at.emplace_back(effort_row(k, leg) + j, u_index(k) + 3 * leg + a, 0.0);
  A_.resize(m_, n_);
  A_.setFromTriplets(at.begin(), at.end());
  A_.makeCompressed();
}

void Mpc::index_values() {
  const int N = N_;
  a_value_.clear();
  b_value_.clear();
  for (int k = 0; k < N; ++k) {
    const int row = dynamics_row(k);
    if (k >= 1)
      for (const auto& [r, c] : a_entries_) a_value_.push_back(value_index(A_, row + r, x_index(k) + c));
    for (const auto& [r, c] : b_entries_) b_value_.push_back(value_index(A_, row + r, u_index(k) + c));
  }
  effort_value_.clear();
  for (int k = 0; k < E_; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int j = 0; j < 3; ++j)
        for (int a = 0; a < 3; ++a)
          effort_value_.push_back(value_index(A_, effort_row(k, leg) + j, u_index(k) + 3 * leg + a));
}

void Mpc::build_pattern() {
  const int N = N_;
  const MpcSettings& s = settings_;
  build_cost();
  build_constraints();
  index_values();

  // Set up with the predictor's model of neutral data (all feet in stance under the base) so
  // that the first equilibration sees representative magnitudes; solve() rewrites everything.
  for (int k = 0; k < N; ++k) {
    for (int leg = 0; leg < kNumLegs; ++leg)
      data_.r_c[k].segment<3>(3 * leg) = Vec3((leg < 2 ? 0.3 : -0.3), (leg % 2 == 0 ? 0.2 : -0.2), -0.38);
  }
  for (int k = 0; k < N; ++k) predictor_->linearize(data_, k, s.dt, State::Zero(), Input::Zero(), models_[k]);
  fill_bounds_and_cost(State::Zero(), Input::Zero());
  write_model_values();
  write_effort_values();
  solver_.setup(P_, q_, A_, l_, u_, s.qp);
}

void Mpc::write_model_values() noexcept {
  double* v = A_.valuePtr();
  const int nA = static_cast<int>(a_entries_.size()), nB = static_cast<int>(b_entries_.size());
  for (int k = 0; k < N_; ++k) {
    const AffineModel& mk = models_[k];
    if (k >= 1)
      for (int e = 0; e < nA; ++e) v[a_value_[(k - 1) * nA + e]] = -mk.A(a_entries_[e].first, a_entries_[e].second);
    for (int e = 0; e < nB; ++e) v[b_value_[k * nB + e]] = -kForceUnit * mk.B(b_entries_[e].first, b_entries_[e].second);
  }
}

void Mpc::write_effort_values() noexcept {
  // Row j of leg l, step k: (M_l F_l)_j / τ_max,j = kForceUnit Σ_a M_l(j, a) ũ_a / τ_max,j (the
  // same maps every step).
  double* v = A_.valuePtr();
  int e = 0;
  for (int k = 0; k < E_; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Mat3& M = data_.efforts.M[leg];
      for (int j = 0; j < 3; ++j) {
        const double w = kForceUnit * effort_scale(data_.efforts, 3 * leg + j);
        for (int a = 0; a < 3; ++a) v[effort_value_[e++]] = w * M(j, a);
      }
    }
}

void Mpc::add_accel_disturbance(double dt) noexcept {
  // A constant acceleration g_d = [0; 0; d_v; d_ω] over a step of a model x⁺ = A x + …: with
  // A = I + A_c dt and A_c² = 0 its zero-order hold is (dt I + dt²/2 A_c) g_d = dt/2 (I + A) g_d.
  State g_d = State::Zero();
  for (int k = 0; k < N_; ++k) {
    g_d.tail<6>() = data_.accel_disturbance;
    if (k < data_.accel_residual_steps) g_d.tail<6>() += data_.accel_residual[k];
    State dc = g_d;
    dc.noalias() += models_[k].A * g_d;
    models_[k].c += (0.5 * dt) * dc;
  }
}

void Mpc::fill_bounds_and_cost(const State& x0, const Input& u_prev) noexcept {
  const int N = N_;
  const MpcSettings& s = settings_;
  constexpr double inf = qp::kInfinity;

  // Dynamics rows in deviations δx_i = x_i − x_ref,i:
  //   δx_{k+1} − A_k δx_k − B_k u_k = c_k + A_k x_ref,k − x_ref,k+1   (x_0 itself for k = 0).
  for (int k = 0; k < N; ++k) {
    State b = models_[k].c - data_.x_ref[k + 1];
    b.noalias() += models_[k].A * (k == 0 ? x0 : data_.x_ref[k]);
    l_.segment<12>(dynamics_row(k)) = b;
    u_.segment<12>(dynamics_row(k)) = b;
  }
  // Force rows: pyramid and normal-force bounds in stance, zero force in swing.
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int row = force_row(k, leg);
      if (data_.stance[k][leg]) {
        l_.segment<5>(row) << -inf, 0.0, -inf, 0.0, s.fz_min / kForceUnit;
        u_.segment<5>(row) << 0.0, inf, 0.0, inf, s.fz_max / kForceUnit;
      } else {
        l_.segment<5>(row).setZero();
        u_.segment<5>(row).setZero();
      }
    }
  // Rate rows: |Δu| ≤ du_max while the foot stays in stance, free across a switch.
  for (int j = 0; j < N; ++j)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool before = j == 0 ? (!first_solve_ && prev_stance_[leg]) : data_.stance[j - 1][leg];
      const bool bounded = before && data_.stance[j][leg];
      for (int a = 0; a < 3; ++a) {
        const int row = rate_row(j) + 3 * leg + a;
        const bool finite = bounded && std::isfinite(s.du_max[a]);
        const double shift = j == 0 ? u_prev[3 * leg + a] : 0.0;
        l_[row] = finite ? (shift - s.du_max[a]) / kForceUnit : -inf;
        u_[row] = finite ? (shift + s.du_max[a]) / kForceUnit : inf;
      }
    }
  // Effort rows: the motors' limits less the margin and τ0 in stance, ±(1 − ε) τ_max in swing.
  for (int k = 0; k < E_; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg)
      for (int j = 0; j < 3; ++j)
      {
        const int r = effort_row(k, leg) + j;
        effort_row_bounds(data_.efforts, s.effort_margin, leg, j, data_.stance[k][leg], l_[r], u_[r]);
        const double w = effort_scale(data_.efforts, 3 * leg + j);
        if (l_[r] > -inf) l_[r] *= w;
        if (u_[r] < inf) u_[r] *= w;
      }
  if (s.state_bounds)
    for (int i = 1; i <= N; ++i) {
      for (int c = 0; c < 12; ++c) {
        const double r = data_.x_ref[i][c];
        l_[state_row(i) + c] = s.x_min[c] <= -inf ? -inf : s.x_min[c] - r;
        u_[state_row(i) + c] = s.x_max[c] >= inf ? inf : s.x_max[c] - r;
      }
    }

  // Linear cost: −2 R u_prev on u_0 (the Δu_0 term) and the proximal term; the tracking cost ‖δx_i‖²_Q is
  // purely quadratic in the deviations.
  for (int leg = 0; leg < kNumLegs; ++leg)
    q_.segment<3>(u_index(0) + 3 * leg) = -2.0 * kForceUnit * s.r_weights.cwiseProduct(u_prev.segment<3>(3 * leg));
  // The proximal term β ‖u_j − ū_j‖² about the linearization inputs.
  if (s.step_weight > 0.0)
    for (int j = 0; j < N; ++j) {
      if (j > 0) q_.segment<12>(u_index(j)).setZero();
      q_.segment<12>(u_index(j)) -= 2.0 * kForceUnit * s.step_weight * u_bar_[j];
    }
}

MpcStatus Mpc::solve(const State& x0, const Input& u_prev) noexcept {
  const int N = N_;
  const double dt = settings_.dt;

  // Linearization points and the affine models.
  const auto t0 = Clock::now();
  times_ = MpcStepTimes{};
  x_bar_[0] = x0;
  for (int k = 1; k < N; ++k) x_bar_[k] = has_solution_ ? x_sol_[k] : data_.x_ref[k];
  for (int k = 0; k < N; ++k) u_bar_[k] = has_solution_ ? u_sol_[k] : u_prev;
  predictor_->linearize_horizon(data_, dt, std::span<const State>(x_bar_.data(), N),
                                std::span<const Input>(u_bar_.data(), N), std::span<AffineModel>(models_.data(), N));
  if ((data_.accel_disturbance.array() != 0.0).any() || data_.accel_residual_steps > 0) add_accel_disturbance(dt);
  times_.linearize_ms = ms_between(t0, Clock::now());
  if (recorder_) recorder_->add(*this, x0, u_prev, first_solve_);

  status_ = settings_.qp_backend == QpBackend::condensed ? solve_condensed(x0, u_prev) : solve_sparse(x0, u_prev);
  if (recorder_) recorder_->add_outcome(status_, times_.qp_iterations, ms_between(t0, Clock::now()));
  return status_;
}

MpcStatus Mpc::solve_condensed(const State& x0, const Input& u_prev) noexcept {
  CondensedInputs in;
  in.data = &data_;
  in.models = models_.data();
  in.u_bar = u_bar_.data();
  in.x0 = x0;
  in.u_prev = u_prev;
  in.prev_stance = prev_stance_;
  in.first = first_solve_;
  const CondensedResult& r = condensed_.solve(in, condensed_warm_ ? u_sol_.data() : nullptr);
  prev_stance_ = data_.stance[0];
  first_solve_ = false;
  times_.build_ms = r.build_ms;
  times_.qp_update_ms = r.factor_ms;
  times_.qp_solve_ms = r.solve_ms;
  times_.qp_iterations = r.iterations;
  times_.factorizations = r.factorizations;
  MpcStatus st = MpcStatus::failed;
  switch (r.status) {
    case CondensedStatus::solved: st = MpcStatus::solved; break;
    case CondensedStatus::solved_inaccurate: st = MpcStatus::solved_inaccurate; break;
    case CondensedStatus::max_iterations:
      st = settings_.accept_iteration_limit ? MpcStatus::iteration_limit : MpcStatus::failed;
      break;
    case CondensedStatus::invalid_data: st = MpcStatus::invalid_data; break;
    case CondensedStatus::non_convex: st = MpcStatus::failed; break;
    case CondensedStatus::time_limit: st = MpcStatus::time_limit; break;
  }
  if (!usable(st)) {
    condensed_.reset();
    condensed_warm_ = false;
    return st;
  }
  x_sol_[0] = x0;
  for (int i = 1; i <= N_; ++i) x_sol_[i] = data_.x_ref[i] + condensed_.deviation(i);
  for (int j = 0; j < N_; ++j) u_sol_[j] = condensed_.input(j);
  has_solution_ = true;
  condensed_warm_ = true;
  return st;
}

MpcStatus Mpc::solve_sparse(const State& x0, const Input& u_prev) noexcept {
  const int N = N_;
  const auto t1 = Clock::now();
  write_model_values();
  write_effort_values();
  fill_bounds_and_cost(x0, u_prev);
  times_.build_ms = ms_between(t1, Clock::now());

  if (solver_.update_bounds(l_, u_) != qp::UpdateStatus::ok || solver_.update_A_values(A_) != qp::UpdateStatus::ok ||
      solver_.update_q(q_) != qp::UpdateStatus::ok)
    return MpcStatus::invalid_data;
  if (first_solve_) {
    // Start on the reference (δx = 0) with the applied input held over the horizon.
    warm_x_.setZero();
    for (int j = 0; j < N; ++j) warm_x_.segment<12>(u_index(j)) = u_prev / kForceUnit;
    warm_y_.setZero();
    solver_.warm_start(warm_x_, warm_y_);
  }
  prev_stance_ = data_.stance[0];
  first_solve_ = false;

  const qp::Result& r = solver_.solve();
  times_.qp_update_ms = r.update_ms;
  times_.qp_solve_ms = r.solve_ms;
  times_.qp_iterations = r.iterations;
  times_.factorizations = r.factorizations;
  MpcStatus st = MpcStatus::failed;
  switch (r.status) {
    case qp::Status::solved: st = MpcStatus::solved; break;
    case qp::Status::solved_inaccurate: st = MpcStatus::solved_inaccurate; break;
    case qp::Status::max_iterations:
      st = settings_.accept_iteration_limit ? MpcStatus::iteration_limit : MpcStatus::failed;
      break;
    case qp::Status::primal_infeasible:
    case qp::Status::primal_infeasible_inaccurate: st = MpcStatus::infeasible; break;
    case qp::Status::time_limit: st = MpcStatus::time_limit; break;
    default: st = MpcStatus::failed; break;
  }
  if (!usable(st)) {
    // The iterates of an infeasible or failed solve are no starting point for the next one.
    solver_.cold_start();
    return st;
  }
  x_sol_[0] = x0;
  for (int i = 1; i <= N; ++i) x_sol_[i] = data_.x_ref[i] + r.x.segment<12>(x_index(i));
  for (int j = 0; j < N; ++j) u_sol_[j] = kForceUnit * r.x.segment<12>(u_index(j));
  has_solution_ = true;
  return st;
}

}  // namespace pinnpc::mpc
