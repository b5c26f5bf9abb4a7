#include "qp/qps_reader.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "common/error.hpp"

namespace pinnpc::qp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

enum class Section { none, name, rows, columns, rhs, ranges, bounds, quadobj, qmatrix, endata };
enum class RowType { objective, free, equal, less, greater };

struct Parser {
  std::string file;
  int line_no = 0;

  [[noreturn]] void fail(const std::string& expected, const std::string& got) const {
    throw InputError(file + ":" + std::to_string(line_no), "", "expected " + expected + ", got " + got);
  }

  double number(std::string_view tok) const {
    std::string_view t = tok;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc() || ptr != t.data() + t.size())
      fail("a number", "'" + std::string(tok) + "'");
    if (std::abs(v) >= 1e30) v = v > 0 ? kInf : -kInf;  // MPS convention for infinity
    return v;
  }
};

std::vector<std::string_view> split(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    const std::size_t b = i;
    while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '\r') ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

std::string in_quotes(std::string_view s) { return "'" + std::string(s) + "'"; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// Fields of a fixed-format MPS data line (1-based columns 2–3, 5–12, 15–22, 25–36, 40–47,
// 50–61); names there may contain spaces. Empty fields are dropped.
std::vector<std::string_view> fixed_fields(std::string_view line) {
  static constexpr std::size_t kBegin[6] = {1, 4, 14, 24, 39, 49}, kLen[6] = {2, 8, 8, 12, 8, 12};
  std::vector<std::string_view> out;
  for (int k = 0; k < 6; ++k) {
    if (kBegin[k] >= line.size()) break;
    const std::string_view f = trim(line.substr(kBegin[k], kLen[k]));
    if (!f.empty()) out.push_back(f);
  }
  return out;
}

bool valid_field_count(Section sec, const std::vector<std::string_view>& t) {
  const std::size_t n = t.size();
  switch (sec) {
    case Section::rows: return n == 2;
    case Section::columns: return n == 3 || n == 5 || (n >= 2 && t[1] == "'MARKER'");
    case Section::rhs:
    case Section::ranges: return n >= 2 && n <= 5;
    case Section::bounds: {
      if (n == 0) return false;
      const bool value = t[0] == "UP" || t[0] == "LO" || t[0] == "FX";
      return value ? (n == 3 || n == 4) : (n == 2 || n == 3);
    }
    case Section::quadobj:
    case Section::qmatrix: return n == 3;
    default: return true;
  }
}

// The parser of one QPS text: the state the sections build up, one method per section, and
// the assembly of the problem at the end.
class QpsParser {
 public:
  explicit QpsParser(const std::string& file) : ps_{file} { prob_.file = file; }

  QpsProblem parse(std::string_view text) {
    std::size_t pos = 0;
    while (pos < text.size() && !ended_) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      const std::string_view line = text.substr(pos, end - pos);
      pos = end + 1;
      ++ps_.line_no;
      if (line.empty() || line[0] == '*') continue;
      const bool header = line[0] != ' ' && line[0] != '\t';
      auto tok = fixed_mode_ && !header ? fixed_fields(line) : split(line);
      if (tok.empty()) continue;
      if (header)
        section_header(line, tok);
      else
        data_line(line, std::move(tok));
    }
    if (!ended_) {
      ++ps_.line_no;
      ps_.fail("ENDATA", "end of file");
    }
    if (objective_row_.empty()) {
      ps_.line_no = 1;
      ps_.fail("an objective row (type N) in ROWS", "none");
    }
    assemble_constraints();
    assemble_bounds();
    assemble_quadratic();
    return std::move(prob_);
  }

 private:
  struct QEntry {
    int a, b;
    double v;
    int line;
  };

  int column(std::string_view name) const {
    const auto it = col_index_.find(std::string(name));
    if (it == col_index_.end()) ps_.fail("a column defined in COLUMNS", in_quotes(name));
    return it->second;
  }

  int row(std::string_view name, bool allow_objective) const {
    const auto it = row_type_.find(std::string(name));
    if (it == row_type_.end()) ps_.fail("a row defined in ROWS", in_quotes(name));
    if (it->second == RowType::objective || it->second == RowType::free) {
      if (!allow_objective) ps_.fail("a constraint row", "objective/free row " + in_quotes(name));
      return -1;
    }
    return row_index_.at(std::string(name));
  }

  void section_header(std::string_view line, const std::vector<std::string_view>& tok) {
    const std::string_view h = tok[0];
    if (h == "NAME") {
      sec_ = Section::name;
      const std::size_t b = line.find_first_not_of(" \t", 4);
      if (b != std::string_view::npos) {
        std::string_view rest = line.substr(b);
        while (!rest.empty() && (rest.back() == ' ' || rest.back() == '\r' || rest.back() == '\t'))
          rest.remove_suffix(1);
        prob_.name = std::string(rest);
      }
    } else if (h == "ROWS") {
      sec_ = Section::rows;
    } else if (h == "COLUMNS") {
      sec_ = Section::columns;
    } else if (h == "RHS") {
      sec_ = Section::rhs;
    } else if (h == "RANGES") {
      sec_ = Section::ranges;
    } else if (h == "BOUNDS") {
      sec_ = Section::bounds;
    } else if (h == "QUADOBJ" || h == "QMATRIX") {
      if (prob_.quadobj_line != 0) ps_.fail("one QUADOBJ/QMATRIX section", "a second one");
      sec_ = h == "QUADOBJ" ? Section::quadobj : Section::qmatrix;
      in_qmatrix_ = sec_ == Section::qmatrix;
      prob_.quadobj_line = ps_.line_no;
    } else if (h == "ENDATA") {
      ended_ = true;
    } else {
      ps_.fail("a section name (NAME, ROWS, COLUMNS, RHS, RANGES, BOUNDS, QUADOBJ, QMATRIX, ENDATA)", in_quotes(h));
    }
    if (tok.size() > 1 && sec_ != Section::name)
      ps_.fail("nothing after the section name " + std::string(h), in_quotes(tok[1]));
  }

  void data_line(std::string_view line, std::vector<std::string_view> tok) {
    // Free format first; a line whose field count does not fit is read as fixed format
    // (names with spaces). A row name with a space switches the whole file to fixed format.
    if (!fixed_mode_ && !valid_field_count(sec_, tok)) {
      auto fixed = fixed_fields(line);
      if (valid_field_count(sec_, fixed)) {
        tok = std::move(fixed);
        if (sec_ == Section::rows && tok[1].find(' ') != std::string_view::npos) fixed_mode_ = true;
      }
    }
    switch (sec_) {
      case Section::none:
      case Section::name:
      case Section::endata: ps_.fail("a section header", "data line " + in_quotes(tok[0]));
      case Section::rows: rows_line(tok); break;
      case Section::columns: columns_line(tok); break;
      case Section::rhs:
      case Section::ranges: rhs_line(tok, sec_ == Section::rhs); break;
      case Section::bounds: bounds_line(tok); break;
      case Section::quadobj:
      case Section::qmatrix: quadratic_line(tok); break;
    }
  }

  void rows_line(const std::vector<std::string_view>& tok) {
    if (tok.size() != 2) ps_.fail("'TYPE NAME' (2 fields)", std::to_string(tok.size()) + " fields");
    const std::string name(tok[1]);
    if (row_type_.count(name)) ps_.fail("a new row name", "duplicate row " + in_quotes(name));
    RowType t;
    if (tok[0] == "N") {
      t = objective_row_.empty() ? RowType::objective : RowType::free;
      if (objective_row_.empty()) objective_row_ = name;
    } else if (tok[0] == "E") {
      t = RowType::equal;
    } else if (tok[0] == "L") {
      t = RowType::less;
    } else if (tok[0] == "G") {
      t = RowType::greater;
    } else {
      ps_.fail("a row type N, E, L or G", in_quotes(tok[0]));
    }
    row_type_[name] = t;
    if (t != RowType::objective && t != RowType::free) {
      row_index_[name] = static_cast<int>(types_.size());
      types_.push_back(t);
      prob_.row_names.push_back(name);
    }
  }

  void columns_line(const std::vector<std::string_view>& tok) {
    if (tok.size() >= 2 && tok[1] == "'MARKER'")
      ps_.fail("continuous columns (integer MARKER lines are not supported)", in_quotes(tok[2 < tok.size() ? 2 : 1]));
    if (tok.size() != 3 && tok.size() != 5)
      ps_.fail("'COLUMN ROW VALUE [ROW VALUE]' (3 or 5 fields)", std::to_string(tok.size()) + " fields");
    const std::string cname(tok[0]);
    int j;
    const auto it = col_index_.find(cname);
    if (it == col_index_.end()) {
      j = static_cast<int>(c_.size());
      col_index_[cname] = j;
      prob_.variable_names.push_back(cname);
      c_.push_back(0.0);
    } else {
      j = it->second;
    }
    for (std::size_t k = 1; k + 1 < tok.size(); k += 2) {
      const int i = row(tok[k], true);
      const double v = ps_.number(tok[k + 1]);
      if (!std::isfinite(v)) ps_.fail("a finite coefficient", in_quotes(tok[k + 1]));
      // A repeated (column, row) entry is refused, not summed: a file means one value.
      if (i >= 0 || tok[k] == objective_row_) once(entry_line_, (static_cast<std::int64_t>(j) << 32) + (i + 1), "(column, row) entry");
      if (i < 0) {
        if (tok[k] == objective_row_) c_[j] += v;
      } else {
        a_trips_.emplace_back(i, j, v);
      }
    }
  }

  // RHS (is_rhs) or RANGES.
  void rhs_line(const std::vector<std::string_view>& tok, bool is_rhs) {
    // Optional set name: 3 or 5 fields with it, 2 or 4 without.
    const std::size_t first = (tok.size() == 3 || tok.size() == 5) ? 1 : 0;
    if (tok.size() < 2 || tok.size() > 5) ps_.fail("'[SET] ROW VALUE [ROW VALUE]'", std::to_string(tok.size()) + " fields");
    if (rhs_.empty()) {
      rhs_.assign(types_.size(), 0.0);
      has_range_.assign(types_.size(), false);
      range_.assign(types_.size(), 0.0);
    }
    for (std::size_t k = first; k + 1 < tok.size(); k += 2) {
      const int i = row(tok[k], is_rhs);
      const double v = ps_.number(tok[k + 1]);
      if (std::isnan(v)) ps_.fail("a number", in_quotes(tok[k + 1]));
      // A repeated row is refused, not last-wins (the objective row's constant too).
      if (i >= 0 || tok[k] == objective_row_)
        once(is_rhs ? rhs_line_ : range_line_, i, is_rhs ? "RHS entry per row" : "RANGES entry per row");
      if (i < 0) {
        if (tok[k] == objective_row_) prob_.objective_constant = -v;
        continue;
      }
      if (is_rhs) {
        rhs_[i] = v;
      } else {
        has_range_[i] = true;
        range_[i] = v;
      }
    }
  }

  // Records `key` at the current line; a second time: "expected each WHAT once, got a repeat of line N".
  void once(std::unordered_map<std::int64_t, int>& seen, std::int64_t key, const char* what) {
    const auto [it, inserted] = seen.emplace(key, ps_.line_no);
    if (!inserted) ps_.fail(std::string("each ") + what + " once", "a repeat of line " + std::to_string(it->second));
  }

  void bounds_line(const std::vector<std::string_view>& tok) {
    if (var_lo_.empty()) {
      var_lo_.assign(c_.size(), 0.0);
      var_up_.assign(c_.size(), kInf);
      lower_set_.assign(c_.size(), false);
    }
    const std::string_view type = tok[0];
    const bool needs_value = type == "UP" || type == "LO" || type == "FX";
    const bool no_value = type == "FR" || type == "MI" || type == "PL";
    if (!needs_value && !no_value) ps_.fail("a bound type UP, LO, FX, FR, MI or PL", in_quotes(type));
    const std::size_t with_set = needs_value ? 4 : 3;
    if (tok.size() != with_set && tok.size() != with_set - 1)
      ps_.fail("'TYPE [SET] COLUMN" + std::string(needs_value ? " VALUE'" : "'"), std::to_string(tok.size()) + " fields");
    const std::size_t ci = tok.size() == with_set ? 2 : 1;
    const int j = column(tok[ci]);
    const double v = needs_value ? ps_.number(tok[ci + 1]) : 0.0;
    if (std::isnan(v)) ps_.fail("a number", in_quotes(tok[ci + 1]));
    if (type == "UP") {
      var_up_[j] = v;
      if (v < 0.0 && !lower_set_[j] && var_lo_[j] == 0.0) var_lo_[j] = -kInf;
    } else if (type == "LO") {
      var_lo_[j] = v;
      lower_set_[j] = true;
    } else if (type == "FX") {
      var_lo_[j] = var_up_[j] = v;
      lower_set_[j] = true;
    } else if (type == "FR") {
      var_lo_[j] = -kInf;
      var_up_[j] = kInf;
      lower_set_[j] = true;
    } else if (type == "MI") {
      var_lo_[j] = -kInf;
      lower_set_[j] = true;
    } else {
      var_up_[j] = kInf;
    }
  }

  void quadratic_line(const std::vector<std::string_view>& tok) {
    if (tok.size() != 3) ps_.fail("'COLUMN COLUMN VALUE' (3 fields)", std::to_string(tok.size()) + " fields");
    const int a = column(tok[0]), b = column(tok[1]);
    const double v = ps_.number(tok[2]);
    if (!std::isfinite(v)) ps_.fail("a finite coefficient", in_quotes(tok[2]));
    q_entries_.push_back({a, b, v, ps_.line_no});
  }

  // c, A and the row bounds from RHS and RANGES.
  void assemble_constraints() {
    const int n = static_cast<int>(c_.size());
    const int m = static_cast<int>(types_.size());
    if (rhs_.empty()) {
      rhs_.assign(m, 0.0);
      has_range_.assign(m, false);
      range_.assign(m, 0.0);
    }
    prob_.c = Eigen::Map<const Eigen::VectorXd>(c_.data(), n);
    prob_.A.resize(m, n);
    prob_.A.setFromTriplets(a_trips_.begin(), a_trips_.end());
    prob_.A.makeCompressed();
    prob_.row_lower.resize(m);
    prob_.row_upper.resize(m);
    for (int i = 0; i < m; ++i) {
      const double b = rhs_[i], r = range_[i];
      double lo = b, up = b;
      switch (types_[i]) {
        case RowType::equal:
          if (has_range_[i]) {
            if (r >= 0.0) up = b + r;
            else lo = b + r;
          }
          break;
        case RowType::less: lo = has_range_[i] ? b - std::abs(r) : -kInf; break;
        case RowType::greater: up = has_range_[i] ? b + std::abs(r) : kInf; break;
        default: break;
      }
      prob_.row_lower[i] = lo;
      prob_.row_upper[i] = up;
    }
  }

  void assemble_bounds() {
    const int n = static_cast<int>(c_.size());
    if (var_lo_.empty()) {
      var_lo_.assign(n, 0.0);
      var_up_.assign(n, kInf);
    }
    prob_.var_lower = Eigen::Map<const Eigen::VectorXd>(var_lo_.data(), n);
    prob_.var_upper = Eigen::Map<const Eigen::VectorXd>(var_up_.data(), n);
    for (int j = 0; j < n; ++j)
      if (prob_.var_lower[j] > prob_.var_upper[j]) {
        ps_.line_no = 0;
        throw InputError(ps_.file, "BOUNDS", "expected lower ≤ upper for column " + in_quotes(prob_.variable_names[j]) +
                                                 ", got " + std::to_string(prob_.var_lower[j]) + " > " +
                                                 std::to_string(prob_.var_upper[j]));
      }
  }

  // Q from the listed entries (QUADOBJ: each also sets its mirror unless that is listed).
  void assemble_quadratic() {
    const int n = static_cast<int>(c_.size());
    std::sort(q_entries_.begin(), q_entries_.end(), [](const QEntry& x, const QEntry& y) {
      return std::tie(x.a, x.b, x.line) < std::tie(y.a, y.b, y.line);
    });
    for (std::size_t k = 1; k < q_entries_.size(); ++k)
      if (q_entries_[k].a == q_entries_[k - 1].a && q_entries_[k].b == q_entries_[k - 1].b) {
        ps_.line_no = q_entries_[k].line;
        ps_.fail("each (column, column) entry once", "a repeat of line " + std::to_string(q_entries_[k - 1].line));
      }
    const auto listed = [&](int a, int b) {
      return std::binary_search(q_entries_.begin(), q_entries_.end(), QEntry{a, b, 0.0, 0},
                                [](const QEntry& x, const QEntry& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
    };
    std::vector<Eigen::Triplet<double, int>> q_trips;
    q_trips.reserve(2 * q_entries_.size());
    for (const QEntry& e : q_entries_) {
      q_trips.emplace_back(e.a, e.b, e.v);
      if (!in_qmatrix_ && e.a != e.b && !listed(e.b, e.a)) q_trips.emplace_back(e.b, e.a, e.v);
    }
    prob_.Q.resize(n, n);
    prob_.Q.setFromTriplets(q_trips.begin(), q_trips.end());
    prob_.Q.makeCompressed();
  }

  Parser ps_;
  QpsProblem prob_;
  std::unordered_map<std::string, int> row_index_;  // name → constraint row (N rows: -1)
  std::unordered_map<std::string, RowType> row_type_;
  std::string objective_row_;
  std::vector<RowType> types_;
  std::unordered_map<std::string, int> col_index_;
  std::unordered_map<std::int64_t, int> entry_line_;  // (column << 32) + row + 1 → line (row 0: the objective)
  std::unordered_map<std::int64_t, int> rhs_line_, range_line_;  // row (−1: the objective) → line
  std::vector<Eigen::Triplet<double, int>> a_trips_;
  std::vector<double> c_;
  std::vector<double> rhs_;
  std::vector<bool> has_range_;
  std::vector<double> range_;
  std::vector<double> var_lo_, var_up_;
  std::vector<bool> lower_set_;
  std::vector<QEntry> q_entries_;  // as listed: (column, column, value, line)
  bool in_qmatrix_ = false;
  bool fixed_mode_ = false;
  bool ended_ = false;
  Section sec_ = Section::none;
};

}  // namespace

QpsProblem parse_qps(std::string_view text, const std::string& file) { return QpsParser(file).parse(text); }

QpsProblem read_qps(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path, "", "expected a readable QPS file, got none");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_qps(ss.str(), path);
}

