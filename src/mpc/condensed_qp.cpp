#include "mpc/condensed_qp.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>

#include "common/stopwatch.hpp"
#include "qp/settings.hpp"

namespace pinnpc::mpc {

namespace {

using Clock = std::chrono::steady_clock;
constexpr double kInf = qp::kInfinity;
// Equilibration clips of src/qp (docs/qp.md "Scaling").
constexpr double kMinScaling = 1e-4, kMaxScaling = 1e4;
constexpr double kDivisionTol = 1e-10;
// Least slack and multiplier of the interior point's start (scaled units).
constexpr double kIpmStart = 0.01;

// A norm as the equilibration uses it: below kMinScaling counts as 1, then clipped.
double clip_norm(double v) {
  if (v < kMinScaling) return 1.0;
  return std::min(v, kMaxScaling);
}

bool is_finite_bound(double b) { return b > -kInf && b < kInf; }

}  // namespace

void CondensedQp::setup(const MpcSettings& settings) {
  s_ = settings;
  N_ = s_.horizon;
  E_ = std::min(s_.effort_steps, N_);
  n_max_ = 12 * N_;
  m_max_ = kNumLegs * N_ * 11;  // 5 force + 3 rate + 3 effort rows per stance foot and step
  G_.setZero(12 * N_, n_max_);
  W_.setZero(12 * N_, n_max_);
  H_.setZero(n_max_, n_max_);
  Hs_.setZero(n_max_, n_max_);
  K_.setZero(n_max_, n_max_);
  if (s_.condensed_active_set_iterations > 0) as_.setup(n_max_, 44 * N_ + 12 * E_);
  h_.setZero(12 * N_);
  w_.setZero(std::max(12 * N_, n_max_));
  ipm_.assign(m_max_, IpmRow{});
  for (VecX* v : {&rd_, &dx_, &g_, &qv_, &gs_, &D_, &col_norm_, &x_, &xt_, &rhs_, &v_}) v->setZero(n_max_);
  for (VecX* v : {&l_, &u_, &E_row_, &ls_, &us_, &z_, &zt_, &y_, &rho_, &rho_inv_, &yv_}) v->setZero(m_max_);
  rows_.assign(m_max_, Row{});
  rows_s_.assign(m_max_, Row{});
  y_slot_.setZero(44 * N_ + 12 * E_);
  u_out_.assign(N_, Input::Zero());
  dx_out_.assign(N_, State::Zero());
  reset();
}

void CondensedQp::reset() noexcept {
  y_slot_.setZero();
  as_.forget();
  have_duals_ = false;
  rho_base_ = s_.qp.rho;
}

void CondensedQp::build_prediction(const CondensedInputs& in) noexcept {
  const HorizonData& d = *in.data;
  nv_ = 0;
  for (int j = 0; j < N_; ++j) {
    step_col_[j] = nv_;
    for (int leg = 0; leg < kNumLegs; ++leg) {
      col_[j][leg] = d.stance[j][leg] ? nv_ : -1;
      if (d.stance[j][leg]) nv_ += 3;
    }
  }
  step_col_[N_] = nv_;
  // Row block i is δx_{i+1}: A_i × (block i − 1) on the columns of the steps before i, B̃_i on
  // step i's columns; h the free response.
  for (int i = 0; i < N_; ++i) {
    const AffineModel& mk = in.models[i];
    const int before = step_col_[i];
    if (i > 0 && before > 0)
      G_.block(12 * i, 0, 12, before).noalias() = mk.A * G_.block(12 * (i - 1), 0, 12, before);
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (col_[i][leg] >= 0) G_.block<12, 3>(12 * i, col_[i][leg]) = kForceUnit * mk.B.middleCols<3>(3 * leg);
    State b = mk.c - d.x_ref[i + 1];
    b.noalias() += mk.A * (i == 0 ? in.x0 : d.x_ref[i]);
    if (i == 0) h_.segment<12>(0) = b;
    else h_.segment<12>(12 * i).noalias() = mk.A * h_.segment<12>(12 * (i - 1)) + b;
  }
}

double CondensedQp::force_diagonal(int j, int a) const noexcept {
  const double r = s_.r_weights[a];
  return kForceUnitSquared * (2.0 * r * (j < N_ - 1 ? 2.0 : 1.0) + 2.0 * s_.u_regularization + 2.0 * s_.step_weight);
}

void CondensedQp::build_cost(const CondensedInputs& in) noexcept {
  // W = √(2Q̄) G, wh = √(2Q̄) h: H = Wᵀ W (+ P_vv), g = Wᵀ wh (+ q_v), obj_const = ½ ‖wh‖².
  const State sq = (2.0 * s_.q_weights).cwiseSqrt();
  for (int i = 0; i < N_; ++i) {
    const int cols = step_col_[i + 1];
    W_.block(12 * i, 0, 12, cols).noalias() = sq.asDiagonal() * G_.block(12 * i, 0, 12, cols);
    w_.segment<12>(12 * i) = sq.cwiseProduct(h_.segment<12>(12 * i));
  }
  obj_const_ = 0.5 * w_.head(12 * N_).squaredNorm();
  // Column block j (step j) is non-zero from row block j on: its rows of H up to its own
  // columns (the lower triangle with the diagonal block), and its entries of g.
  for (int j = 0; j < N_; ++j) {
    const int cj = step_col_[j], wj = step_col_[j + 1] - cj, r0 = 12 * j, nr = 12 * (N_ - j);
    if (wj == 0) continue;
    H_.block(cj, 0, wj, cj + wj).noalias() = W_.block(r0, cj, nr, wj).transpose() * W_.block(r0, 0, nr, cj + wj);
    g_.segment(cj, wj).noalias() = W_.block(r0, cj, nr, wj).transpose() * w_.segment(r0, nr);
  }
  for (int c = 0; c < nv_; ++c)
    for (int r = 0; r < c; ++r) H_(r, c) = H_(c, r);
  // The force block of the sparse QP: Δu differences, α‖u‖², the proximal term, −2R u_prev.
  const HorizonData& d = *in.data;
  for (int j = 0; j < N_; ++j)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (col_[j][leg] < 0) continue;
      for (int a = 0; a < 3; ++a) {
        const int i = col_[j][leg] + a;
        const double r = s_.r_weights[a];
        H_(i, i) += force_diagonal(j, a);
        if (j + 1 < N_ && d.stance[j + 1][leg]) {
          const int i2 = col_[j + 1][leg] + a;
          H_(i2, i) -= 2.0 * kForceUnitSquared * r;
          H_(i, i2) -= 2.0 * kForceUnitSquared * r;
        }
        qv_[i] = 0.0;
        if (j == 0) qv_[i] -= 2.0 * kForceUnit * r * in.u_prev[3 * leg + a];
        if (s_.step_weight > 0.0) qv_[i] -= 2.0 * kForceUnit * s_.step_weight * in.u_bar[j][3 * leg + a];
        g_[i] += qv_[i];
      }
    }
}

