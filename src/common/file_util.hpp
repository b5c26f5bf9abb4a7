#pragma once
// Where the commands write, and how.
//
// - OutputCheck: the one check of a command's output paths, before any work (every command).
// - Files that users keep are written atomically: to a temporary file beside the target, then
//   renamed, so a crash, a full disk or a bad input never leaves a half-written file. A write
//   that fails throws WriteError naming the target (never the temporary name) and the system's
//   reason ("No space left on device"); the temporary is removed. While a temporary exists it
//   is registered with the interrupt cleanup (common/interrupt.hpp): SIGINT/SIGTERM remove it.
// - Directories a command creates are recorded; main() removes those still empty when the
//   command fails (remove_created_empty_dirs), so a refused or failed run leaves no folder.
// - DirLock: one writer per campaign folder.
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace pinnpc {

// A write that failed at run time (the CLI's exit code 1): "PATH: cannot write: REASON".
class WriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The outputs of one command and the inputs they must not overwrite. check() throws
// InputError(PATH, OPTION, "expected …, got …") for the first output refused:
//   - an empty path (`--out ''`);
//   - a name too long for its temporary sibling (a component over 240 bytes, a path over
//     4000 bytes);
//   - a path the system cannot resolve (a symbolic-link loop, a dangling link, a component that
//     is a file, a directory that cannot be searched);
//   - a pseudo file system (/proc, /sys, cgroup);
//   - a directory where a file is to be written, or a file where a directory is;
//   - no write permission in the directory that would hold it (or a read-only file system);
//   - a path equal to an input (the same file, also through links) or to another output.
// Nothing is created or written.
class OutputCheck {
 public:
  // A file the command reads.
  OutputCheck& input(const std::string& option, const std::filesystem::path& file);
  // A file the command writes (atomically, beside itself; its directory created if missing).
  OutputCheck& file(const std::string& option, const std::filesystem::path& file);
  // A directory the command writes into (created if missing) and the names it writes there.
  OutputCheck& dir(const std::string& option, const std::filesystem::path& dir, std::vector<std::string> names = {});
  void check() const;

 private:
  struct Entry {
    std::string option;
    std::filesystem::path path;
  };
  struct Dir {
    std::string option;
    std::filesystem::path path;
    std::vector<std::string> names;
  };
  std::vector<Entry> inputs_, files_;
  std::vector<Dir> dirs_;
};

// A fresh temporary path beside `path` (same directory, so that a rename onto `path` is
// atomic): `path` + ".tmp" + a random number of at most 9 digits. Nothing is created.
std::filesystem::path temp_sibling(const std::filesystem::path& path);

// Writes `content` to `path` atomically (temporary file + rename). Throws WriteError.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
// Writes every (path, content) atomically and together: all the temporaries first, then the
// renames in order. If a write fails (a full disk) no target changes and the temporaries are
// removed; a rename that fails (the target is a directory) stops there. Throws WriteError.
void write_files_atomic(const std::vector<std::pair<std::filesystem::path, std::string>>& files);
// The same for files each produced by a writer called with its temporary path (writers'
// exceptions as write_atomic_with's).
using FileWriter = std::function<void(const std::filesystem::path&)>;
void write_files_atomic_with(const std::vector<std::pair<std::filesystem::path, FileWriter>>& files);
// The writer of a text file: `content` to the path it is given (WriteError with errno's reason).
FileWriter text_writer(std::string content);
// Calls `writer(tmp_path)` to produce the file at a temporary path, then renames it to `path`.
// The temporary is removed if `writer` throws; an InputError passes unchanged, any other
// exception becomes WriteError("PATH: cannot write: WHAT", the temporary's name in WHAT
// replaced by PATH).
void write_atomic_with(const std::filesystem::path& path, const FileWriter& writer);

// Creates the directory (and parents) if missing, recording the ones it created. Throws
// WriteError "DIR: cannot create directory: REASON".
void ensure_dir(const std::filesystem::path& dir);
// Removes, deepest first, the directories ensure_dir created in this process that are still
// empty (main calls it when a command fails).
void remove_created_empty_dirs();

// "errno N" of the system as text: strerror (thread-safe).
std::string system_error_text(int errno_value);

// A file of the checkout `source_dir` (a build's PINNPC_SOURCE_DIR): `path` as given if it exists
// from the working directory or is absolute, else `source_dir / path` if that exists, else `path`
// (so that the error names what the user gave).
std::string checkout_file(const std::string& path, const std::string& source_dir);

// An exclusive lock on the folder `dir` (created if missing) for the life of the object:
// flock on DIR/.lock, which records the holder's pid and `what`. The lock is never inherited by
// child processes and ends with the process however it ends (a kill too). Throws
// std::runtime_error "DIR: in use by another pinnpc WHAT (pid N); wait for it to end or use
// another folder" when another process holds it.
class DirLock {
 public:
  DirLock(const std::filesystem::path& dir, const std::string& what);
  DirLock(const DirLock&) = delete;
  DirLock& operator=(const DirLock&) = delete;
  ~DirLock();

 private:
  int fd_ = -1;
};

}  // namespace pinnpc
