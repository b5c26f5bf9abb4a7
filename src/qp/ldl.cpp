#include "qp/ldl.hpp"

#include <Eigen/OrderingMethods>
#include <cmath>
#include <stdexcept>

namespace pinnpc::qp {

void SparseLdl::analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  if (n < 0 || static_cast<int>(col_ptr.size()) != n + 1 ||
      static_cast<int>(row_idx.size()) != col_ptr[n])
    throw std::invalid_argument("SparseLdl::analyze: inconsistent CSC arrays");
  n_ = n;
  order(col_ptr, row_idx);
  permute(col_ptr, row_idx);
  elimination_tree();
  symbolic_rows();
}

void SparseLdl::order(const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  const int n = n_;
  const int nnz = col_ptr[n];
  // Fill-reducing ordering of the symmetric pattern (AMD on K + Kᵀ).
  perm_.resize(n);
  iperm_.resize(n);
  if (n > 0) {
    Eigen::SparseMatrix<double, Eigen::ColMajor, int> pattern(n, n);
    std::vector<Eigen::Triplet<double, int>> trips;
    trips.reserve(nnz);
    for (int j = 0; j < n; ++j)
      for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
        const int i = row_idx[p];
        if (i > j || i < 0) throw std::invalid_argument("SparseLdl::analyze: entry below diagonal");
        trips.emplace_back(i, j, 1.0);
      }
    pattern.setFromTriplets(trips.begin(), trips.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd;
    Eigen::AMDOrdering<int>()(pattern, amd);
    for (int k = 0; k < n; ++k) perm_[k] = amd.indices()(k);
  }
  for (int k = 0; k < n; ++k) iperm_[perm_[k]] = k;

}

void SparseLdl::permute(const std::vector<int>& col_ptr, const std::vector<int>& row_idx) {
  const int n = n_;
  const int nnz = col_ptr[n];
  // Permuted upper triangle C = (P K Pᵀ) upper, with the map back to the original entries.
  Cp_.assign(n + 1, 0);
  Ci_.resize(nnz);
  Cmap_.resize(nnz);
  for (int j = 0; j < n; ++j)
    for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      const int a = iperm_[row_idx[p]], b = iperm_[j];
      ++Cp_[std::max(a, b) + 1];
    }
  for (int k = 0; k < n; ++k) Cp_[k + 1] += Cp_[k];
  std::vector<int> next(Cp_.begin(), Cp_.end() - 1);
  for (int j = 0; j < n; ++j)
    for (int p = col_ptr[j]; p < col_ptr[j + 1]; ++p) {
      const int a = iperm_[row_idx[p]], b = iperm_[j];
      const int q = next[std::max(a, b)]++;
      Ci_[q] = std::min(a, b);
      Cmap_[q] = p;
    }

}

void SparseLdl::elimination_tree() {
  const int n = n_;
  // Elimination tree and column counts of L.
  parent_.assign(n, -1);
  flag_.assign(n, -1);
  Lnz_.assign(n, 0);
  for (int k = 0; k < n; ++k) {
    flag_[k] = k;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
      int i = Ci_[p];
      if (i >= k) continue;
      for (; flag_[i] != k; i = parent_[i]) {
        if (parent_[i] == -1) parent_[i] = k;
        ++Lnz_[i];
        flag_[i] = k;
      }
    }
  }
  Lp_.assign(n + 1, 0);
  for (int k = 0; k < n; ++k) Lp_[k + 1] = Lp_[k] + Lnz_[k];
  const int nnz_L = Lp_[n];
  Li_.assign(nnz_L, 0);
  Lx_.assign(nnz_L, 0.0);
  Dinv_.assign(n, 0.0);
  pattern_.assign(n, 0);
  y_.assign(n, 0.0);
  work_.assign(n, 0.0);
  positive_pivots_ = 0;

}

