#include "common/file_util.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/statfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <memory>
#include <mutex>
#include <random>

#include "common/error.hpp"
#include "common/interrupt.hpp"

namespace pinnpc {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxNameBytes = 240;   // NAME_MAX 255 less a temporary suffix (".tmp" + 9 digits)
constexpr std::size_t kMaxPathBytes = 4000;  // PATH_MAX 4096 less a file name inside a directory output

std::mutex g_dirs_mutex;
std::vector<fs::path> g_created_dirs;  // in creation order (parents first)

// Whether a and b name the same file: the same inode if both exist, else the same normalized path.
bool same_path(const fs::path& a, const fs::path& b) {
  std::error_code ea, eb;
  if (fs::exists(a, ea) && fs::exists(b, eb)) return fs::equivalent(a, b, ea);
  const fs::path ca = fs::weakly_canonical(fs::absolute(a, ea), ea);
  const fs::path cb = fs::weakly_canonical(fs::absolute(b, eb), eb);
  return !ea && !eb && ca == cb;
}

bool pseudo_file_system(const fs::path& p) {
  struct statfs st {};
  if (statfs(p.c_str(), &st) != 0) return false;
  switch (static_cast<unsigned long>(st.f_type)) {
    case 0x9fa0UL:      // PROC_SUPER_MAGIC
    case 0x62656572UL:  // SYSFS_MAGIC
    case 0x27e0ebUL:    // CGROUP_SUPER_MAGIC
    case 0x63677270UL:  // CGROUP2_SUPER_MAGIC
    case 0x64626720UL:  // DEBUGFS_MAGIC
      return true;
    default:
      return false;
  }
}

// The checks of one output path (a file if `is_dir` is false).
void check_output(const std::string& option, const fs::path& path, bool is_dir) {
  const auto fail = [&](const std::string& got) {
    throw InputError(path.string(), option,
                     std::string("expected ") + (is_dir ? "a writable directory" : "a writable file path") + ", got " + got);
  };
  if (path.empty()) fail("an empty path");
  if (path.string().size() > kMaxPathBytes)
    fail("a path of " + std::to_string(path.string().size()) + " bytes (at most " + std::to_string(kMaxPathBytes) + ")");
  for (const fs::path& part : path)
    if (part.string().size() > kMaxNameBytes)
      fail("a name of " + std::to_string(part.string().size()) + " bytes (at most " + std::to_string(kMaxNameBytes) + ")");
  // The path itself, then its nearest existing ancestor (where it would be created).
  fs::path p = path;
  for (bool own = true;; own = false) {
    std::error_code ec;
    const fs::file_status st = fs::status(p, ec);
    // ENOTDIR: a component is a file; the walk up names it.
    if (ec && ec.value() != ENOENT && ec.value() != ENOTDIR) {
      if (ec.value() == ELOOP) fail("a symbolic-link loop" + (own ? std::string() : " (" + p.string() + ")"));
      fail("a path the system cannot resolve (" + ec.message() + ")");
    }
    if (fs::exists(st)) {
      if (own && is_dir && !fs::is_directory(st))
        fail(fs::is_regular_file(st) ? "a regular file" : "a file that is not a directory");
      if (own && !is_dir && fs::is_directory(st)) fail("a directory");
      if (own && !is_dir && !fs::is_regular_file(st)) fail("a file that is not a regular file");
      if (!own && !fs::is_directory(st))
        fail("a path under " + std::string(fs::is_regular_file(st) ? "a regular file" : "a file that is not a directory") +
             " (" + p.string() + ")");
      break;
    }
    if (fs::is_symlink(fs::symlink_status(p, ec))) fail("a dangling symbolic link (" + p.string() + ")");
    const fs::path parent = p.has_relative_path() && p.has_parent_path() ? p.parent_path() : fs::path(".");
    if (parent == p) break;
    p = parent;
  }
  if (pseudo_file_system(p)) fail("a path on a pseudo file system (" + p.string() + ")");
  // A file is written beside itself: its directory must be writable.
  const bool in_self = is_dir && p == path;
  const fs::path writable = in_self || p != path ? p : (p.has_parent_path() ? p.parent_path() : fs::path("."));
  if (access(writable.c_str(), W_OK | X_OK) != 0) {
    const std::string why = system_error_text(errno);
    fail(in_self ? "a directory that cannot be written (" + why + ")"
                 : "a path that cannot be created in " + writable.string() + " (" + why + ")");
  }
}

// Writes `content` to the new file `tmp`; throws WriteError naming `target`.
void write_new_file(const fs::path& tmp, const fs::path& target, const std::string& content) {
  const auto fail = [&](int err) { throw WriteError(target.string() + ": cannot write: " + system_error_text(err)); };
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) fail(errno);
  std::size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      fail(err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) fail(errno);
}

void rename_or_throw(const fs::path& tmp, const fs::path& path) {
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw WriteError(path.string() + ": cannot write: " + system_error_text(errno));
}

}  // namespace

std::string system_error_text(int errno_value) { return std::error_code(errno_value, std::generic_category()).message(); }

OutputCheck& OutputCheck::input(const std::string& option, const fs::path& file) {
  inputs_.push_back({option, file});
  return *this;
}
OutputCheck& OutputCheck::file(const std::string& option, const fs::path& file) {
  files_.push_back({option, file});
  return *this;
}
OutputCheck& OutputCheck::dir(const std::string& option, const fs::path& dir, std::vector<std::string> names) {
  dirs_.push_back({option, dir, std::move(names)});
  return *this;
}

