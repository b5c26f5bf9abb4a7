#include "common/file_util.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <unistd.h>

namespace pinnpc {

namespace {
std::filesystem::path temp_sibling(const std::filesystem::path& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ static_cast<unsigned>(getpid()));
  auto tmp = path;
  tmp += ".tmp" + std::to_string(rng() % 1000000000ULL);
  return tmp;
}
}  // namespace

void ensure_dir(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
}

void write_atomic_with(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path&)>& writer) {
  if (path.has_parent_path()) ensure_dir(path.parent_path());
  const auto tmp = temp_sibling(path);
  try {
    writer(tmp);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot write: " + ec.message());
  }
}

void write_file_atomic(const std::filesystem::path& path, const std::string& content) {
  write_atomic_with(path, [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    f << content;
    f.close();
    if (!f) throw std::runtime_error(tmp.string() + ": write failed");
  });
}

}  // namespace pinnpc
