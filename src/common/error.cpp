#include "common/error.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "common/text.hpp"

namespace pinnpc {

namespace {
std::string compose(const std::string& file, const std::string& field, const std::string& what) {
  std::string s = file;
  if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
  s += (s.empty() ? "" : ": ") + what;
  return printable(s);
}

// Length of the valid UTF-8 sequence at s[i] that is a printable character (not a C1 control,
// U+0080–U+009F); 0 if there is none.
std::size_t printable_utf8(const std::string& s, std::size_t i) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char c = b(i);
  std::size_t n = 0;
  unsigned cp = 0;
  if (c >= 0xC2 && c <= 0xDF) n = 2, cp = c & 0x1Fu;
  else if (c >= 0xE0 && c <= 0xEF) n = 3, cp = c & 0x0Fu;
  else if (c >= 0xF0 && c <= 0xF4) n = 4, cp = c & 0x07u;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0u) != 0x80u) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3Fu);
  }
  const bool overlong = (n == 3 && cp < 0x800) || (n == 4 && cp < 0x10000);
  if (overlong || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF) || (cp >= 0x80 && cp <= 0x9F)) return 0;
  return n;
}
}  // namespace

std::string printable(const std::string& text) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c == '\n' || c == '\r') {  // one line: the CLI prints an error on a single line
      out += ' ';
      ++i;
    } else if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++i;
    } else if (const std::size_t n = c >= 0x80 ? printable_utf8(text, i) : 0; n > 0) {
      out.append(text, i, n);
      i += n;
    } else {  // a control byte (ESC, BEL, DEL, …), a C1 control or a byte that is not UTF-8
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 0xF];
      ++i;
    }
  }
  return out;
}

InputError::InputError(const std::string& file, const std::string& field, const std::string& what)
    : std::runtime_error(compose(file, field, what)), file_(file), field_(field) {}

std::string format_value(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  // The fewest significant digits that read back as v, in fixed notation for 1e-4 ≤ |v| < 1e17
  // (230, not 2.3e+02): 0.0005, 225.0001, 0.3333333333333333; 1e-05 and 1e+20 outside.
  char b[32];
  const bool fixed = std::abs(v) >= 1e-4 && std::abs(v) < 1e17;
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(b, sizeof b, "%.*g", digits, v);
    if (std::strtod(b, nullptr) == v && !(fixed && std::strchr(b, 'e'))) break;
  }
  return b;
}

void require_setting(bool ok, const std::string& source, const std::string& field, const std::string& expected,
                     double got) {
  if (!ok) throw InputError(source, field, "expected " + expected + ", got " + format_value(got));
}

void require_setting(bool ok, const std::string& source, const std::string& field, const std::string& expected,
                     double got, int digits) {
  if (!ok) throw InputError(source, field, "expected " + expected + ", got " + format_general(got, digits));
}

void SettingCheck::operator()(bool ok, const std::string& field, const std::string& expected, double got) const {
  if (ok) return;
  if (digits > 0)
    require_setting(false, source, prefix + field, expected, got, digits);
  else
    require_setting(false, source, prefix + field, expected, got);
}

}  // namespace pinnpc
