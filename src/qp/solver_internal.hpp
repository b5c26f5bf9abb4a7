#pragma once
// Internal to src/qp (solver.hpp does not include it; nothing outside src/qp does): the
// constants and the dense and sparse kernels that the Solver's source files share, each
// defined once here. solver.hpp's private section names the file that defines each member.
//
// Kernels take CSC arrays (column pointers, row indices, values) and Eigen vectors sized by the
// caller; they write only their `out` argument, allocate nothing and never throw.
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "qp/settings.hpp"

namespace pinnpc::qp::internal {

using Clock = std::chrono::steady_clock;
constexpr double kMinScaling = 1e-4;   // equilibration factors are kept in [1e-4, 1e4]
constexpr double kMaxScaling = 1e4;
constexpr double kInfThreshold = kInfinity * kMinScaling;  // a scaled bound beyond it is infinite

inline double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

inline bool all_finite(const double* v, Eigen::Index n) {
  for (Eigen::Index k = 0; k < n; ++k)
    if (!std::isfinite(v[k])) return false;
  return true;
}

// out = clamp(v, −kInfinity, kInfinity) (infinite bounds as OSQP's ±1e30).
inline void clamp_infinity(const Eigen::VectorXd& v, Eigen::VectorXd& out) {
  for (Eigen::Index i = 0; i < v.size(); ++i) out[i] = std::clamp(v[i], -kInfinity, kInfinity);
}

inline double norm_inf(const Eigen::VectorXd& v) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) r = std::max(r, std::abs(v[i]));
  return r;
}

// ‖diag(s) v‖∞.
inline double scaled_norm_inf(const Eigen::VectorXd& s, const Eigen::VectorXd& v) {
  double r = 0.0;
  for (Eigen::Index i = 0; i < v.size(); ++i) r = std::max(r, std::abs(s[i] * v[i]));
  return r;
}

// aᵀb, summed in index order.
inline double dot(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double s = 0.0;
  for (Eigen::Index i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// out = A x for A in CSC (m rows).
inline void csc_mul(const std::vector<int>& Ap, const std::vector<int>& Ai, const std::vector<double>& Ax,
                    const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  out.setZero();
  const int n = static_cast<int>(Ap.size()) - 1;
  double* o = out.data();
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    if (xj == 0.0) continue;
    for (int p = Ap[j]; p < Ap[j + 1]; ++p) o[Ai[p]] += Ax[p] * xj;
  }
}

// out = Aᵀ y for A in CSC.
inline void csc_tmul(const std::vector<int>& Ap, const std::vector<int>& Ai, const std::vector<double>& Ax,
                     const Eigen::VectorXd& y, Eigen::VectorXd& out) {
  const int n = static_cast<int>(Ap.size()) - 1;
  for (int j = 0; j < n; ++j) {
    double s = 0.0;
    for (int p = Ap[j]; p < Ap[j + 1]; ++p) s += Ax[p] * y[Ai[p]];
    out[j] = s;
  }
}

// out = P x for symmetric P stored as its upper triangle (CSC).
inline void sym_mul(const std::vector<int>& Pp, const std::vector<int>& Pi, const std::vector<double>& Px,
                    const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  out.setZero();
  const int n = static_cast<int>(Pp.size()) - 1;
  double* o = out.data();
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    double s = 0.0;
    for (int p = Pp[j]; p < Pp[j + 1]; ++p) {
      const int i = Pi[p];
      o[i] += Px[p] * xj;
      if (i != j) s += Px[p] * x[i];
    }
    o[j] += s;
  }
}

}  // namespace pinnpc::qp::internal
