#pragma once
// Sparse LDLᵀ factorization of symmetric quasi-definite matrices (the KKT systems of the QP
// solver), with a fill-reducing AMD ordering. analyze() does the symbolic work once and
// allocates every buffer; factor() and solve() then allocate nothing and never throw.
#include <Eigen/SparseCore>
#include <vector>

namespace pinnpc::qp {

class SparseLdl {
 public:
  // Symbolic analysis of the pattern of K's upper triangle, given as CSC arrays of an n×n
  // matrix (col_ptr: n+1 entries; row_idx: row of each entry, row ≤ column; every diagonal
  // entry present). Computes the AMD permutation, the elimination tree and the pattern of L.
  void analyze(int n, const std::vector<int>& col_ptr, const std::vector<int>& row_idx);

  // Numeric factorization P K Pᵀ = L D Lᵀ with `values` in the order of row_idx given to
  // analyze(), on the symbolic rows of analyze() (no graph traversal, no allocation).
  // Returns false if a pivot is zero or not finite (then the factor is unusable).
  bool factor(const double* values);

  // Solves K x = b in place (b: n entries, original ordering). Requires a successful factor().
  void solve(double* b) const;

  int size() const { return n_; }
  int positive_pivots() const { return positive_pivots_; }  // inertia: number of d_i > 0
  int nnz_L() const { return static_cast<int>(Li_.size()); }
  const std::vector<int>& permutation() const { return perm_; }  // perm_[k] = original index

 private:
  // The steps of analyze(): AMD ordering (perm_, iperm_); the permuted upper triangle C and
  // its map to the input entries; the elimination tree and L's column counts (and the
  // storage of L); the symbolic rows of L and L by rows.
  void order(const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  void permute(const std::vector<int>& col_ptr, const std::vector<int>& row_idx);
  void elimination_tree();
  void symbolic_rows();

  int n_ = 0;
  int positive_pivots_ = 0;
  std::vector<int> perm_, iperm_;        // new → original, original → new
  std::vector<int> Cp_, Ci_, Cmap_;      // permuted upper pattern; Cmap_[entry] = original entry
  std::vector<int> parent_, Lp_, Li_;    // elimination tree and pattern of L (strict lower, CSC)
  std::vector<double> Lx_, Dinv_;
  std::vector<int> Rp_, Rj_;             // L by rows (CSR, ascending columns), for the forward solve
  std::vector<double> Rx_;
  // Symbolic rows of L for the numeric factorization (from analyze()): row k's columns i < k
  // in the order the up-looking elimination visits them (Sp_[k] .. Sp_[k+1]), each with the
  // position of L(k, i) in Lx_ (Spos_) and in Rx_ (Srow_pos_).
  std::vector<int> Sp_, Si_, Spos_, Srow_pos_;
  // factorization / solve workspace
  std::vector<int> flag_, pattern_, Lnz_;
  std::vector<double> y_;
  mutable std::vector<double> work_;
};

}  // namespace pinnpc::qp