void CondensedQp::add_row(int slot, double lo, double hi, int c0, double v0, int c1, double v1, int c2,
                          double v2) noexcept {
  Row& r = rows_[m_];
  r.key = slot;
  r.nnz = 0;
  for (const auto& [c, v] : {std::pair{c0, v0}, std::pair{c1, v1}, std::pair{c2, v2}})
    if (c >= 0) {
      r.col[r.nnz] = c;
      r.val[r.nnz++] = v;
    }
  l_[m_] = lo;
  u_[m_] = hi;
  ++m_;
}

void CondensedQp::build_rows(const CondensedInputs& in) noexcept {
  const HorizonData& d = *in.data;
  const int N = N_;
  const double mu = s_.mu;
  m_ = 0;
  for (int k = 0; k < N; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int c = col_[k][leg];
      if (c < 0) continue;
      const int slot = 12 * N + 20 * k + 5 * leg;
      add_row(slot + 0, -kInf, 0.0, c, 1.0, c + 2, -mu);
      add_row(slot + 1, 0.0, kInf, c, 1.0, c + 2, mu);
      add_row(slot + 2, -kInf, 0.0, c + 1, 1.0, c + 2, -mu);
      add_row(slot + 3, 0.0, kInf, c + 1, 1.0, c + 2, mu);
      add_row(slot + 4, s_.fz_min / kForceUnit, s_.fz_max / kForceUnit, c + 2, 1.0);
    }
  for (int j = 0; j < N; ++j)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool before = j == 0 ? (!in.first && in.prev_stance[leg]) : d.stance[j - 1][leg];
      if (!before || col_[j][leg] < 0) continue;
      for (int a = 0; a < 3; ++a) {
        if (!std::isfinite(s_.du_max[a])) continue;
        const int slot = 32 * N + 12 * j + 3 * leg + a, c = col_[j][leg] + a;
        const double du = s_.du_max[a] / kForceUnit;
        if (j == 0) {
          const double shift = in.u_prev[3 * leg + a] / kForceUnit;
          add_row(slot, shift - du, shift + du, c, 1.0);
        } else {
          add_row(slot, -du, du, c, 1.0, col_[j - 1][leg] + a, -1.0);
        }
      }
    }
  for (int k = 0; k < E_; ++k)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int c = col_[k][leg];
      if (c < 0) continue;
      for (int jj = 0; jj < 3; ++jj) {
        const double lim = d.efforts.tau_max[3 * leg + jj];
        if (!(lim < kInf)) continue;
        double lo = 0.0, hi = 0.0;
        effort_row_bounds(d.efforts, s_.effort_margin, leg, jj, true, lo, hi);
        const double w = kForceUnit / lim;
        const Mat3& M = d.efforts.M[leg];
        add_row(44 * N + 12 * k + 3 * leg + jj, lo / lim, hi / lim, c, w * M(jj, 0), c + 1, w * M(jj, 1), c + 2,
                w * M(jj, 2));
      }
    }
}

