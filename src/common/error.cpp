#include "common/error.hpp"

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

}  // namespace pinnpc
