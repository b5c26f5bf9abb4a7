#pragma once
// Internal helpers of the locomotion settings' validate(): one-line "expected …, got …" errors.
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

// The state estimators' settings (kf, attitude filter): "estimator settings: <field>: expected …", 9 digits.
inline const SettingCheck require_estimator{"estimator settings", "", 9};

}  // namespace pinnpc::locomotion::detail