void CondensedQp::equilibrate() noexcept {
  const int n = nv_, m = m_;
  auto Hs = Hs_.topLeftCorner(n, n);
  Hs = H_.topLeftCorner(n, n);
  gs_.head(n) = g_.head(n);
  for (int r = 0; r < m; ++r) rows_s_[r] = rows_[r];
  D_.head(n).setOnes();
  E_row_.head(m).setOnes();
  c_ = 1.0;
  for (int pass = 0; pass < s_.qp.scaling; ++pass) {
    // Column norms of [H; C] and row norms of C → d = 1/√‖·‖, e = 1/√‖·‖.
    col_norm_.head(n) = Hs.cwiseAbs().colwise().maxCoeff().transpose();
    for (int r = 0; r < m; ++r) {
      const Row& row = rows_s_[r];
      double rn = 0.0;
      for (int e = 0; e < row.nnz; ++e) {
        const double a = std::abs(row.val[e]);
        rn = std::max(rn, a);
        col_norm_[row.col[e]] = std::max(col_norm_[row.col[e]], a);
      }
      E_row_[r] /= std::sqrt(clip_norm(rn));
      zt_[r] = 1.0 / std::sqrt(clip_norm(rn));  // this pass's row factor
    }
    for (int c = 0; c < n; ++c) {
      xt_[c] = 1.0 / std::sqrt(clip_norm(col_norm_[c]));  // this pass's column factor
      D_[c] *= xt_[c];
    }
    Hs.array().colwise() *= xt_.head(n).array();
    Hs.array().rowwise() *= xt_.head(n).transpose().array();
    gs_.head(n).array() *= xt_.head(n).array();
    for (int r = 0; r < m; ++r) {
      Row& row = rows_s_[r];
      for (int e = 0; e < row.nnz; ++e) row.val[e] *= zt_[r] * xt_[row.col[e]];
    }
    // Cost scaling: 1 / max(mean column norm of Ĥ, ‖ĝ‖∞), clipped.
    const double mean_col = n > 0 ? Hs.cwiseAbs().colwise().maxCoeff().mean() : 0.0;
    const double gamma = 1.0 / clip_norm(std::max(mean_col, n > 0 ? gs_.head(n).cwiseAbs().maxCoeff() : 0.0));
    Hs *= gamma;
    gs_.head(n) *= gamma;
    c_ *= gamma;
  }
  for (int r = 0; r < m; ++r) {
    ls_[r] = is_finite_bound(l_[r]) ? E_row_[r] * l_[r] : l_[r];
    us_[r] = is_finite_bound(u_[r]) ? E_row_[r] * u_[r] : u_[r];
  }
}

bool CondensedQp::factor() noexcept {
  const int n = nv_;
  for (int r = 0; r < m_; ++r) {
    rho_[r] = us_[r] - ls_[r] < 1e-4 ? s_.qp.rho_eq_over_rho_ineq * rho_base_ : rho_base_;
    rho_inv_[r] = 1.0 / rho_[r];
  }
  auto K = K_.topLeftCorner(n, n);
  K = Hs_.topLeftCorner(n, n);
  K.diagonal().array() += s_.qp.sigma;
  for (int r = 0; r < m_; ++r) {
    const Row& row = rows_s_[r];
    for (int a = 0; a < row.nnz; ++a)
      for (int b = 0; b < row.nnz; ++b) K(row.col[a], row.col[b]) += rho_[r] * row.val[a] * row.val[b];
  }
  Eigen::Ref<Eigen::MatrixXd> ref(K);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
  ++result_.factorizations;
  return llt.info() == Eigen::Success;
}

