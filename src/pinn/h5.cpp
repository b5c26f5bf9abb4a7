#include "pinn/h5.hpp"

#include "common/file_util.hpp"

#include <hdf5.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>

namespace pinnpc::h5 {

namespace {

// Before any other HDF5 call: no library shutdown at exit (every file is closed by its owner;
// after a close that failed, e.g. on a full disk, HDF5 1.10's shutdown would close the
// half-closed file again and crash in H5F__close_cb). Then silences HDF5's own error printing;
// errors are reported through InputError and WriteError.
struct QuietErrors {
  QuietErrors() {
    H5dont_atexit();
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  }
};
const QuietErrors kQuiet;

struct Handle {  // closes an HDF5 id with the matching function
  hid_t id;
  herr_t (*close)(hid_t);
  ~Handle() {
    if (id >= 0) close(id);
  }
};

// Creation property list of `cls` (file, group or dataset) without object timestamps: HDF5
// records access/modification/change/birth times in every object header by default, which
// makes two writes of the same content differ. Files are byte-identical functions of their
// content.
Handle untimed_plist(hid_t cls) {
  Handle p{H5Pcreate(cls), H5Pclose};
  H5Pset_obj_track_times(p.id, 0);
  return p;
}

// The system's reason for the failure on HDF5's error stack: the file driver records the errno of
// a failed write or flush ("…, errno = 28, error message = 'No space left on device', …").
std::string system_errno_on_stack() {
  int found = 0;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        const char* at = e->desc ? std::strstr(e->desc, "errno = ") : nullptr;
        if (at && *static_cast<int*>(out) == 0) *static_cast<int*>(out) = std::atoi(at + 8);
        return 0;
      },
      &found);
  return found > 0 ? system_error_text(found) : std::string();
}

}  // namespace

std::string system_reason(const std::string& what) {
  const std::string why = system_errno_on_stack();
  return why.empty() ? what : what + " (" + why + ")";
}

Group::Group(Group&& o) noexcept : id_(o.id_), file_(std::move(o.file_)), path_(std::move(o.path_)) { o.id_ = -1; }
Group& Group::operator=(Group&& o) noexcept {
  std::swap(id_, o.id_);
  std::swap(file_, o.file_);
  std::swap(path_, o.path_);
  return *this;
}
Group::~Group() {
  if (id_ >= 0 && H5Iget_type(id_) == H5I_GROUP) H5Gclose(id_);
}

std::string Group::child_path(const std::string& name) const {
  return path_ == "/" ? "/" + name : path_ + "/" + name;
}

void Group::fail(const std::string& name, const std::string& what) const {
  throw InputError(file_, name.empty() ? path_ : child_path(name), what);
}

void Group::write_fail(const std::string& name, const std::string& what) const {
  throw WriteError(file_ + ": cannot write: " + (name.empty() ? path_ : child_path(name)) + ": " + system_reason(what));
}

Group Group::create_group(const std::string& name) const {
  const Handle gcpl = untimed_plist(H5P_GROUP_CREATE);
  const hid_t g = H5Gcreate2(id_, name.c_str(), H5P_DEFAULT, gcpl.id, H5P_DEFAULT);
  if (g < 0) write_fail(name, "cannot create group");
  return Group(g, file_, child_path(name));
}

Group Group::open_group(const std::string& name) const {
  if (!has(name)) fail(name, "expected a group, got nothing");
  const hid_t g = H5Gopen2(id_, name.c_str(), H5P_DEFAULT);
  if (g < 0) fail(name, "expected a group");
  return Group(g, file_, child_path(name));
}

bool Group::has(const std::string& name) const { return H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0; }

std::vector<std::string> Group::children() const {
  std::vector<std::string> names;
  H5Literate(
      id_, H5_INDEX_NAME, H5_ITER_INC, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->emplace_back(name);
        return 0;
      },
      &names);
  std::sort(names.begin(), names.end());
  return names;
}

