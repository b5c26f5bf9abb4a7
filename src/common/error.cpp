#include "common/error.hpp"

#include <sstream>

namespace pinnpc {

namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& what) {
  std::string s = file;
  if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
  s += (s.empty() ? "" : ": ") + what;
  // One line: errors are printed on a single line by the CLI.
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}
}  // namespace

InputError::InputError(const std::string& file, const std::string& field, const std::string& what)
    : std::runtime_error(compose(file, field, what)), file_(file), field_(field) {}

std::string format_value(double v, int precision) {
  std::ostringstream s;
  s.precision(precision);
  s << v;
  return s.str();
}

void require_setting(bool ok, const char* source, const std::string& field, const std::string& expected, double got) {
  if (!ok) throw InputError(source, field, "expected " + expected + ", got " + format_value(got));
}

}  // namespace pinnpc