void CondensedQp::warm(const CondensedInputs& in, const Input* u_warm) noexcept {
  for (int j = 0; j < N_; ++j)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const int c = col_[j][leg];
      if (c < 0) continue;
      const Vec3 f = u_warm ? Vec3(u_warm[j].segment<3>(3 * leg)) : Vec3(in.u_prev.segment<3>(3 * leg));
      x_.segment<3>(c) = (f / kForceUnit).cwiseQuotient(D_.segment<3>(c));
    }
  for (int r = 0; r < m_; ++r) {
    const Row& row = rows_s_[r];
    double z = 0.0;
    for (int e = 0; e < row.nnz; ++e) z += row.val[e] * x_[row.col[e]];
    z_[r] = z;
    y_[r] = have_duals_ ? c_ * y_slot_[row.key] / E_row_[r] : 0.0;
  }
}

void CondensedQp::iterate() noexcept {
  const int n = nv_, m = m_;
  const double sigma = s_.qp.sigma, alpha = s_.qp.alpha;
  rhs_.head(n) = sigma * x_.head(n) - gs_.head(n);
  for (int r = 0; r < m; ++r) {
    const Row& row = rows_s_[r];
    const double w = rho_[r] * z_[r] - y_[r];
    for (int e = 0; e < row.nnz; ++e) rhs_[row.col[e]] += row.val[e] * w;
  }
  const auto L = K_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  L.solveInPlace(rhs_.head(n));
  L.adjoint().solveInPlace(rhs_.head(n));
  x_.head(n) = alpha * rhs_.head(n) + (1.0 - alpha) * x_.head(n);
  for (int r = 0; r < m; ++r) {
    const Row& row = rows_s_[r];
    double zt = 0.0;
    for (int e = 0; e < row.nnz; ++e) zt += row.val[e] * rhs_[row.col[e]];
    const double zr = alpha * zt + (1.0 - alpha) * z_[r];
    const double zn = std::clamp(zr + rho_inv_[r] * y_[r], ls_[r], us_[r]);
    y_[r] += rho_[r] * (zr - zn);
    z_[r] = zn;
  }
}

bool CondensedQp::converged(double tol_scale) noexcept {
  const int n = nv_, m = m_;
  const double eps_abs = s_.qp.eps_abs, eps_rel = s_.qp.eps_rel;
  // Primal: C v − z (unscaled: ÷ E), dual: H v + g + Cᵀ y (unscaled: ÷ c D).
  double rp = 0.0, ncx = 0.0, nz = 0.0, rp_s = 0.0, ncx_s = 0.0, nz_s = 0.0, support = 0.0;
  xt_.head(n).setZero();  // Ĉᵀ ŷ
  for (int r = 0; r < m; ++r) {
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) {
      cx += row.val[e] * x_[row.col[e]];
      xt_[row.col[e]] += row.val[e] * y_[r];
    }
    rp_s = std::max(rp_s, std::abs(cx - z_[r]));
    ncx_s = std::max(ncx_s, std::abs(cx));
    nz_s = std::max(nz_s, std::abs(z_[r]));
    const double ei = 1.0 / E_row_[r];
    rp = std::max(rp, ei * std::abs(cx - z_[r]));
    ncx = std::max(ncx, ei * std::abs(cx));
    nz = std::max(nz, ei * std::abs(z_[r]));
    const double yr = y_[r] * E_row_[r] / c_;
    if (yr > 0.0 && us_[r] < kInf) support += u_[r] * yr;
    if (yr < 0.0 && ls_[r] > -kInf) support += l_[r] * yr;
  }
  w_.head(n).noalias() = Hs_.topLeftCorner(n, n) * x_.head(n);
  double rd = 0.0, nhx = 0.0, naty = 0.0, ng = 0.0, rd_s = 0.0, nhx_s = 0.0, naty_s = 0.0, ng_s = 0.0;
  double xhx = 0.0, gx = 0.0;
  for (int c = 0; c < n; ++c) {
    const double f = 1.0 / (c_ * D_[c]);
    const double r = w_[c] + gs_[c] + xt_[c];
    rd_s = std::max(rd_s, std::abs(r));
    nhx_s = std::max(nhx_s, std::abs(w_[c]));
    naty_s = std::max(naty_s, std::abs(xt_[c]));
    ng_s = std::max(ng_s, std::abs(gs_[c]));
    rd = std::max(rd, f * std::abs(r));
    nhx = std::max(nhx, f * std::abs(w_[c]));
    naty = std::max(naty, f * std::abs(xt_[c]));
    ng = std::max(ng, f * std::abs(gs_[c]));
    xhx += x_[c] * w_[c] / c_;
    gx += x_[c] * gs_[c] / c_;
  }
  rp_s_ = rp_s;
  np_s_ = std::max(ncx_s, nz_s);
  rd_s_ = rd_s;
  nd_s_ = std::max({nhx_s, naty_s, ng_s});
  result_.prim_res = rp;
  result_.dual_res = rd;
  const double eps_p = eps_abs + eps_rel * std::max(ncx, nz);
  // The dual tolerance on the sparse QP's scales (docs/mpc.md "The condensed backend"): its
  // ‖P z‖ = max(‖2Q̄ δx‖, ‖P_vv v‖), ‖q‖ = ‖q_v‖ and ‖Cᵀ y‖, not the condensed H v and g, whose
  // entries carry the free response h (the fall of the body over the horizon) and cancel.
  // Likewise the duality gap's: the sparse QP's zᵀ P z and qᵀ z at the same point.
  (void)nhx;
  (void)ng;
  const SparseScales sc = sparse_scales();
  const double eps_d = eps_abs + eps_rel * std::max({sc.pz_inf, sc.q_inf, naty});
  const double gap = std::abs(xhx + gx + support);
  const double eps_g = eps_abs + eps_rel * std::max({std::abs(sc.zPz), std::abs(sc.qz), std::abs(support)});
  return rp <= tol_scale * eps_p && rd <= tol_scale * eps_d && (!s_.qp.check_dualgap || gap <= tol_scale * eps_g);
}