QpData to_qp_data(const QpsProblem& p) {
  const int n = static_cast<int>(p.c.size());
  const int m_rows = static_cast<int>(p.row_lower.size());
  std::vector<int> bounded;
  for (int j = 0; j < n; ++j)
    if (std::isfinite(p.var_lower[j]) || std::isfinite(p.var_upper[j])) bounded.push_back(j);
  const int m = m_rows + static_cast<int>(bounded.size());
  QpData d;
  d.P = p.Q;
  d.q = p.c;
  d.objective_constant = p.objective_constant;
  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(p.A.nonZeros() + bounded.size());
  for (int j = 0; j < p.A.outerSize(); ++j)
    for (Eigen::SparseMatrix<double, Eigen::ColMajor, int>::InnerIterator it(p.A, j); it; ++it)
      t.emplace_back(static_cast<int>(it.row()), j, it.value());
  d.l.resize(m);
  d.u.resize(m);
  d.l.head(m_rows) = p.row_lower;
  d.u.head(m_rows) = p.row_upper;
  for (std::size_t k = 0; k < bounded.size(); ++k) {
    const int j = bounded[k];
    const int r = m_rows + static_cast<int>(k);
    t.emplace_back(r, j, 1.0);
    d.l[r] = p.var_lower[j];
    d.u[r] = p.var_upper[j];
  }
  d.A.resize(m, n);
  d.A.setFromTriplets(t.begin(), t.end());
  d.A.makeCompressed();
  return d;
}

std::string problem_key(std::string_view name) {
  std::string k;
  for (const char ch : name)
    if (ch != '_') k.push_back(static_cast<char>(std::toupper(static_cast<unsigned char>(ch))));
  return k;
}

std::map<std::string, double> read_opt_table(const std::string& readme_path) {
  std::ifstream f(readme_path);
  if (!f) throw InputError(readme_path, "", "expected a readable 00README.QP, got none");
  std::map<std::string, double> opt;
  std::string line;
  while (std::getline(f, line)) {
    std::istringstream ss(line);
    std::string name;
    long rows = 0, cols = 0, nz = 0, qn = 0, qnz = 0;
    double v = 0.0;
    if (ss >> name >> rows >> cols >> nz >> qn >> qnz >> v) opt[problem_key(name)] = v;
  }
  if (opt.empty()) throw InputError(readme_path, "", "expected table rows 'NAME M N NZ QN QNZ OPT', got none");
  return opt;
}

}  // namespace pinnpc::qp
