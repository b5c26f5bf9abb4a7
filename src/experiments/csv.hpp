#pragma once
// CSV artifacts of the experiment commands: a header line, then fixed-width numeric rows,
// written atomically (temporary file, then rename).
#include <array>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "common/file_util.hpp"

namespace pinnpc::experiments {

template <std::size_t N>
void write_csv_atomic(const std::filesystem::path& path, const std::string& header,
                      const std::vector<std::array<double, N>>& rows) {
  std::ostringstream csv;
  csv.precision(9);
  csv << header << '\n';
  for (const auto& row : rows) {
    for (std::size_t c = 0; c < N; ++c) csv << (c ? "," : "") << row[c];
    csv << '\n';
  }
  write_file_atomic(path, csv.str());
}

}  // namespace pinnpc::experiments