CondensedQp::SparseScales CondensedQp::sparse_scales() noexcept {
  const int n = nv_;
  v_.head(n) = D_.head(n).cwiseProduct(x_.head(n));
  const State q2 = 2.0 * s_.q_weights;
  SparseScales sc;
  double& scale = sc.pz_inf;
  sc.q_inf = n > 0 ? qv_.head(n).cwiseAbs().maxCoeff() : 0.0;
  sc.qz = qv_.head(n).dot(v_.head(n));
  for (int i = 1; i <= N_; ++i) {
    State dx = h_.segment<12>(12 * (i - 1));
    const int cols = step_col_[i];
    if (cols > 0) dx.noalias() += G_.block(12 * (i - 1), 0, 12, cols) * v_.head(cols);
    scale = std::max(scale, q2.cwiseProduct(dx).cwiseAbs().maxCoeff());
    sc.zPz += dx.dot(q2.cwiseProduct(dx));
  }
  // P_vv v: the force block's diagonal and the couplings of consecutive stance steps.
  for (int j = 0; j < N_; ++j)
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (col_[j][leg] < 0) continue;
      for (int a = 0; a < 3; ++a) {
        const int i = col_[j][leg] + a;
        const double r = s_.r_weights[a];
        double pv = force_diagonal(j, a) * v_[i];
        if (j > 0 && col_[j - 1][leg] >= 0) pv -= 2.0 * kForceUnitSquared * r * v_[col_[j - 1][leg] + a];
        if (j + 1 < N_ && col_[j + 1][leg] >= 0) pv -= 2.0 * kForceUnitSquared * r * v_[col_[j + 1][leg] + a];
        scale = std::max(scale, std::abs(pv));
        sc.zPz += v_[i] * pv;
      }
    }
  return sc;
}

void CondensedQp::update_rho() noexcept {
  const double ratio = (rp_s_ / (np_s_ + kDivisionTol)) / (rd_s_ / (nd_s_ + kDivisionTol) + kDivisionTol);
  const double rho_new = std::clamp(rho_base_ * std::sqrt(ratio), s_.qp.rho_min, s_.qp.rho_max);
  const double tol = s_.qp.adaptive_rho_tolerance;
  if (rho_new > tol * rho_base_ || rho_new < rho_base_ / tol) {
    rho_base_ = rho_new;
    factor();
  }
}