void SparseLdl::symbolic_rows() {
  const int n = n_;
  const int nnz_L = Lp_[n];
  // Symbolic up-looking pass: the pattern of row k of L is the reach of column k of C in the
  // elimination tree. Record each row's columns in the order the elimination visits them
  // (a topological order) and where each entry goes in the columns of L, so that factor()
  // is purely numeric.
  Sp_.assign(n + 1, 0);
  Si_.assign(nnz_L, 0);
  Spos_.assign(nnz_L, 0);
  Srow_pos_.assign(nnz_L, 0);
  std::fill(flag_.begin(), flag_.end(), -1);
  std::fill(Lnz_.begin(), Lnz_.end(), 0);
  int s = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag_[k] = k;
    for (int p = Cp_[k]; p < Cp_[k + 1]; ++p) {
      int i = Ci_[p];
      int len = 0;
      for (; flag_[i] != k; i = parent_[i]) {
        pattern_[len++] = i;
        flag_[i] = k;
      }
      while (len > 0) pattern_[--top] = pattern_[--len];
    }
    for (; top < n; ++top) {
      const int i = pattern_[top];
      const int pos = Lp_[i] + Lnz_[i]++;
      Li_[pos] = k;
      Si_[s] = i;
      Spos_[s] = pos;
      ++s;
    }
    Sp_[k + 1] = s;
  }
  // L by rows (ascending columns) and the row position of every entry.
  Rp_.assign(n + 1, 0);
  Rj_.assign(nnz_L, 0);
  Rx_.assign(nnz_L, 0.0);
  for (int p = 0; p < nnz_L; ++p) ++Rp_[Li_[p] + 1];
  for (int k = 0; k < n; ++k) Rp_[k + 1] += Rp_[k];
  std::vector<int> next_row(Rp_.begin(), Rp_.end() - 1), l_to_row(nnz_L, 0);
  for (int j = 0; j < n; ++j)
    for (int p = Lp_[j]; p < Lp_[j + 1]; ++p) {
      const int q = next_row[Li_[p]]++;
      Rj_[q] = j;
      l_to_row[p] = q;
    }
  for (int q = 0; q < nnz_L; ++q) Srow_pos_[q] = l_to_row[Spos_[q]];
}

bool SparseLdl::factor(const double* values) {
  const int n = n_;
  const int* Cp = Cp_.data();
  const int* Ci = Ci_.data();
  const int* Cmap = Cmap_.data();
  const int* Sp = Sp_.data();
  const int* Si = Si_.data();
  const int* Spos = Spos_.data();
  const int* Srow_pos = Srow_pos_.data();
  const int* Li = Li_.data();
  const int* Lp = Lp_.data();
  double* Lx = Lx_.data();
  double* Rx = Rx_.data();
  double* Dinv = Dinv_.data();
  double* y = y_.data();  // zero on entry and on exit
  int positive = 0;
  bool ok = true;

  // Up-looking factorization: row k of L from a sparse triangular solve with L(0:k, 0:k),
  // along the row patterns of analyze() (entries of column i with rows < k precede L(k, i)).
  for (int k = 0; k < n; ++k) {
    for (int p = Cp[k]; p < Cp[k + 1]; ++p) y[Ci[p]] += values[Cmap[p]];
    double d = y[k];
    y[k] = 0.0;
    for (int s = Sp[k]; s < Sp[k + 1]; ++s) {
      const int i = Si[s];
      const double yi = y[i];
      y[i] = 0.0;
      const int end = Spos[s];
      for (int p = Lp[i]; p < end; ++p) y[Li[p]] -= Lx[p] * yi;
      const double l_ki = yi * Dinv[i];
      d -= l_ki * yi;
      Lx[end] = l_ki;
      Rx[Srow_pos[s]] = l_ki;
    }
    if (d == 0.0 || !std::isfinite(d)) {
      ok = false;
      Dinv[k] = 0.0;
    } else {
      Dinv[k] = 1.0 / d;
      if (d > 0.0) ++positive;
    }
  }
  positive_pivots_ = positive;
  return ok;
}

void SparseLdl::solve(double* b) const {
  // x = P b; L w = x (rows of L); Lᵀ x = D⁻¹ w (columns of L); b = Pᵀ x. The permutation is
  // applied inside the two sweeps, all inner loops are gathers (dot products).
  const int n = n_;
  double* x = work_.data();
  const int* perm = perm_.data();
  const int* Rp = Rp_.data();
  const int* Rj = Rj_.data();
  const double* Rx = Rx_.data();
  for (int i = 0; i < n; ++i) {
    double s = b[perm[i]];
    for (int p = Rp[i]; p < Rp[i + 1]; ++p) s -= Rx[p] * x[Rj[p]];
    x[i] = s;
  }
  const int* Lp = Lp_.data();
  const int* Li = Li_.data();
  const double* Lx = Lx_.data();
  const double* Dinv = Dinv_.data();
  for (int j = n - 1; j >= 0; --j) {
    double s = x[j] * Dinv[j];
    for (int p = Lp[j]; p < Lp[j + 1]; ++p) s -= Lx[p] * x[Li[p]];
    x[j] = s;
    b[perm[j]] = s;
  }
}

}  // namespace pinnpc::qp
