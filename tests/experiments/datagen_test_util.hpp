#pragma once
// Helpers of the datagen tests (tests/experiments/test_dataset_generate.cpp,
// tests/experiments/test_datagen_dither.cpp): quiet options, removing a dataset with its
// metrics file, and the message of an expected error.
#include <exception>
#include <filesystem>
#include <functional>
#include <string>

#include "experiments/datagen/datagen.hpp"

namespace pinnpc::testing {

// Datagen options writing `out` with `threads` workers, no progress bar, no fall log.
inline experiments::DatagenOptions quiet_datagen_options(const std::string& out, int threads) {
  experiments::DatagenOptions o;
  o.out = out;
  o.threads = threads;
  o.progress = false;
  o.log_falls = false;
  return o;
}

inline void remove_with_metrics(const std::string& h5) {
  std::filesystem::remove(h5);
  std::filesystem::remove(experiments::metrics_path(h5, ""));
}

// The what() of the exception f throws, or "(no error)".
inline std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace pinnpc::testing