void CondensedQp::ipm_direction(bool affine, double sigma_mu) noexcept {
  // K Δx = −r_d − Σ_i A_iᵀ (W_i r_p,i − r_c,i / s_i), A_u = c_r, A_l = −c_r, W = λ/s, with
  // r_c = s∘λ (affine) or s∘λ + Δs_aff∘Δλ_aff − σμ (corrector); then Δλ, Δs per side.
  const int n = nv_, m = m_;
  dx_.head(n) = -rd_.head(n);
  for (int r = 0; r < m; ++r) {
    IpmRow& q = ipm_[r];
    double t = 0.0;
    if (q.up) {
      const double rc = q.su * q.lu + (affine ? 0.0 : q.cor_u - sigma_mu);
      t += (q.lu / q.su) * q.rpu - rc / q.su;
    }
    if (q.lo) {
      const double rc = q.sl * q.ll + (affine ? 0.0 : q.cor_l - sigma_mu);
      t -= (q.ll / q.sl) * q.rpl - rc / q.sl;
    }
    const Row& row = rows_s_[r];
    for (int e = 0; e < row.nnz; ++e) dx_[row.col[e]] -= row.val[e] * t;
  }
  const auto L = K_.topLeftCorner(n, n).triangularView<Eigen::Lower>();
  L.solveInPlace(dx_.head(n));
  L.adjoint().solveInPlace(dx_.head(n));
  for (int r = 0; r < m; ++r) {
    IpmRow& q = ipm_[r];
    const Row& row = rows_s_[r];
    double cdx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cdx += row.val[e] * dx_[row.col[e]];
    if (q.up) {
      const double rc = q.su * q.lu + (affine ? 0.0 : q.cor_u - sigma_mu);
      q.dlu = (q.lu / q.su) * (cdx + q.rpu) - rc / q.su;
      q.dsu = -(rc + q.su * q.dlu) / q.lu;
    }
    if (q.lo) {
      const double rc = q.sl * q.ll + (affine ? 0.0 : q.cor_l - sigma_mu);
      q.dll = (q.ll / q.sl) * (-cdx + q.rpl) - rc / q.sl;
      q.dsl = -(rc + q.sl * q.dll) / q.ll;
    }
  }
}

double CondensedQp::ipm_step() const noexcept {
  double a = 1.0;
  const auto limit = [&a](double v, double dv) {
    if (dv < 0.0) a = std::min(a, -v / dv);
  };
  for (int r = 0; r < m_; ++r) {
    const IpmRow& q = ipm_[r];
    if (q.up) {
      limit(q.su, q.dsu);
      limit(q.lu, q.dlu);
    }
    if (q.lo) {
      limit(q.sl, q.dsl);
      limit(q.ll, q.dll);
    }
  }
  return a;
}

void CondensedQp::ipm_start() noexcept {
  // Start at the ADMM iterate: slacks of its point (at least 0.1 in the scaled units), the
  // multipliers of its duals (at least 0.1).
  const int m = m_;
  ipm_pairs_ = 0;
  for (int r = 0; r < m; ++r) {
    IpmRow& q = ipm_[r];
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    q.up = us_[r] < kInf;
    q.lo = ls_[r] > -kInf;
    q.su = q.up ? std::max(us_[r] - cx, kIpmStart) : 0.0;
    q.sl = q.lo ? std::max(cx - ls_[r], kIpmStart) : 0.0;
    q.lu = q.up ? std::max(y_[r], kIpmStart) : 0.0;
    q.ll = q.lo ? std::max(-y_[r], kIpmStart) : 0.0;
    ipm_pairs_ += (q.up ? 1 : 0) + (q.lo ? 1 : 0);
  }
}

bool CondensedQp::ipm_factor(double& mu) noexcept {
  // Residuals r_d = Ĥ x + ĝ + Ĉᵀ (λ_u − λ_l) and r_p per side, μ, and K = Ĥ + σI + Ĉᵀ W Ĉ factored.
  const int n = nv_, m = m_;
  rd_.head(n).noalias() = Hs_.topLeftCorner(n, n) * x_.head(n);
  rd_.head(n) += gs_.head(n);
  mu = 0.0;
  auto K = K_.topLeftCorner(n, n);
  K = Hs_.topLeftCorner(n, n);
  K.diagonal().array() += s_.qp.sigma;
  for (int r = 0; r < m; ++r) {
    IpmRow& q = ipm_[r];
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    for (int e = 0; e < row.nnz; ++e) rd_[row.col[e]] += row.val[e] * (q.lu - q.ll);
    double w = 0.0;
    if (q.up) {
      q.rpu = cx + q.su - us_[r];
      mu += q.su * q.lu;
      w += q.lu / q.su;
    }
    if (q.lo) {
      q.rpl = -cx + q.sl + ls_[r];
      mu += q.sl * q.ll;
      w += q.ll / q.sl;
    }
    for (int a = 0; a < row.nnz; ++a)
      for (int b = 0; b < row.nnz; ++b) K(row.col[a], row.col[b]) += w * row.val[a] * row.val[b];
  }
  mu /= std::max(1, ipm_pairs_);
  Eigen::Ref<Eigen::MatrixXd> ref(K);
  Eigen::LLT<Eigen::Ref<Eigen::MatrixXd>> llt(ref);
  ++result_.factorizations;
  return llt.info() == Eigen::Success;
}

bool CondensedQp::out_of_time() noexcept {
  const double limit = s_.qp.time_limit;
  if (limit > 0.0 && std::chrono::duration<double>(Clock::now() - solve_start_).count() >= limit) time_out_ = true;
  return time_out_;
}

