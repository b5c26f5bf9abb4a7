#pragma once
// Reader of QPS files: free-format MPS with a quadratic objective section, as used by the
// Maros–Mészáros convex QP test set. Problem of the file:
//   minimize c₀ + cᵀx + ½xᵀQx  subject to  row_lower ≤ A x ≤ row_upper,  var_lower ≤ x ≤ var_upper
// Sections: NAME, ROWS (N/E/L/G), COLUMNS, RHS, RANGES, BOUNDS (UP, LO, FX, FR, MI, PL),
// QUADOBJ (lower triangle; each entry also sets its mirror unless the mirror is listed) or
// QMATRIX (every entry of Q), ENDATA. The objective constant c₀ is minus the RHS entry of the
// objective row. Bad input throws pinnpc::InputError "FILE:LINE: expected …, got …".
#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace pinnpc::qp {

struct QpsProblem {
  std::string name;                          // NAME of the file
  std::string file;                          // path or label used in errors
  std::vector<std::string> variable_names;   // (n) COLUMNS order
  std::vector<std::string> row_names;        // (m_rows) constraint rows, ROWS order (N rows excluded)
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> Q;  // (n×n) both triangles, as the file defines
  Eigen::VectorXd c;                         // (n) linear objective
  double objective_constant = 0.0;           // c₀
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> A;  // (m_rows×n)
  Eigen::VectorXd row_lower, row_upper;      // (m_rows), ±inf where absent
  Eigen::VectorXd var_lower, var_upper;      // (n), default [0, +inf)
  int quadobj_line = 0;                      // line of the QUADOBJ/QMATRIX header, 0 if none
};

// The problem in the solver's form min ½xᵀPx + qᵀx s.t. l ≤ Ax ≤ u: the rows of the file,
// then one identity row per variable that has a finite bound (free variables get none).
struct QpData {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> P;  // (n×n) = Q
  Eigen::VectorXd q;                                    // (n) = c
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> A;  // (m×n)
  Eigen::VectorXd l, u;                                 // (m)
  double objective_constant = 0.0;                      // c₀, add to the solver's objective
};

// Reads FILE; throws pinnpc::InputError if it cannot be read or is malformed.
QpsProblem read_qps(const std::string& path);
// Parses QPS text; `file` names it in error messages.
QpsProblem parse_qps(std::string_view text, const std::string& file);
QpData to_qp_data(const QpsProblem& p);

// The OPT column of a Maros–Mészáros 00README.QP table (rows NAME M N NZ QN QNZ OPT), keyed
// by problem_key(NAME). Throws InputError if the file cannot be read or has no table rows.
std::map<std::string, double> read_opt_table(const std::string& readme_path);
// Key matching a table name to a file stem: upper case without '_' (cvxqp1s ↔ CVXQP1_S).
std::string problem_key(std::string_view name);

}  // namespace pinnpc::qp
