#pragma once
// Errors at the user-input boundary. Solvers and control steps never throw; they return
// status values. A bad file or field is reported as "FILE: FIELD: expected …, got …".
#include <stdexcept>
#include <string>

namespace pinnpc {

class InputError : public std::runtime_error {
 public:
  InputError(const std::string& file, const std::string& field, const std::string& what);
  const std::string& file() const { return file_; }
  const std::string& field() const { return field_; }

 private:
  std::string file_, field_;
};

// text safe to print on one terminal line: newlines and carriage returns become spaces, and
// every other control byte (ESC, BEL, tab, DEL, C1 controls) and every byte that is not part
// of valid UTF-8 becomes \xNN (lower-case hex); printable ASCII and UTF-8 pass unchanged.
// Every InputError message goes through it, so input bytes echoed into an error (a QPS
// name, a YAML value, a file name) cannot drive the terminal.
std::string printable(const std::string& text);
// v as every error prints it: the fewest digits that read back as the same double, fixed
// notation for 1e-4 ≤ |v| < 1e17 (225.0001, 225, 230, 0.0005), so a refusal never looks
// self-contradictory;
// "nan", "inf" and "-inf" for the non-finite values.
std::string format_value(double v);
// Throws InputError(source, field, "expected <expected>, got <got>") unless ok: the check of
// a settings struct's validate().
void require_setting(bool ok, const std::string& source, const std::string& field, const std::string& expected,
                     double got);
// The same with got printed as format_general(got, digits) (common/text.hpp) instead.
void require_setting(bool ok, const std::string& source, const std::string& field, const std::string& expected,
                     double got, int digits);

// The checks of one settings struct's validate(), its source and field prefix bound:
// check(ok, field, expected, got) is require_setting(ok, source, prefix + field, expected, got)
// with got printed by format_value (digits 0) or with `digits` significant digits.
struct SettingCheck {
  std::string source;
  std::string prefix;
  int digits = 0;
  void operator()(bool ok, const std::string& field, const std::string& expected, double got) const;
};

// Exit code of the CLI for bad input (usage, files, fields).
inline constexpr int kExitBadInput = 2;
// Exit code of the CLI for a runtime failure (a full disk, a failed child run, a diverged model).
inline constexpr int kExitRuntime = 1;

}  // namespace pinnpc