void OutputCheck::check() const {
  // Every file the command writes, with the option that names it.
  std::vector<Entry> written;
  for (const Dir& d : dirs_) {
    check_output(d.option, d.path, true);
    for (const std::string& n : d.names) written.push_back({d.option, d.path / n});
  }
  written.insert(written.end(), files_.begin(), files_.end());
  for (const Entry& f : files_) check_output(f.option, f.path, false);
  for (const Entry& f : files_)
    for (const Dir& d : dirs_)
      if (same_path(f.path, d.path))
        throw InputError(f.path.string(), f.option, "expected a file path other than the " + d.option + " directory, got it");
  for (std::size_t i = 0; i < written.size(); ++i) {
    const Entry& w = written[i];
    for (const Entry& in : inputs_)
      if (!in.path.empty() && same_path(w.path, in.path))
        throw InputError(w.path.string(), w.option,
                         "expected an output other than the inputs, got the " + in.option + " file (it would be overwritten)");
    for (std::size_t k = 0; k < i; ++k)
      if (same_path(w.path, written[k].path))
        throw InputError(w.path.string(), w.option, "expected an output of its own, got the " + written[k].option + " file");
  }
}

fs::path temp_sibling(const fs::path& path) {
  static thread_local std::mt19937_64 rng(std::random_device{}() ^ static_cast<unsigned>(getpid()));
  auto tmp = path;
  tmp += ".tmp" + std::to_string(rng() % 1000000000ULL);
  return tmp;
}

void ensure_dir(const fs::path& dir) {
  if (dir.empty()) return;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) return;
  std::vector<fs::path> missing;  // deepest first
  for (fs::path p = dir; !p.empty() && !fs::exists(fs::symlink_status(p, ec)); p = p.parent_path()) {
    missing.push_back(p);
    if (!p.has_relative_path() || !p.has_parent_path()) break;
  }
  fs::create_directories(dir, ec);
  if (ec) throw WriteError(dir.string() + ": cannot create directory: " + ec.message());
  std::lock_guard<std::mutex> lock(g_dirs_mutex);
  g_created_dirs.insert(g_created_dirs.end(), missing.rbegin(), missing.rend());
}

void remove_created_empty_dirs() {
  std::lock_guard<std::mutex> lock(g_dirs_mutex);
  for (auto it = g_created_dirs.rbegin(); it != g_created_dirs.rend(); ++it) ::rmdir(it->c_str());  // fails unless empty
  g_created_dirs.clear();
}

void write_files_atomic_with(const std::vector<std::pair<fs::path, FileWriter>>& files) {
  std::vector<fs::path> temps;
  std::vector<std::unique_ptr<TempPathGuard>> guards;
  const auto remove_temps = [&] {
    std::error_code ec;
    for (const fs::path& t : temps) fs::remove(t, ec);
  };
  for (const auto& [path, writer] : files) {
    if (path.has_parent_path()) ensure_dir(path.parent_path());
    temps.push_back(temp_sibling(path));
    guards.push_back(std::make_unique<TempPathGuard>(temps.back()));
    const fs::path& tmp = temps.back();
    try {
      writer(tmp);
    } catch (const InputError&) {
      remove_temps();
      throw;
    } catch (const std::exception& e) {
      remove_temps();
      std::string what = e.what();
      for (std::size_t at; (at = what.find(tmp.string())) != std::string::npos;)
        what.replace(at, tmp.string().size(), path.string());
      throw WriteError(what.rfind(path.string(), 0) == 0 ? what : path.string() + ": cannot write: " + what);
    }
  }
  try {
    for (std::size_t i = 0; i < files.size(); ++i) rename_or_throw(temps[i], files[i].first);
  } catch (...) {
    remove_temps();
    throw;
  }
}

void write_atomic_with(const fs::path& path, const FileWriter& writer) { write_files_atomic_with({{path, writer}}); }

FileWriter text_writer(std::string content) {
  return [content = std::move(content)](const fs::path& file) { write_new_file(file, file, content); };
}

void write_files_atomic(const std::vector<std::pair<fs::path, std::string>>& files) {
  std::vector<std::pair<fs::path, FileWriter>> writers;
  for (const auto& [path, content] : files) writers.emplace_back(path, text_writer(content));
  write_files_atomic_with(writers);
}

void write_file_atomic(const fs::path& path, const std::string& content) { write_files_atomic({{path, content}}); }

DirLock::DirLock(const fs::path& dir, const std::string& what) {
  ensure_dir(dir);
  const fs::path file = dir / ".lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd_ < 0) throw WriteError(file.string() + ": cannot write: " + system_error_text(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[256] = "";
    const ssize_t n = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK) throw WriteError(file.string() + ": cannot lock: " + system_error_text(err));
    std::string who = n > 0 ? std::string(holder, static_cast<std::size_t>(n)) : std::string("run");
    while (!who.empty() && (who.back() == '\n' || who.back() == ' ')) who.pop_back();
    throw std::runtime_error(dir.string() + ": in use by another pinnpc " + printable(who) +
                             "; wait for it to end or use another folder");
  }
  const std::string me = what + " (pid " + std::to_string(getpid()) + ")\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, me.data(), me.size(), 0) != static_cast<ssize_t>(me.size())) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    throw WriteError(file.string() + ": cannot write: " + system_error_text(err));
  }
}

DirLock::~DirLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::string checkout_file(const std::string& path, const std::string& source_dir) {
  if (std::filesystem::exists(path) || std::filesystem::path(path).is_absolute()) return path;
  const std::filesystem::path in_source = std::filesystem::path(source_dir) / path;
  return std::filesystem::exists(in_source) ? in_source.string() : path;
}

}  // namespace pinnpc
