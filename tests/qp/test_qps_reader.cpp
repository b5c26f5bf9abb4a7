// QPS reader: sections, RANGES and BOUNDS semantics, the objective constant, QUADOBJ
// mirroring, and one-line errors with the line number.
#include <gtest/gtest.h>

#include "common/error.hpp"
#include "qp/qps_reader.hpp"
#include "qp/solver.hpp"

namespace pinnpc::qp {
namespace {

constexpr double kInfBound = std::numeric_limits<double>::infinity();

const char* kSmall = R"(NAME          SMALL TEST
* a comment
ROWS
 N  obj
 E  e1
 E  e2
 L  le
 G  ge
 E  plain
COLUMNS
    x         obj   1.5        e1   1.0
    x         e2    2.0        le   1.0
    x         ge    1.0        plain 1.0
    y         obj  -2.0        e1   1.0
    y         le    3.0
    z         obj   1.0        plain 1.0
RHS
    rhs       obj  -4.0        e1   1.0
    rhs       e2    2.0        le   6.0
    rhs       ge    -1.0       plain 3.0
RANGES
    rng       e1    2.0        e2  -3.0
    rng       le    4.0        ge  -5.0
BOUNDS
 UP bnd       x     20.0
 LO bnd       y     -1.0
 UP bnd       y     +1e30
 MI bnd       z
 UP bnd       z     -2.0
QUADOBJ
    x         x     8.0
    x         y     2.0
    y         y     10.0
ENDATA
)";

TEST(QpsReader, ParsesSectionsRangesBoundsAndObjective) {
  const QpsProblem p = parse_qps(kSmall, "small.qps");
  EXPECT_EQ(p.name, "SMALL TEST");
  ASSERT_EQ(p.variable_names, (std::vector<std::string>{"x", "y", "z"}));
  ASSERT_EQ(p.row_names.size(), 5u);
  EXPECT_DOUBLE_EQ(p.objective_constant, 4.0);  // minus the RHS of the objective row
  EXPECT_EQ(p.c, Eigen::Vector3d(1.5, -2.0, 1.0));
  // E with R > 0: [b, b + R]; E with R < 0: [b + R, b]; L: [b − |R|, b]; G: [b, b + |R|].
  EXPECT_EQ(p.row_lower, (Eigen::VectorXd(5) << 1.0, -1.0, 2.0, -1.0, 3.0).finished());
  EXPECT_EQ(p.row_upper, (Eigen::VectorXd(5) << 3.0, 2.0, 6.0, 4.0, 3.0).finished());
  EXPECT_DOUBLE_EQ(p.A.coeff(1, 0), 2.0);
  EXPECT_DOUBLE_EQ(p.A.coeff(2, 1), 3.0);
  EXPECT_DOUBLE_EQ(p.A.coeff(4, 2), 1.0);
  EXPECT_EQ(p.A.nonZeros(), 8);
  EXPECT_EQ(p.var_lower, Eigen::Vector3d(0.0, -1.0, -kInfBound));
  EXPECT_EQ(p.var_upper, Eigen::Vector3d(20.0, kInfBound, -2.0));
  // QUADOBJ lower triangle mirrored.
  EXPECT_DOUBLE_EQ(p.Q.coeff(0, 0), 8.0);
  EXPECT_DOUBLE_EQ(p.Q.coeff(0, 1), 2.0);
  EXPECT_DOUBLE_EQ(p.Q.coeff(1, 0), 2.0);
  EXPECT_DOUBLE_EQ(p.Q.coeff(1, 1), 10.0);
  EXPECT_EQ(p.quadobj_line, 30);
}

TEST(QpsReader, SolverFormStacksBoundRowsOfBoundedVariables) {
  QpsProblem p = parse_qps(kSmall, "small.qps");
  p.var_lower[2] = -kInfBound;
  p.var_upper[2] = kInfBound;  // free: no bound row
  const QpData d = to_qp_data(p);
  ASSERT_EQ(d.A.rows(), 7);
  EXPECT_DOUBLE_EQ(d.A.coeff(5, 0), 1.0);
  EXPECT_DOUBLE_EQ(d.A.coeff(6, 1), 1.0);
  EXPECT_EQ(d.l.tail(2), Eigen::Vector2d(0.0, -1.0));
  EXPECT_EQ(d.u.tail(2), Eigen::Vector2d(20.0, kInfBound));
  EXPECT_DOUBLE_EQ(d.objective_constant, 4.0);
}

TEST(QpsReader, SolvesTheQptestExampleOfTheSet) {
  // The example of the Maros–Mészáros README (its OPT: 4.3718750).
  const char* text = R"(NAME          QP example
ROWS
 N  obj
 G  r1
 L  r2
COLUMNS
    c1        r1                 2.0   r2                -1.0
    c1        obj                1.5
    c2        r1                 1.0   r2                 2.0
    c2        obj               -2.0
RHS
    rhs1      r1                 2.0   r2                 6.0
BOUNDS
 UP bnd1      c1                20.0
QUADOBJ
    c1        c1                 8.0
    c1        c2                 2.0
    c2        c2                10.0
ENDATA
)";
  const QpData d = to_qp_data(parse_qps(text, "qptest"));
  Settings s;
  s.polish = true;
  s.eps_abs = s.eps_rel = 1e-8;
  Solver solver;
  solver.setup(d.P, d.q, d.A, d.l, d.u, s);
  const Result& r = solver.solve();
  ASSERT_EQ(r.status, Status::solved);
  EXPECT_NEAR(r.objective + d.objective_constant, 4.3718750, 1e-6);
}

