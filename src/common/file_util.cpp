#include "common/file_util.hpp"

#include <fstream>
#include <random>
#include <stdexcept>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/error.hpp"

namespace pinnpc {

std::filesystem::path temp_sibling(const std::filesystem::path& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ static_cast<unsigned>(getpid()));
  auto tmp = path;
  tmp += ".tmp" + std::to_string(rng() % 1000000000ULL);
  return tmp;
}

void ensure_dir(const std::filesystem::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error(dir.string() + ": cannot create directory: " + ec.message());
}

void require_output_dir(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  const auto fail = [&](const std::string& got) {
    throw InputError(dir.string(), "", "expected a writable directory, got " + got);
  };
  const auto kind = [](const fs::file_status& st) {
    return fs::is_regular_file(st) ? std::string("a regular file") : std::string("a file that is not a directory");
  };
  if (dir.empty()) fail("an empty path");
  std::error_code ec;
  fs::path p = dir;
  const fs::file_status own = fs::status(p, ec);
  if (fs::exists(own) && !fs::is_directory(own)) fail(kind(own));
  // The directory itself, or the nearest ancestor that exists (where it would be created).
  while (!fs::exists(fs::status(p, ec))) {
    const fs::path parent = p.has_relative_path() && p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (parent == p) break;
    p = parent;
  }
  const fs::file_status st = fs::status(p, ec);
  if (!fs::is_directory(st)) fail("a path under " + kind(st) + " (" + p.string() + ")");
  if (access(p.c_str(), W_OK | X_OK) != 0) {
    const std::string why = std::strerror(errno);
    fail(p == dir ? "a directory that cannot be written (" + why + ")"
                  : "a path that cannot be created in " + p.string() + " (" + why + ")");
  }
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
