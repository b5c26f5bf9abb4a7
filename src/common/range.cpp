#include "common/range.hpp"

#include <vector>

#include "common/error.hpp"

namespace pinnpc {

Range get_range(const ConfigNode& n, const std::string& key, double min, double max, const Range& fallback) {
  if (!n.has(key)) {
    n.node_opt(key);
    return fallback;
  }
  Range r;
  if (n.node(key).is_scalar()) {
    r.lo = r.hi = n.get_double(key);
  } else {
    const std::vector<double> v = n.get_doubles(key, 2);
    r.lo = v[0];
    r.hi = v[1];
  }
  const auto interval = [](double lo, double hi) { return "[" + format_value(lo) + ", " + format_value(hi) + "]"; };
  if (!(r.lo <= r.hi)) n.fail(key, "expected [lo, hi] with lo <= hi, got " + interval(r.lo, r.hi));
  if (!(r.lo >= min && r.hi <= max))
    n.fail(key, "expected a range inside " + interval(min, max) + ", got " + interval(r.lo, r.hi));
  return r;
}

}  // namespace pinnpc