bool CondensedQp::interior_point(int max_iter) noexcept {
  const int n = nv_, m = m_;
  ipm_start();
  for (int it = 0; it < max_iter; ++it) {
    if (out_of_time()) return false;
    double mu = 0.0;
    if (!ipm_factor(mu)) return false;
    // Predictor (affine), Mehrotra's centring σ = (μ_aff / μ)³, corrector.
    ipm_direction(true, 0.0);
    const double a_aff = ipm_step();
    double mu_aff = 0.0;
    for (int r = 0; r < m; ++r) {
      IpmRow& q = ipm_[r];
      if (q.up) {
        mu_aff += (q.su + a_aff * q.dsu) * (q.lu + a_aff * q.dlu);
        q.cor_u = q.dsu * q.dlu;
      }
      if (q.lo) {
        mu_aff += (q.sl + a_aff * q.dsl) * (q.ll + a_aff * q.dll);
        q.cor_l = q.dsl * q.dll;
      }
    }
    mu_aff /= std::max(1, ipm_pairs_);
    const double sigma = mu > 0.0 ? std::pow(mu_aff / mu, 3.0) : 0.0;
    ipm_direction(false, sigma * mu);
    const double a = std::min(1.0, 0.99 * ipm_step());
    x_.head(n) += a * dx_.head(n);
    for (int r = 0; r < m; ++r) {
      IpmRow& q = ipm_[r];
      if (q.up) {
        q.su += a * q.dsu;
        q.lu += a * q.dlu;
      }
      if (q.lo) {
        q.sl += a * q.dsl;
        q.ll += a * q.dll;
      }
      const Row& row = rows_s_[r];
      double cx = 0.0;
      for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
      z_[r] = std::clamp(cx, ls_[r], us_[r]);
      y_[r] = q.lu - q.ll;
    }
    ++result_.ipm_iterations;
    if (converged(1.0)) return true;
  }
  return false;
}

void CondensedQp::finish() noexcept {
  const int n = nv_;
  v_.head(n) = D_.head(n).cwiseProduct(x_.head(n));
  for (int r = 0; r < m_; ++r) yv_[r] = y_[r] * E_row_[r] / c_;
  for (int j = 0; j < N_; ++j) {
    u_out_[j].setZero();
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (col_[j][leg] >= 0) u_out_[j].segment<3>(3 * leg) = kForceUnit * v_.segment<3>(col_[j][leg]);
  }
  for (int i = 1; i <= N_; ++i) {
    dx_out_[i - 1] = h_.segment<12>(12 * (i - 1));
    const int cols = step_col_[i];
    if (cols > 0) dx_out_[i - 1].noalias() += G_.block(12 * (i - 1), 0, 12, cols) * v_.head(cols);
  }
  w_.head(n).noalias() = H_.topLeftCorner(n, n) * v_.head(n);
  result_.objective = 0.5 * v_.head(n).dot(w_.head(n)) + g_.head(n).dot(v_.head(n)) + obj_const_;
}

bool CondensedQp::active_set(int max_iter) noexcept {
  const int n = nv_, m = m_;
  const qp::ActiveSetStatus st = as_.solve(n, m, Hs_, gs_, rows_s_, ls_, us_, max_iter, s_.qp.time_limit, solve_start_);
  result_.factorizations += as_.factorizations();
  result_.active_set_iterations = as_.iterations();
  result_.active_set_warm = as_.warm() ? 1 : 0;
  if (st == qp::ActiveSetStatus::time_limit) {
    time_out_ = true;
    x_.head(n) = as_.x().head(n);  // the partial iterate, which finish() reports (as before the extraction)
  }
  if (st != qp::ActiveSetStatus::solved) return false;
  // x̂, the duals and z in the ADMM's convention.
  x_.head(n) = as_.x().head(n);
  as_.row_duals(m, y_);
  for (int r = 0; r < m; ++r) {
    const Row& row = rows_s_[r];
    double cx = 0.0;
    for (int e = 0; e < row.nnz; ++e) cx += row.val[e] * x_[row.col[e]];
    z_[r] = std::clamp(cx, ls_[r], us_[r]);
  }
  return true;
}