std::string error_of(const std::string& text) {
  try {
    parse_qps(text, "bad.qps");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

const std::string kHead = "NAME T\nROWS\n N obj\n L r1\nCOLUMNS\n    x obj 1.0 r1 1.0\n";

TEST(QpsReader, MalformedFilesGiveOneLineErrorsWithTheLineNumber) {
  const std::string unknown_section = error_of(kHead + "FOO\nENDATA\n");
  EXPECT_EQ(unknown_section.rfind("bad.qps:7: expected a section name", 0), 0u) << unknown_section;
  EXPECT_NE(unknown_section.find("got 'FOO'"), std::string::npos);

  const std::string bad_number = error_of(kHead + "RHS\n    rhs r1 1.0x\nENDATA\n");
  EXPECT_EQ(bad_number, "bad.qps:8: expected a number, got '1.0x'");

  const std::string unknown_row = error_of("NAME T\nROWS\n N obj\nCOLUMNS\n    x obj 1.0 r9 2.0\nENDATA\n");
  EXPECT_EQ(unknown_row, "bad.qps:5: expected a row defined in ROWS, got 'r9'");

  const std::string unknown_col = error_of(kHead + "BOUNDS\n UP bnd y 1.0\nENDATA\n");
  EXPECT_EQ(unknown_col, "bad.qps:8: expected a column defined in COLUMNS, got 'y'");

  const std::string bad_bound = error_of(kHead + "BOUNDS\n BV bnd x\nENDATA\n");
  EXPECT_EQ(bad_bound, "bad.qps:8: expected a bound type UP, LO, FX, FR, MI or PL, got 'BV'");

  const std::string bad_type = error_of("NAME T\nROWS\n X r\nENDATA\n");
  EXPECT_EQ(bad_type, "bad.qps:3: expected a row type N, E, L or G, got 'X'");

  const std::string no_end = error_of(kHead);
  EXPECT_EQ(no_end, "bad.qps:7: expected ENDATA, got end of file");

  const std::string repeat = error_of(kHead + "QUADOBJ\n    x x 1.0\n    x x 2.0\nENDATA\n");
  EXPECT_EQ(repeat, "bad.qps:9: expected each (column, column) entry once, got a repeat of line 8");

  for (const std::string& e : {unknown_section, bad_number, unknown_row, unknown_col, bad_bound, repeat})
    EXPECT_EQ(e.find('\n'), std::string::npos);
}

TEST(QpsReader, FixedFormatNamesWithSpaces) {
  // Fixed-column MPS (fields at columns 2, 5, 15, 25, 40, 50) with spaces inside names.
  const char* text =
      "NAME          FIXED\n"
      "ROWS\n"
      " N  COST\n"
      " L  LIM 1\n"
      " G  LIM 2\n"
      "COLUMNS\n"
      "    X ONE     COST               1.0   LIM 1              1.0\n"
      "    X ONE     LIM 2              1.0\n"
      "    Y TWO     COST               2.0   LIM 1              1.0\n"
      "RHS\n"
      "    RHS       LIM 1              4.0   LIM 2              1.0\n"
      "BOUNDS\n"
      " UP BND       X ONE              3.0\n"
      "QUADOBJ\n"
      "    X ONE     X ONE              2.0\n"
      "    Y TWO     Y TWO              2.0\n"
      "ENDATA\n";
  const QpsProblem p = parse_qps(text, "fixed.qps");
  ASSERT_EQ(p.variable_names, (std::vector<std::string>{"X ONE", "Y TWO"}));
  ASSERT_EQ(p.row_names, (std::vector<std::string>{"LIM 1", "LIM 2"}));
  EXPECT_EQ(p.row_upper[0], 4.0);
  EXPECT_EQ(p.row_lower[1], 1.0);
  EXPECT_EQ(p.var_upper[0], 3.0);
  EXPECT_DOUBLE_EQ(p.Q.coeff(1, 1), 2.0);
  const QpData d = to_qp_data(p);
  Settings s;
  s.polish = true;
  Solver solver;
  solver.setup(d.P, d.q, d.A, d.l, d.u, s);
  const Result& r = solver.solve();
  ASSERT_EQ(r.status, Status::solved);
  EXPECT_NEAR(r.objective, 2.0, 1e-6);  // x = 1 (row LIM 2), y = 0
}

TEST(QpsReader, ColumnEntriesMayBeSplitAcrossTheSection) {
  const QpsProblem p = parse_qps("NAME T\nROWS\n N obj\n L r1\nCOLUMNS\n    x obj 1.0\n    y r1 1.0\n"
                                 "    x r1 2.0\nENDATA\n", "t.qps");
  EXPECT_EQ(p.A.coeff(0, 0), 2.0);
  EXPECT_EQ(p.A.coeff(0, 1), 1.0);
  EXPECT_EQ(p.c[0], 1.0);
}

TEST(QpsReader, MissingFileIsAnInputError) {
  EXPECT_THROW(read_qps("/nonexistent/x.qps"), InputError);
}

TEST(QpsReader, NonSymmetricAndIndefiniteQuadobjAreNonConvexAtSolve) {
  // Both (x, y) and (y, x) listed with different values: Q is not symmetric.
  const std::string nonsym = kHead + "QUADOBJ\n    x x 2.0\n    y x 1.0\n    x y 3.0\nENDATA\n";
  const std::string cols = "NAME T\nROWS\n N obj\n L r1\nCOLUMNS\n    x obj 1.0 r1 1.0\n    y obj 1.0 r1 1.0\n";
  const std::string indefinite = cols + "QUADOBJ\n    x x 1.0\n    y x 3.0\n    y y 1.0\nENDATA\n";
  const std::string nonsym2 = cols + "QUADOBJ\n    x x 2.0\n    y x 1.0\n    x y 3.0\n    y y 2.0\nENDATA\n";
  for (const std::string& text : {indefinite, nonsym2}) {
    const QpsProblem p = parse_qps(text, "t.qps");
    EXPECT_EQ(p.quadobj_line, 8);
    const QpData d = to_qp_data(p);
    Solver solver;
    solver.setup(d.P, d.q, d.A, d.l, d.u);
    EXPECT_EQ(solver.solve().status, Status::non_convex);
  }
  EXPECT_THROW(parse_qps(nonsym, "t.qps"), InputError);  // y is not a column there
}

}  // namespace
}  // namespace pinnpc::qp
