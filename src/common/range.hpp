#pragma once
// A closed interval of a config's seeded draws (datagen's payloads and commands, the trials'
// payloads, references, pushes and payload changes) and its key in a config file.
#include <string>

#include "common/yaml_util.hpp"

namespace pinnpc {

struct Range {
  double lo = 0.0, hi = 0.0;  // closed interval, lo ≤ hi
  double at(double u) const { return lo + (hi - lo) * u; }  // u ∈ [0, 1)
};

// A range key of a config: absent → fallback; a number (lo = hi) or [lo, hi] with lo ≤ hi, inside
// [min, max] (InputError naming the file and key otherwise).
Range get_range(const ConfigNode& n, const std::string& key, double min, double max, const Range& fallback);

}  // namespace pinnpc