const CondensedResult& CondensedQp::solve(const CondensedInputs& in, const Input* u_warm) noexcept {
  const auto t0 = Clock::now();
  solve_start_ = t0;
  time_out_ = false;
  result_ = CondensedResult{};
  build_prediction(in);
  build_cost(in);
  build_rows(in);
  result_.num_variables = nv_;
  result_.num_rows = m_;
  if (!H_.topLeftCorner(nv_, nv_).allFinite() || !g_.head(nv_).allFinite() || !h_.allFinite() ||
      l_.head(m_).hasNaN() || u_.head(m_).hasNaN()) {
    result_.status = CondensedStatus::invalid_data;
    return result_;
  }
  equilibrate();
  const auto t1 = Clock::now();
  result_.build_ms = ms_between(t0, t1);
  if (s_.condensed_active_set_iterations > 0) {
    if (active_set(s_.condensed_active_set_iterations)) {
      result_.factor_ms = 0.0;  // its Cholesky and J = L⁻ᵀ are in solve_ms
      result_.iterations = result_.active_set_iterations;
      result_.status = converged(1.0) ? CondensedStatus::solved
                       : converged(10.0) ? CondensedStatus::solved_inaccurate
                                         : CondensedStatus::max_iterations;
      return finish_solve(t1);
    }
    if (time_out_) {
      // No solution to keep: the next solve starts cold (ADMM duals and active set forgotten).
      result_.status = CondensedStatus::time_limit;
      finish();
      reset();
      result_.solve_ms = ms_between(t1, Clock::now());
      return result_;
    }
    result_.active_set_fallback = true;
  }
  if (!factor()) {
    result_.status = CondensedStatus::non_convex;
    return result_;
  }
  const auto t2 = Clock::now();
  result_.factor_ms = ms_between(t1, t2);
  warm(in, u_warm);

  const qp::Settings& q = s_.qp;
  bool solved = false;
  int it = 0;
  const int admm_budget = s_.condensed_ipm_iterations > 0 ? std::min(q.max_iter, s_.condensed_admm_iterations) : q.max_iter;
  while (it < admm_budget) {
    iterate();
    ++it;
    if (out_of_time()) break;
    const bool check = q.check_termination > 0 && it % q.check_termination == 0 && it >= q.check_termination_from;
    const bool adapt = q.adaptive_rho && it % q.adaptive_rho_interval == 0;
    if (!check && !adapt) continue;
    if (converged(1.0) && check) {
      solved = true;
      break;
    }
    if (adapt) update_rho();
  }
  // ADMM's budget spent (the hard QPs of contact switches and pushes): the interior point
  // from its iterate, whose iteration count does not grow with the QP's difficulty.
  if (!solved && !time_out_ && s_.condensed_ipm_iterations > 0) solved = interior_point(s_.condensed_ipm_iterations);
  result_.iterations = it + result_.ipm_iterations + result_.active_set_iterations;
  if (solved) result_.status = CondensedStatus::solved;
  else if (converged(10.0)) result_.status = CondensedStatus::solved_inaccurate;
  else result_.status = time_out_ ? CondensedStatus::time_limit : CondensedStatus::max_iterations;
  return finish_solve(t2);
}

const CondensedResult& CondensedQp::finish_solve(Clock::time_point t_solve) noexcept {
  finish();
  y_slot_.setZero();
  for (int r = 0; r < m_; ++r) y_slot_[rows_[r].key] = yv_[r];
  have_duals_ = true;
  result_.solve_ms = ms_between(t_solve, Clock::now());
  return result_;
}

double CondensedQp::kkt_primal() const noexcept {
  double worst = 0.0;
  for (int r = 0; r < m_; ++r) {
    const Row& row = rows_[r];
    double cv = 0.0;
    for (int e = 0; e < row.nnz; ++e) cv += row.val[e] * v_[row.col[e]];
    worst = std::max({worst, l_[r] - cv, cv - u_[r]});
  }
  return worst;
}

double CondensedQp::kkt_dual() const noexcept {
  VecX r = H_.topLeftCorner(nv_, nv_) * v_.head(nv_) + g_.head(nv_);
  for (int i = 0; i < m_; ++i) {
    const Row& row = rows_[i];
    for (int e = 0; e < row.nnz; ++e) r[row.col[e]] += row.val[e] * yv_[i];
  }
  return nv_ > 0 ? r.cwiseAbs().maxCoeff() : 0.0;
}

double CondensedQp::kkt_complementarity() const noexcept {
  double worst = 0.0;
  for (int r = 0; r < m_; ++r) {
    const Row& row = rows_[r];
    double cv = 0.0;
    for (int e = 0; e < row.nnz; ++e) cv += row.val[e] * v_[row.col[e]];
    // A dual of a bound that is infinite must be zero: count |y| itself.
    if (yv_[r] > 0.0) worst = std::max(worst, yv_[r] * (u_[r] < kInf ? std::abs(u_[r] - cv) : 1.0));
    if (yv_[r] < 0.0) worst = std::max(worst, -yv_[r] * (l_[r] > -kInf ? std::abs(cv - l_[r]) : 1.0));
  }
  return worst;
}

}  // namespace pinnpc::mpc
