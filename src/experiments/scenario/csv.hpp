#pragma once
// CSV artifacts of the experiment commands: a header line, then numeric rows (9 significant
// digits; a NaN, e.g. the contact forces of a tick where the simulation diverged, is an empty
// field; ±inf stays, where a column documents it), the text a caller writes atomically
// (common/file_util.hpp write_files_atomic).
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace pinnpc::experiments {

template <std::size_t N>
std::string csv_text(const std::string& header, const std::vector<std::array<double, N>>& rows) {
  std::ostringstream csv;
  csv.precision(9);
  csv << header << '\n';
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < N; ++c) {
      if (c) csv << ',';
      if (!std::isnan(row[c])) csv << row[c];
    }
    csv << '\n';
  }
  return csv.str();
}

}  // namespace pinnpc::experiments
