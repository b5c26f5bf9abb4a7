#pragma once
// A small RAII layer over the HDF5 C API for the project's self-describing files
// (datasets and PINN models, readable with h5py). Errors of a file read throw InputError naming
// the file and the object path; errors of a write throw WriteError with the system's reason. Arrays are stored row-major (C order) as h5py reads them. Objects are
// created without HDF5's object timestamps, so the same content gives byte-identical files.
#include <cstdint>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace pinnpc::h5 {

using hid = std::int64_t;  // hid_t

// An open group or file (the file is the root group "/").
class Group {
 public:
  Group(hid id, std::string file, std::string path) : id_(id), file_(std::move(file)), path_(std::move(path)) {}
  Group(const Group&) = delete;
  Group& operator=(const Group&) = delete;
  Group(Group&& o) noexcept;
  Group& operator=(Group&& o) noexcept;
  virtual ~Group();

  Group create_group(const std::string& name) const;
  Group open_group(const std::string& name) const;  // throws if missing
  bool has(const std::string& name) const;           // a child link of that name exists
  std::vector<std::string> children() const;         // names of child links, sorted

  // Datasets: rows × cols doubles (cols = 1 and rank 1 if `vector`), row-major.
  void write_matrix(const std::string& name, const double* data, std::size_t rows, std::size_t cols) const;
  void write_vector(const std::string& name, const std::vector<double>& v) const;
  void write_int_vector(const std::string& name, const std::vector<std::int64_t>& v) const;
  // rows × cols 64-bit integers, row-major (e.g. per-sample flags).
  void write_int_matrix(const std::string& name, const std::int64_t* data, std::size_t rows, std::size_t cols) const;
  // Reads a rank-1 or rank-2 double dataset; `rows`, `cols` receive its shape (cols = 1 for rank 1).
  std::vector<double> read_matrix(const std::string& name, std::size_t& rows, std::size_t& cols) const;
  std::vector<double> read_vector(const std::string& name) const;
  std::vector<std::int64_t> read_int_vector(const std::string& name) const;
  // Reads a rank-1 or rank-2 integer dataset; `rows`, `cols` receive its shape.
  std::vector<std::int64_t> read_int_matrix(const std::string& name, std::size_t& rows, std::size_t& cols) const;

  // Attributes on this group.
  void set_attr(const std::string& name, double v) const;
  void set_attr(const std::string& name, std::int64_t v) const;
  void set_attr(const std::string& name, const std::string& v) const;
  void set_attr(const std::string& name, const std::vector<double>& v) const;
  bool has_attr(const std::string& name) const;
  double attr_double(const std::string& name) const;
  std::int64_t attr_int(const std::string& name) const;
  std::string attr_string(const std::string& name) const;
  std::vector<double> attr_doubles(const std::string& name) const;

  // Attributes on a dataset of this group (e.g. units).
  void set_dataset_attr(const std::string& dataset, const std::string& name, const std::string& v) const;
  std::string dataset_attr_string(const std::string& dataset, const std::string& name) const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string child_path(const std::string& name) const;
  [[noreturn]] void fail(const std::string& name, const std::string& what) const;
  // A failed write (a full disk, a file too large): throws WriteError (common/file_util.hpp)
  // "FILE: cannot write: PATH: WHAT (the system's reason)" — a runtime failure, not bad input.
  [[noreturn]] void write_fail(const std::string& name, const std::string& what) const;

 protected:
  hid id_ = -1;
  std::string file_, path_;
};

// `what` with the system's reason of the last failed HDF5 call appended when the error stack
// holds one: "cannot write dataset (No space left on device)".
std::string system_reason(const std::string& what);

class File : public Group {
 public:
  // Creates (truncates) a file for writing; write to a temporary path and rename
  // (common/file_util.hpp write_atomic_with) so readers never see half a file.
  static File create(const std::string& path);
  // Opens an existing file read-only; throws InputError(path, "", "file not found" | "not an HDF5 file").
  static File open(const std::string& path);
  File(File&&) noexcept = default;
  ~File() override;
  // Flushes and closes (throws on failure); the destructor closes silently.
  void close();

 private:
  using Group::Group;
};

}  // namespace pinnpc::h5
