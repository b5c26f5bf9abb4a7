#pragma once
// Internal helper of the locomotion settings' validate(): one-line "expected …, got …" errors.
#include <cmath>
#include <string>

#include "common/error.hpp"

namespace pinnpc::locomotion::detail {

// Throws InputError(settings, field, "expected <expected>, got <got>") unless `ok`, got with
// 6 significant digits (common/error.hpp's require_setting).
inline void require(bool ok, const char* settings, const std::string& field, const char* expected,
                    double got) {
  require_setting(ok, settings, field, expected, got, 6);
}

inline bool finite(double v) { return std::isfinite(v); }

}  // namespace pinnpc::locomotion::detail
