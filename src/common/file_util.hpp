#pragma once
// Files that users keep are written atomically: to a temporary file beside the target,
// then renamed, so a crash or a bad input never leaves a half-written file.
#include <filesystem>
#include <functional>
#include <string>

namespace pinnpc {

// A fresh temporary path beside `path` (same directory, so that a rename onto `path` is
// atomic): `path` + ".tmp" + a random number. Nothing is created.
std::filesystem::path temp_sibling(const std::filesystem::path& path);
// Writes `content` to `path` atomically (temporary file + rename). Throws std::runtime_error.
void write_file_atomic(const std::filesystem::path& path, const std::string& content);
// Calls `writer(tmp_path)` to produce the file at a temporary path, then renames it to `path`.
// The temporary file is removed if `writer` throws.
void write_atomic_with(const std::filesystem::path& path,
                       const std::function<void(const std::filesystem::path&)>& writer);
// Creates the directory (and parents) if missing.
void ensure_dir(const std::filesystem::path& dir);
// Checks, without creating or writing anything, that `dir` is an output directory a command
// can write: an existing writable directory, or a missing one whose nearest existing ancestor
// is a writable directory. Throws InputError(dir, "", "expected a writable directory, got …")
// (a regular file, a path under a regular file, no write permission, a read-only file system).
void require_output_dir(const std::filesystem::path& dir);

}  // namespace pinnpc
