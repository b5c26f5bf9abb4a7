#include "common/shard.hpp"

#include <stdexcept>

#include "common/error.hpp"

namespace pinnpc {

Shard parse_shard(const std::string& text) {
  const auto bad = [&] {
    throw InputError("", "--shard", "expected i/n with 0 <= i < n, got '" + text + "'");
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) bad();
  Shard s;
  try {
    std::size_t used = 0;
    s.index = std::stoi(text.substr(0, slash), &used);
    if (used != slash) bad();
    const std::string rest = text.substr(slash + 1);
    s.count = std::stoi(rest, &used);
    if (used != rest.size()) bad();
  } catch (const std::logic_error&) {
    bad();
  }
  if (s.count < 1 || s.index < 0 || s.index >= s.count) bad();
  return s;
}

}  // namespace pinnpc