namespace {
// Creates dataset `name` of rank 1 or 2 in `group` (without object timestamps, so files are
// byte-reproducible) and writes `data`.
void write_dataset(const Group& group, hid_t parent, const std::string& name, int rank, const hsize_t* dims,
                   hid_t file_type, hid_t mem_type, const void* data) {
  Handle space{H5Screate_simple(rank, dims, nullptr), H5Sclose};
  const Handle dcpl = untimed_plist(H5P_DATASET_CREATE);
  Handle ds{H5Dcreate2(parent, name.c_str(), file_type, space.id, H5P_DEFAULT, dcpl.id, H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) group.write_fail(name, "cannot create dataset");
  const hsize_t count = rank == 1 ? dims[0] : dims[0] * dims[1];
  if (count > 0 && H5Dwrite(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
    group.write_fail(name, "cannot write dataset");
}
}  // namespace

void Group::write_matrix(const std::string& name, const double* data, std::size_t rows, std::size_t cols) const {
  const hsize_t dims[2] = {rows, cols};
  write_dataset(*this, id_, name, 2, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, data);
}

void Group::write_vector(const std::string& name, const std::vector<double>& v) const {
  const hsize_t dims[1] = {v.size()};
  write_dataset(*this, id_, name, 1, dims, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data());
}

void Group::write_int_vector(const std::string& name, const std::vector<std::int64_t>& v) const {
  const hsize_t dims[1] = {v.size()};
  write_dataset(*this, id_, name, 1, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, v.data());
}

void Group::write_int_matrix(const std::string& name, const std::int64_t* data, std::size_t rows,
                             std::size_t cols) const {
  const hsize_t dims[2] = {rows, cols};
  write_dataset(*this, id_, name, 2, dims, H5T_STD_I64LE, H5T_NATIVE_INT64, data);
}

namespace {

// Dataset `name` of `g` (group id `gid`) read as `mem_type` into T values, row-major; `rows`,
// `cols` receive its shape (cols = 1 for rank 1). Fails with `type_error` unless
// accepts(its type class).
template <typename T, typename AcceptsClass>
std::vector<T> read_dataset(const Group& g, hid_t gid, const std::string& name, hid_t mem_type, AcceptsClass accepts,
                            const char* type_error, std::size_t& rows, std::size_t& cols) {
  if (!g.has(name)) g.fail(name, "expected a dataset, got nothing");
  Handle ds{H5Dopen2(gid, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) g.fail(name, "expected a dataset");
  Handle type{H5Dget_type(ds.id), H5Tclose};
  if (!accepts(H5Tget_class(type.id))) g.fail(name, type_error);
  Handle space{H5Dget_space(ds.id), H5Sclose};
  const int rank = H5Sget_simple_extent_ndims(space.id);
  if (rank < 1 || rank > 2) g.fail(name, "expected a 1- or 2-dimensional dataset, got rank " + std::to_string(rank));
  hsize_t dims[2] = {0, 1};
  H5Sget_simple_extent_dims(space.id, dims, nullptr);
  rows = dims[0];
  cols = rank == 2 ? dims[1] : 1;
  std::vector<T> out(rows * cols);
  if (!out.empty() && H5Dread(ds.id, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    g.fail(name, "cannot read dataset");
  return out;
}

}  // namespace

std::vector<std::int64_t> Group::read_int_matrix(const std::string& name, std::size_t& rows,
                                                 std::size_t& cols) const {
  return read_dataset<std::int64_t>(
      *this, id_, name, H5T_NATIVE_INT64, [](H5T_class_t c) { return c == H5T_INTEGER; }, "expected an integer dataset",
      rows, cols);
}

std::vector<double> Group::read_matrix(const std::string& name, std::size_t& rows, std::size_t& cols) const {
  return read_dataset<double>(
      *this, id_, name, H5T_NATIVE_DOUBLE, [](H5T_class_t c) { return c == H5T_FLOAT || c == H5T_INTEGER; },
      "expected a numeric dataset", rows, cols);
}

std::vector<double> Group::read_vector(const std::string& name) const {
  std::size_t r = 0, c = 0;
  auto v = read_matrix(name, r, c);
  if (c != 1) fail(name, "expected a 1-dimensional dataset, got " + std::to_string(r) + "×" + std::to_string(c));
  return v;
}

std::vector<std::int64_t> Group::read_int_vector(const std::string& name) const {
  if (!has(name)) fail(name, "expected a dataset, got nothing");
  Handle ds{H5Dopen2(id_, name.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(name, "expected a dataset");
  Handle space{H5Dget_space(ds.id), H5Sclose};
  if (H5Sget_simple_extent_ndims(space.id) != 1) fail(name, "expected a 1-dimensional dataset");
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space.id, &n, nullptr);
  std::vector<std::int64_t> out(n);
  if (n > 0 && H5Dread(ds.id, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()) < 0)
    fail(name, "cannot read dataset");
  return out;
}

namespace {
void write_attr(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, const void* data,
                hsize_t n, const Group& g) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle space{n == 0 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, nullptr), H5Sclose};
  Handle a{H5Acreate2(obj, name.c_str(), file_type, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  if (a.id < 0 || H5Awrite(a.id, mem_type, data) < 0) g.write_fail("", "cannot write attribute '" + name + "'");
}

void write_string_attr(hid_t obj, const std::string& name, const std::string& v, const Group& g) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  Handle type{H5Tcopy(H5T_C_S1), H5Tclose};
  H5Tset_size(type.id, std::max<std::size_t>(1, v.size()));
  H5Tset_strpad(type.id, H5T_STR_NULLPAD);
  H5Tset_cset(type.id, H5T_CSET_UTF8);
  Handle space{H5Screate(H5S_SCALAR), H5Sclose};
  Handle a{H5Acreate2(obj, name.c_str(), type.id, space.id, H5P_DEFAULT, H5P_DEFAULT), H5Aclose};
  const std::string padded = v.empty() ? std::string(1, '\0') : v;
  if (a.id < 0 || H5Awrite(a.id, type.id, padded.data()) < 0) g.write_fail("", "cannot write attribute '" + name + "'");
}

std::string read_string_attr(hid_t obj, const std::string& name, const Group& g, const std::string& where) {
  if (H5Aexists(obj, name.c_str()) <= 0) g.fail(where, "expected attribute '" + name + "', got nothing");
  Handle a{H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_STRING) g.fail(where, "expected attribute '" + name + "' to be a string");
  if (H5Tis_variable_str(type.id) > 0) {
    Handle mem{H5Tcopy(H5T_C_S1), H5Tclose};
    H5Tset_size(mem.id, H5T_VARIABLE);
    char* s = nullptr;
    if (H5Aread(a.id, mem.id, &s) < 0) g.fail(where, "cannot read attribute '" + name + "'");
    std::string out = s ? s : "";
    H5free_memory(s);
    return out;
  }
  const std::size_t n = H5Tget_size(type.id);
  std::string out(n, '\0');
  if (H5Aread(a.id, type.id, out.data()) < 0) g.fail(where, "cannot read attribute '" + name + "'");
  out.resize(std::strlen(out.c_str()));
  return out;
}

std::vector<double> read_double_attr(hid_t obj, const std::string& name, const Group& g) {
  if (H5Aexists(obj, name.c_str()) <= 0) g.fail("", "expected attribute '" + name + "', got nothing");
  Handle a{H5Aopen(obj, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  const auto cls = H5Tget_class(type.id);
  if (cls != H5T_FLOAT && cls != H5T_INTEGER) g.fail("", "expected attribute '" + name + "' to be numeric");
  Handle space{H5Aget_space(a.id), H5Sclose};
  const hssize_t n = H5Sget_simple_extent_npoints(space.id);
  std::vector<double> out(static_cast<std::size_t>(std::max<hssize_t>(n, 1)));
  if (H5Aread(a.id, H5T_NATIVE_DOUBLE, out.data()) < 0) g.fail("", "cannot read attribute '" + name + "'");
  return out;
}
}  // namespace

void Group::set_attr(const std::string& name, double v) const {
  write_attr(id_, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &v, 0, *this);
}
void Group::set_attr(const std::string& name, std::int64_t v) const {
  write_attr(id_, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &v, 0, *this);
}
void Group::set_attr(const std::string& name, const std::string& v) const { write_string_attr(id_, name, v, *this); }
void Group::set_attr(const std::string& name, const std::vector<double>& v) const {
  if (v.empty()) fail("", "attribute '" + name + "' must not be empty");
  write_attr(id_, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, v.data(), v.size(), *this);
}
bool Group::has_attr(const std::string& name) const { return H5Aexists(id_, name.c_str()) > 0; }
double Group::attr_double(const std::string& name) const {
  const auto v = read_double_attr(id_, name, *this);
  if (v.size() != 1) fail("", "expected attribute '" + name + "' to be a scalar");
  return v[0];
}
std::int64_t Group::attr_int(const std::string& name) const {
  if (H5Aexists(id_, name.c_str()) <= 0) fail("", "expected attribute '" + name + "', got nothing");
  Handle a{H5Aopen(id_, name.c_str(), H5P_DEFAULT), H5Aclose};
  Handle type{H5Aget_type(a.id), H5Tclose};
  if (H5Tget_class(type.id) != H5T_INTEGER) fail("", "expected attribute '" + name + "' to be an integer");
  std::int64_t v = 0;
  if (H5Aread(a.id, H5T_NATIVE_INT64, &v) < 0) fail("", "cannot read attribute '" + name + "'");
  return v;
}
std::string Group::attr_string(const std::string& name) const { return read_string_attr(id_, name, *this, ""); }
std::vector<double> Group::attr_doubles(const std::string& name) const { return read_double_attr(id_, name, *this); }

void Group::set_dataset_attr(const std::string& dataset, const std::string& name, const std::string& v) const {
  Handle ds{H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(dataset, "expected a dataset");
  write_string_attr(ds.id, name, v, *this);
}
std::string Group::dataset_attr_string(const std::string& dataset, const std::string& name) const {
  if (!has(dataset)) fail(dataset, "expected a dataset, got nothing");
  Handle ds{H5Dopen2(id_, dataset.c_str(), H5P_DEFAULT), H5Dclose};
  if (ds.id < 0) fail(dataset, "expected a dataset");
  return read_string_attr(ds.id, name, *this, dataset);
}

File File::create(const std::string& path) {
  const Handle fcpl = untimed_plist(H5P_FILE_CREATE);
  const hid_t f = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.id, H5P_DEFAULT);
  if (f < 0) throw WriteError(path + ": cannot write: " + system_reason("cannot create the HDF5 file"));
  return File(f, path, "/");
}

File File::open(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "file not found");
  if (H5Fis_hdf5(path.c_str()) <= 0) throw InputError(path, "", "expected an HDF5 file");
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) throw InputError(path, "", "cannot open HDF5 file");
  return File(f, path, "/");
}

void File::close() {
  if (id_ < 0) return;
  const herr_t rc = H5Fclose(id_);
  id_ = -1;
  if (rc < 0) throw WriteError(file_ + ": cannot write: " + system_reason("cannot close the HDF5 file"));
}

File::~File() {
  if (id_ >= 0) H5Fclose(id_);
  id_ = -1;
}

}  // namespace pinnpc::h5
