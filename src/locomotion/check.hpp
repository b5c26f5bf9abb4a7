#pragma once
// Internal helper of the locomotion settings' validate(): one-line "expected …, got …" errors.
#include <cmath>
#include <cstdio>
#include <string>

#include "common/error.hpp"

namespace pinnpc::locomotion::detail {

inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// Throws InputError(settings, field, "expected <expected>, got <got>") unless `ok`.
inline void require(bool ok, const char* settings, const std::string& field, const char* expected,
                    double got) {
  if (!ok) throw InputError(settings, field, std::string("expected ") + expected + ", got " + number(got));
}

inline bool finite(double v) { return std::isfinite(v); }

}  // namespace pinnpc::locomotion::detail
