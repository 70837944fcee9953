// The HDF5 layer over the C API (see hdf5_io.h). Every call's status is checked; the plain calls
// throw voxgrasp::Error naming the file, the dataset and HDF5's own reason from its error stack,
// the try_ calls report failure to their caller. Every public function starts with a QuietErrors.
#include "core/hdf5_io.h"

#include <hdf5.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cerrno>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_detail.h"
#include "core/hdf5_format.h"

namespace voxgrasp::h5 {

namespace {

using detail::Handle;
using detail::native_type;
using detail::QuietErrors;
using detail::reason;

// HDF5's atexit handler closes whatever is still open when the program exits. After a failed
// flush (a full disk, a file size limit) HDF5 1.10.8 keeps the file half-closed and that handler
// crashes in H5F__close_cb. Every file of this layer is closed by its owner before exit, so the
// handler is switched off; H5dont_atexit must come before any other HDF5 call, hence a static
// initialiser (tests/tools/test_kill_resume.cpp, "OnAFullDisk").
[[maybe_unused]] const bool kNoHdf5Atexit = [] {
  H5dont_atexit();
  return true;
}();

hid_t file_type(DType t) {
  switch (t) {
    case DType::kUInt8: return H5T_STD_U8LE;
    case DType::kInt32: return H5T_STD_I32LE;
    case DType::kInt64: return H5T_STD_I64LE;
    case DType::kFloat32: return H5T_IEEE_F32LE;
    case DType::kFloat64: return H5T_IEEE_F64LE;
  }
  return H5T_STD_U8LE;
}

size_t dtype_size(DType t) {
  switch (t) {
    case DType::kUInt8: return 1;
    case DType::kInt32: return 4;
    case DType::kInt64: return 8;
    case DType::kFloat32: return 4;
    case DType::kFloat64: return 8;
  }
  return 1;
}

// Our DType for a stored type; throws for anything else (strings, compounds, ...).
DType dtype_of(hid_t type, const std::string& what) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  if (cls == H5T_INTEGER) {
    const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
    if (size == 1 && !is_signed) return DType::kUInt8;
    if (size == 4 && is_signed) return DType::kInt32;
    if (size == 8 && is_signed) return DType::kInt64;
  } else if (cls == H5T_FLOAT) {
    if (size == 4) return DType::kFloat32;
    if (size == 8) return DType::kFloat64;
  }
  VG_FAIL(what << " has an unsupported element type (class " << static_cast<int>(cls) << ", " << size
               << " bytes); expected uint8, int32, int64, float32 or float64");
}

bool file_exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::vector<hsize_t> full_dims(std::int64_t rows, const std::vector<std::int64_t>& row_shape) {
  std::vector<hsize_t> d{static_cast<hsize_t>(rows)};
  for (auto s : row_shape) d.push_back(static_cast<hsize_t>(s));
  return d;
}

// Reads `n` strings (variable or fixed length, in their stored character set) from an attribute or
// a dataset into `out`. Returns "" or what failed, worded to follow the object's name in a message.
// Deflate packs at most about 1032 bytes into one, so a dataset whose shape holds more than
// kMaxPacking times the bytes the file stores of it (plus kSlackBytes) has a corrupt header: a
// few KB may claim billions of rows, and reading them would first allocate the claimed memory.
constexpr double kMaxPacking = 1100.0;
constexpr double kSlackBytes = 1 << 20;

// "" when the shape of dataset `ds` fits the bytes the file stores of it, else the reason.
std::string implausible_size(hid_t ds) {
  Handle space(H5Dget_space(ds));
  Handle type(H5Dget_type(ds));
  const int rank = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
  if (type < 0 || rank <= 0) return "";  // scalars and unreadable shapes fail where they are read
  std::vector<hsize_t> dims(static_cast<size_t>(rank));
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  // One row alone as well: with a first dimension of 0 the whole may be 0 bytes and a row not.
  double row_bytes = static_cast<double>(H5Tget_size(type));
  for (size_t i = 1; i < dims.size(); ++i) row_bytes *= static_cast<double>(dims[i]);
  const double bytes = std::max(row_bytes, row_bytes * static_cast<double>(dims[0]));
  const double stored = static_cast<double>(H5Dget_storage_size(ds));
  if (bytes <= kMaxPacking * stored + kSlackBytes) return "";
  std::ostringstream os;
  os << "has shape [";
  for (size_t i = 0; i < dims.size(); ++i) os << (i ? "," : "") << dims[i];
  os << "] (" << bytes << " bytes) but the file stores " << stored << " bytes of it (truncated or corrupt)";
  return os.str();
}

std::string read_string_values(hid_t obj, bool is_attr, size_t n, std::vector<std::string>* out) {
  Handle type(is_attr ? H5Aget_type(obj) : H5Dget_type(obj));
  if (type < 0) return ": cannot read its type (" + reason() + ")";
  if (H5Tget_class(type) != H5T_STRING) return " is not a string";
  if (H5Tis_variable_str(type) > 0)  // kept in the global heap, which has no checksum (hdf5_format.h)
    return " holds variable-length strings; voxgrasp writes and reads fixed-length ones";
  const size_t len = H5Tget_size(type);
  std::vector<char> buf(len * n + 1, '\0');
  Handle mem(H5Tcopy(type));
  herr_t st = is_attr ? H5Aread(obj, mem, buf.data()) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  if (st < 0) return ": cannot read (" + reason() + ")";
  for (size_t i = 0; i < n; ++i) {
    const char* s = buf.data() + i * len;
    out->emplace_back(s, strnlen(s, len));
  }
  return "";
}

// Links and attributes stay in their object's (checksummed) header up to this many, never in
// dense storage (hdf5_format.h); HDF5's largest setting.
constexpr unsigned kMaxCompact = 65535;
// An attribute larger than one header message (64 KiB) would go to dense storage regardless.
constexpr size_t kMaxAttributeBytes = 60000;

// Replaces attribute `name` of `obj` with a scalar stored as `type`, written from `value` in memory
// type `mem`. On failure `why` gets HDF5's reason, read while the handles are open (closing them
// clears HDF5's error stack).
AttributeWrite write_attr(hid_t obj, const std::string& name, hid_t type, hid_t mem, const void* value,
                          std::string* why) {
  if (H5Aexists(obj, name.c_str()) > 0) H5Adelete(obj, name.c_str());
  H5Eclear2(H5E_DEFAULT);
  Handle space(H5Screate(H5S_SCALAR));
  Handle attr(H5Acreate2(obj, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT));
  if (attr < 0) {
    *why = reason();
    return AttributeWrite::kNotCreated;
  }
  if (H5Awrite(attr, mem, value) < 0) {
    *why = reason();
    return AttributeWrite::kNotWritten;
  }
  return AttributeWrite::kDone;
}

// The same for a string stored as `string_type`.
AttributeWrite write_string_attr(hid_t obj, const std::string& name, const std::string& value, StringType string_type,
                                 std::string* why) {
  if (value.size() > kMaxAttributeBytes) {
    *why = "a string attribute of " + std::to_string(value.size()) + " bytes, over the " +
           std::to_string(kMaxAttributeBytes) + " an object header holds";
    return AttributeWrite::kNotCreated;
  }
  Handle type(H5Tcopy(H5T_C_S1));
  if (string_type == StringType::kUtf8) H5Tset_cset(type, H5T_CSET_UTF8);
  H5Tset_size(type, std::max<size_t>(value.size(), 1));
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const std::string buf = value.empty() ? std::string(1, '\0') : value;
  return write_attr(obj, name, type, type, buf.data(), why);
}

// Throws the datasets' message for a failed attribute write of file `path`.
void check_attr_write(AttributeWrite w, const std::string& why, const std::string& path, const std::string& name) {
  VG_CHECK(w != AttributeWrite::kNotCreated, path << ": cannot create attribute '" << name << "' (" << why << ")");
  VG_CHECK(w != AttributeWrite::kNotWritten, path << ": cannot write attribute '" << name << "' (" << why << ")");
}

// New objects in the 1.10 format: version 2 headers, checksummed chunk indexes (hdf5_format.h).
bool use_checksummed_objects(hid_t file) { return H5Fset_libver_bounds(file, H5F_LIBVER_V110, H5F_LIBVER_V110) >= 0; }

// Creates (truncating) `path` with a version 2 superblock; a negative id on failure.
hid_t create_file(const std::string& path) {
  Handle fapl(H5Pcreate(H5P_FILE_ACCESS));
  if (fapl < 0 || H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18) < 0) return -1;
  Handle fcpl(H5Pcreate(H5P_FILE_CREATE));  // the root group's links and attributes in its header
  if (fcpl < 0 || H5Pset_link_phase_change(fcpl, kMaxCompact, kMaxCompact - 1) < 0 ||
      H5Pset_attr_phase_change(fcpl, kMaxCompact, kMaxCompact - 1) < 0)
    return -1;
  const hid_t id = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl, fapl);
  if (id >= 0 && !use_checksummed_objects(id)) {
    H5Fclose(id);
    return -1;
  }
  return id;
}

// Opens `path` with H5Fopen after check_file_format; a negative id on failure, with the format's
// problem in *problem when that is the cause.
hid_t open_file(const std::string& path, File::Mode mode, std::string* problem) {
  *problem = check_file_format(path);
  if (!problem->empty()) return -1;
  const hid_t id = H5Fopen(path.c_str(), mode == File::Mode::kRead ? H5F_ACC_RDONLY : H5F_ACC_RDWR, H5P_DEFAULT);
  if (id < 0) return -1;
  *problem = check_object_headers(id, path);
  if (problem->empty() && mode == File::Mode::kReadWrite && !use_checksummed_objects(id))
    *problem = "cannot set it to write checksummed objects (" + reason() + ")";
  if (!problem->empty()) {
    H5Fclose(id);
    return -1;
  }
  return id;
}

// A dataset creation property list for a dataset of fixed shape `dims` whose elements take
// `element_bytes`: one chunk holding all of it, checked by Fletcher-32, when it has elements and
// fits HDF5's 4 GiB chunk limit; else the default (contiguous) layout.
hid_t whole_chunk_layout(const std::vector<hsize_t>& dims, size_t element_bytes) {
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_attr_phase_change(dcpl, kMaxCompact, kMaxCompact - 1);
  double bytes = static_cast<double>(element_bytes);
  for (hsize_t d : dims) bytes *= static_cast<double>(d);
  if (dcpl >= 0 && !dims.empty() && bytes > 0 && bytes < 4.0e9) {
    H5Pset_chunk(dcpl, static_cast<int>(dims.size()), dims.data());
    H5Pset_fletcher32(dcpl);
  }
  return dcpl;
}

}  // namespace

const char* dtype_name(DType t) {
  switch (t) {
    case DType::kUInt8: return "uint8";
    case DType::kInt32: return "int32";
    case DType::kInt64: return "int64";
    case DType::kFloat32: return "float32";
    case DType::kFloat64: return "float64";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// Object

AttributeWrite Object::try_set_attribute(const std::string& name, const std::string& value, StringType type) {
  const QuietErrors quiet;
  std::string why;
  return write_string_attr(id_, name, value, type, &why);
}

AttributeWrite Object::try_set_attribute(const std::string& name, std::int32_t value) {
  const QuietErrors quiet;
  std::string why;
  return write_attr(id_, name, H5T_STD_I32LE, H5T_NATIVE_INT, &value, &why);
}

AttributeWrite Object::try_set_attribute(const std::string& name, std::int64_t value) {
  const QuietErrors quiet;
  std::string why;
  return write_attr(id_, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, &why);
}

AttributeWrite Object::try_set_attribute(const std::string& name, double value) {
  const QuietErrors quiet;
  std::string why;
  return write_attr(id_, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, &why);
}

bool Object::try_get_attribute(const std::string& name, std::string* value) const {
  const QuietErrors quiet;
  if (H5Aexists(id_, name.c_str()) <= 0) return false;
  Handle attr(H5Aopen(id_, name.c_str(), H5P_DEFAULT));
  if (attr < 0) return false;
  Handle space(H5Aget_space(attr));
  if (H5Sget_simple_extent_npoints(space) != 1) return false;
  std::vector<std::string> values;
  if (!read_string_values(attr, true, 1, &values).empty()) return false;
  *value = values[0];
  return true;
}

bool Object::try_get_attribute(const std::string& name, int* value) const {
  const QuietErrors quiet;
  if (H5Aexists(id_, name.c_str()) <= 0) return false;
  Handle attr(H5Aopen(id_, name.c_str(), H5P_DEFAULT));
  return attr >= 0 && H5Aread(attr, H5T_NATIVE_INT, value) >= 0;
}

// ---------------------------------------------------------------------------------------------
// Dataset

Dataset::~Dataset() {
  if (id_ >= 0) {
    const QuietErrors quiet;
    H5Dclose(id_);
  }
}

Dataset::Dataset(Dataset&& o) noexcept
    : name_(std::move(o.name_)),
      file_(std::move(o.file_)),
      dtype_(o.dtype_),
      row_shape_(std::move(o.row_shape_)),
      chunk_rows_(o.chunk_rows_) {
  id_ = o.id_;
  o.id_ = -1;
}

Dataset& Dataset::operator=(Dataset&& o) noexcept {
  if (this != &o) {
    if (id_ >= 0) {
      const QuietErrors quiet;
      H5Dclose(id_);
    }
    id_ = o.id_;
    name_ = std::move(o.name_);
    file_ = std::move(o.file_);
    dtype_ = o.dtype_;
    row_shape_ = std::move(o.row_shape_);
    chunk_rows_ = o.chunk_rows_;
    o.id_ = -1;
  }
  return *this;
}

std::int64_t Dataset::append_bytes_bound(std::int64_t rows) const {
  return (rows + chunk_rows_) * row_elements() * static_cast<std::int64_t>(dtype_size(dtype_));
}

std::int64_t Dataset::rows() const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: rows() of a closed dataset");
  Handle space(H5Dget_space(id_));
  VG_CHECK(space >= 0, file_ << ": dataset '" << name_ << "': cannot read its shape (" << reason() << ")");
  std::vector<hsize_t> dims(row_shape_.size() + 1);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  return static_cast<std::int64_t>(dims[0]);
}

std::int64_t Dataset::row_elements() const {
  std::int64_t n = 1;
  for (auto s : row_shape_) n *= s;
  return n;
}

std::int64_t Dataset::rows_of(size_t values) const {
  const std::int64_t per = row_elements();
  VG_CHECK(per > 0 && static_cast<std::int64_t>(values) % per == 0,
           file_ << ": dataset '" << name_ << "': " << values << " values is not a whole number of rows of " << per);
  return static_cast<std::int64_t>(values) / per;
}

void Dataset::append_raw(const void* data, DType type, std::int64_t count) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: append to a closed dataset");
  VG_CHECK(type == dtype_, file_ << ": dataset '" << name_ << "' holds " << dtype_name(dtype_) << ", cannot append "
                                 << dtype_name(type));
  VG_CHECK(count >= 0, file_ << ": dataset '" << name_ << "': append of " << count << " rows");
  if (count == 0) return;
  const std::int64_t start = rows();
  std::vector<hsize_t> new_dims = full_dims(start + count, row_shape_);
  VG_CHECK(H5Dset_extent(id_, new_dims.data()) >= 0,
           file_ << ": dataset '" << name_ << "': cannot grow to " << start + count << " rows (" << reason() << ")");
  Handle fspace(H5Dget_space(id_));
  std::vector<hsize_t> offset(new_dims.size(), 0), extent = full_dims(count, row_shape_);
  offset[0] = static_cast<hsize_t>(start);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, offset.data(), nullptr, extent.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr));
  VG_CHECK(H5Dwrite(id_, native_type(type), mspace, fspace, H5P_DEFAULT, data) >= 0,
           file_ << ": dataset '" << name_ << "': write of rows " << start << ".." << start + count - 1 << " failed ("
                 << reason() << ")");
}

void Dataset::read_raw(void* out, DType type, std::int64_t start, std::int64_t count) const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: read from a closed dataset");
  const std::int64_t n = rows();
  VG_CHECK(start >= 0 && count >= 0 && start + count <= n, file_ << ": dataset '" << name_ << "' has " << n
                                                                 << " rows, cannot read rows [" << start << ", "
                                                                 << start + count << ")");
  if (count == 0) return;
  VG_CHECK(try_read_rows(out, type, start, count), file_ << ": dataset '" << name_ << "': read of rows [" << start
                                                         << ", " << start + count << ") failed (" << reason() << ")");
}

bool Dataset::try_read_rows(void* out, DType type, std::int64_t start, std::int64_t count) const {
  Handle fspace(H5Dget_space(id_));
  std::vector<hsize_t> offset(row_shape_.size() + 1, 0), extent = full_dims(count, row_shape_);
  offset[0] = static_cast<hsize_t>(start);
  H5Sselect_hyperslab(fspace, H5S_SELECT_SET, offset.data(), nullptr, extent.data(), nullptr);
  Handle mspace(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr));
  return H5Dread(id_, native_type(type), mspace, fspace, H5P_DEFAULT, out) >= 0;
}

void Dataset::resize(std::int64_t rows) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: resize of a closed dataset");
  VG_CHECK(rows >= 0, file_ << ": dataset '" << name_ << "': resize to " << rows << " rows");
  std::vector<hsize_t> dims = full_dims(rows, row_shape_);
  VG_CHECK(H5Dset_extent(id_, dims.data()) >= 0,
           file_ << ": dataset '" << name_ << "': cannot resize to " << rows << " rows (" << reason() << ")");
}

std::int64_t Dataset::intact_rows() const {
  const QuietErrors quiet;
  const std::int64_t n = rows();
  if (n == 0) return 0;
  const std::int64_t first = (n - 1) / chunk_rows_ * chunk_rows_;  // the last chunk's first row
  std::vector<std::uint8_t> buffer(static_cast<size_t>((n - first) * row_elements()) * dtype_size(dtype_));
  return try_read_rows(buffer.data(), dtype_, first, n - first) ? n : first;
}

bool Dataset::try_shape(std::vector<std::int64_t>* dims) const {
  const QuietErrors quiet;
  Handle space(H5Dget_space(id_));
  const int rank = H5Sget_simple_extent_ndims(space);
  if (rank < 0) return false;
  std::vector<hsize_t> d(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, d.data(), nullptr);
  dims->assign(d.begin(), d.end());
  return true;
}

bool Dataset::try_write_all_raw(const void* data, DType type) {
  const QuietErrors quiet;
  return H5Dwrite(id_, native_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
}

bool Dataset::try_read_all_raw(void* out, DType type) const {
  const QuietErrors quiet;
  return H5Dread(id_, native_type(type), H5S_ALL, H5S_ALL, H5P_DEFAULT, out) >= 0;
}

// ---------------------------------------------------------------------------------------------
// File

File::~File() { close(); }

File::File(File&& o) noexcept : path_(std::move(o.path_)), reserved_(o.reserved_) {
  id_ = o.id_;
  o.id_ = -1;
}

File& File::operator=(File&& o) noexcept {
  if (this != &o) {
    close();
    id_ = o.id_;
    path_ = std::move(o.path_);
    reserved_ = o.reserved_;
    o.id_ = -1;
  }
  return *this;
}

void File::close() {
  if (id_ >= 0) {
    const QuietErrors quiet;
    int fd = -1;
    std::uint64_t end = 0;
    // A reservation no flush trimmed (an append that failed after it): HDF5 would keep it.
    if (reserved_ && descriptor(&fd, &end)) [[maybe_unused]]
      const int ignored = ftruncate(fd, static_cast<off_t>(end));
    reserved_ = false;
    H5Fclose(id_);
    id_ = -1;
  }
}

bool File::exists(const std::string& path) { return file_exists(path); }

File File::create(const std::string& path) {
  const QuietErrors quiet;
  File f;
  f.path_ = path;
  f.id_ = create_file(path);
  VG_CHECK(f.id_ >= 0, path << ": cannot create HDF5 file (" << reason() << ")");
  return f;
}

File File::open(const std::string& path, Mode mode) {
  const QuietErrors quiet;
  VG_CHECK(file_exists(path), path << ": no such file");
  File f;
  f.path_ = path;
  std::string problem;
  f.id_ = open_file(path, mode, &problem);
  VG_CHECK(problem.empty(), path << ": " << problem);
  VG_CHECK(f.id_ >= 0, path << ": cannot open HDF5 file, corrupt or truncated? (" << reason() << ")");
  return f;
}

namespace {

// The end-of-file address that the superblock of `path` records (superblock version 2 or 3, 8-byte
// addresses, base address 0: what this layer writes); 0 when it is not such a superblock.
std::uint64_t stored_end_of_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char b[36] = {};
  if (!in.read(reinterpret_cast<char*>(b), sizeof b)) return 0;
  static const unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(b, kSignature, 8) != 0 || (b[8] != 2 && b[8] != 3) || b[9] != 8) return 0;
  std::uint64_t base = 0, end = 0;
  for (int i = 7; i >= 0; --i) {  // little-endian
    base = base << 8 | b[12 + i];
    end = end << 8 | b[28 + i];
  }
  return base == 0 ? end : 0;
}

}  // namespace

File File::open_for_resume(const std::string& path, bool* extended) {
  if (extended) *extended = false;
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  const std::uint64_t end = ec ? 0 : stored_end_of_file(path);
  if (end > size) {
    // HDF5 trims the file to its end of allocated space before it writes the superblock that
    // records the new end; a kill between the two leaves the file shorter than its superblock
    // says. The space cut off was free: grow the file back (zeros) and open it.
    std::filesystem::resize_file(path, end, ec);
    VG_CHECK(!ec, path << ": cannot grow it back to the " << end << " bytes its superblock records (" << ec.message()
                       << ")");
    if (extended) *extended = true;
  }
  return open(path, Mode::kReadWrite);
}

File File::try_create(const std::string& path) {
  const QuietErrors quiet;
  File f;
  f.path_ = path;
  f.id_ = create_file(path);
  return f;
}

File File::try_open(const std::string& path, Mode mode) {
  const QuietErrors quiet;
  File f;
  f.path_ = path;
  std::string problem;
  f.id_ = open_file(path, mode, &problem);
  return f;
}

bool File::has_dataset(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: has_dataset on a closed file");
  const htri_t e = H5Lexists(id_, name.c_str(), H5P_DEFAULT);
  if (e <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  Handle obj(H5Oopen(id_, name.c_str(), H5P_DEFAULT));
  if (obj < 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  const bool is_ds = H5Iget_type(obj) == H5I_DATASET;
  return is_ds;
}

Dataset File::dataset(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(has_dataset(name), path_ << " has no dataset '" << name << "'");
  Dataset d;
  d.name_ = name;
  d.file_ = path_;
  d.id_ = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
  VG_CHECK(d.id_ >= 0, path_ << ": cannot open dataset '" << name << "' (" << reason() << ")");
  const std::string implausible = implausible_size(d.id_);
  VG_CHECK(implausible.empty(), path_ << ": dataset '" << name << "' " << implausible);
  Handle type(H5Dget_type(d.id_));
  d.dtype_ = dtype_of(type, path_ + ": dataset '" + name + "'");
  std::vector<std::int64_t> dims;
  const bool shaped = d.try_shape(&dims);
  VG_CHECK(shaped && !dims.empty(), path_ << ": dataset '" << name << "' is a scalar, expected [N, ...]");
  d.row_shape_.assign(dims.begin() + 1, dims.end());
  Handle dcpl(H5Dget_create_plist(d.id_));
  std::vector<hsize_t> chunk(dims.size());
  if (dcpl >= 0 && H5Pget_layout(dcpl) == H5D_CHUNKED &&
      H5Pget_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data()) == static_cast<int>(chunk.size()))
    d.chunk_rows_ = static_cast<std::int64_t>(chunk[0]);
  return d;
}

Dataset File::create_dataset(const std::string& name, DType type, const std::vector<std::int64_t>& row_shape,
                             const DatasetOptions& options) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: create_dataset on a closed file");
  VG_CHECK(!has_dataset(name), path_ << " already has a dataset '" << name << "'");
  VG_CHECK(options.compression >= 0 && options.compression <= 9,
           "h5: compression level " << options.compression << ", expected 0..9");
  for (auto s : row_shape) VG_CHECK(s > 0, "h5: dataset '" << name << "' row dimension " << s << ", expected > 0");
  Dataset d;
  d.name_ = name;
  d.file_ = path_;
  d.dtype_ = type;
  d.row_shape_ = row_shape;
  std::int64_t chunk_rows = options.chunk_rows;
  if (chunk_rows <= 0) {
    const std::int64_t row_bytes = d.row_elements() * static_cast<std::int64_t>(dtype_size(type));
    chunk_rows = std::max<std::int64_t>(1, (256 * 1024) / std::max<std::int64_t>(1, row_bytes));
  }
  d.chunk_rows_ = chunk_rows;
  std::vector<hsize_t> dims = full_dims(0, row_shape);
  std::vector<hsize_t> maxdims = dims;
  maxdims[0] = H5S_UNLIMITED;
  std::vector<hsize_t> chunk = full_dims(chunk_rows, row_shape);
  Handle space(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data()));
  Handle dcpl(H5Pcreate(H5P_DATASET_CREATE));
  H5Pset_attr_phase_change(dcpl, kMaxCompact, kMaxCompact - 1);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  if (options.compression > 0) {
    if (options.shuffle) H5Pset_shuffle(dcpl);
    H5Pset_deflate(dcpl, static_cast<unsigned>(options.compression));
  }
  H5Pset_fletcher32(dcpl);  // last: the checksum covers the stored (compressed) bytes
  d.id_ = H5Dcreate2(id_, name.c_str(), file_type(type), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  VG_CHECK(d.id_ >= 0, path_ << ": cannot create dataset '" << name << "' (" << reason() << ")");
  return d;
}

namespace {
herr_t collect_dataset(hid_t group, const char* name, const H5L_info_t*, void* data) {
  hid_t obj = H5Oopen(group, name, H5P_DEFAULT);
  if (obj >= 0) {
    if (H5Iget_type(obj) == H5I_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(name);
    H5Oclose(obj);
  }
  return 0;
}
}  // namespace

std::vector<std::string> File::dataset_names() const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: dataset_names on a closed file");
  std::vector<std::string> names;
  H5Literate(id_, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect_dataset, &names);
  return names;
}

Dataset File::try_create_fixed_dataset(const std::string& name, DType type, const std::vector<std::int64_t>& dims) {
  const QuietErrors quiet;
  const std::vector<hsize_t> d(dims.begin(), dims.end());
  Handle space(d.empty() ? H5Screate(H5S_SCALAR) : H5Screate_simple(static_cast<int>(d.size()), d.data(), nullptr));
  Handle dcpl(whole_chunk_layout(d, dtype_size(type)));
  Dataset ds;
  ds.name_ = name;
  ds.file_ = path_;
  ds.dtype_ = type;
  ds.id_ = H5Dcreate2(id_, name.c_str(), file_type(type), space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  return ds;
}

Dataset File::try_open_dataset(const std::string& name) const {
  const QuietErrors quiet;
  Dataset ds;
  ds.name_ = name;
  ds.file_ = path_;
  ds.id_ = H5Dopen2(id_, name.c_str(), H5P_DEFAULT);
  if (ds.id_ >= 0 && !implausible_size(ds.id_).empty()) {  // invalid, as a dataset that cannot be read
    H5Dclose(ds.id_);
    ds.id_ = -1;
  }
  return ds;
}

std::int64_t File::try_link_count() const {
  const QuietErrors quiet;
  H5G_info_t info;
  if (H5Gget_info(id_, &info) < 0) return -1;
  return static_cast<std::int64_t>(info.nlinks);
}

bool File::try_link_name(std::int64_t index, std::string* name) const {
  const QuietErrors quiet;
  const hsize_t i = static_cast<hsize_t>(index);
  const ssize_t len = H5Lget_name_by_idx(id_, ".", H5_INDEX_NAME, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
  if (len < 0) return false;
  std::string s(static_cast<size_t>(len) + 1, '\0');
  H5Lget_name_by_idx(id_, ".", H5_INDEX_NAME, H5_ITER_INC, i, &s[0], s.size(), H5P_DEFAULT);
  s.resize(static_cast<size_t>(len));
  *name = s;
  return true;
}

void File::write_strings(const std::string& name, const std::vector<std::string>& values) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: write_strings on a closed file");
  if (H5Lexists(id_, name.c_str(), H5P_DEFAULT) > 0) H5Ldelete(id_, name.c_str(), H5P_DEFAULT);
  H5Eclear2(H5E_DEFAULT);
  size_t len = 1;  // fixed-length, null-padded: the longest value's bytes
  for (const auto& v : values) len = std::max(len, v.size());
  Handle type(H5Tcopy(H5T_C_S1));
  H5Tset_size(type, len);
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  H5Tset_cset(type, H5T_CSET_UTF8);
  hsize_t n = values.size();
  Handle space(H5Screate_simple(1, &n, nullptr));
  Handle dcpl(whole_chunk_layout({n}, len));
  Handle ds(H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
  VG_CHECK(ds >= 0, path_ << ": cannot create string dataset '" << name << "' (" << reason() << ")");
  std::vector<char> packed(len * values.size(), '\0');
  for (size_t i = 0; i < values.size(); ++i) std::memcpy(packed.data() + i * len, values[i].data(), values[i].size());
  if (n > 0)
    VG_CHECK(H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, packed.data()) >= 0,
             path_ << ": cannot write string dataset '" << name << "' (" << reason() << ")");
}

std::vector<std::string> File::read_strings(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: read_strings on a closed file");
  VG_CHECK(has_dataset(name), path_ << " has no dataset '" << name << "'");
  Handle ds(H5Dopen2(id_, name.c_str(), H5P_DEFAULT));
  VG_CHECK(ds >= 0, path_ << ": cannot open dataset '" << name << "' (" << reason() << ")");
  const std::string implausible = implausible_size(ds);
  VG_CHECK(implausible.empty(), path_ << ": dataset '" << name << "' " << implausible);
  Handle space(H5Dget_space(ds));
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  if (n <= 0) return {};
  std::vector<std::string> values;
  const std::string failure = read_string_values(ds, false, static_cast<size_t>(n), &values);
  VG_CHECK(failure.empty(), path_ << ": dataset '" << name << "'" << failure);
  return values;
}

void File::set_attribute(const std::string& name, const std::string& value) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: set_attribute on a closed file");
  std::string why;
  check_attr_write(write_string_attr(id_, name, value, StringType::kUtf8, &why), why, path_, name);
}

void File::set_attribute(const std::string& name, std::int64_t value) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: set_attribute on a closed file");
  std::string why;
  check_attr_write(write_attr(id_, name, H5T_NATIVE_INT64, H5T_NATIVE_INT64, &value, &why), why, path_, name);
}

void File::set_attribute(const std::string& name, double value) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: set_attribute on a closed file");
  std::string why;
  check_attr_write(write_attr(id_, name, H5T_NATIVE_DOUBLE, H5T_NATIVE_DOUBLE, &value, &why), why, path_, name);
}

bool File::has_attribute(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: has_attribute on a closed file");
  const htri_t e = H5Aexists(id_, name.c_str());
  if (e < 0) H5Eclear2(H5E_DEFAULT);
  return e > 0;
}

std::string File::attribute_string(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(has_attribute(name), path_ << " has no attribute '" << name << "'");
  Handle attr(H5Aopen(id_, name.c_str(), H5P_DEFAULT));
  VG_CHECK(attr >= 0, path_ << ": cannot open attribute '" << name << "' (" << reason() << ")");
  Handle space(H5Aget_space(attr));
  VG_CHECK(H5Sget_simple_extent_npoints(space) == 1, path_ << ": attribute '" << name << "' is not a scalar");
  std::vector<std::string> values;
  const std::string failure = read_string_values(attr, true, 1, &values);
  VG_CHECK(failure.empty(), path_ << ": attribute '" << name << "'" << failure);
  return values[0];
}

std::int64_t File::attribute_int(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(has_attribute(name), path_ << " has no attribute '" << name << "'");
  Handle attr(H5Aopen(id_, name.c_str(), H5P_DEFAULT));
  Handle type(H5Aget_type(attr));
  VG_CHECK(H5Tget_class(type) == H5T_INTEGER, path_ << ": attribute '" << name << "' is not an integer");
  std::int64_t v = 0;
  VG_CHECK(H5Aread(attr, H5T_NATIVE_INT64, &v) >= 0,
           path_ << ": cannot read attribute '" << name << "' (" << reason() << ")");
  return v;
}

double File::attribute_double(const std::string& name) const {
  const QuietErrors quiet;
  VG_CHECK(has_attribute(name), path_ << " has no attribute '" << name << "'");
  Handle attr(H5Aopen(id_, name.c_str(), H5P_DEFAULT));
  Handle type(H5Aget_type(attr));
  const H5T_class_t cls = H5Tget_class(type);
  VG_CHECK(cls == H5T_FLOAT || cls == H5T_INTEGER, path_ << ": attribute '" << name << "' is not a number");
  double v = 0;
  VG_CHECK(H5Aread(attr, H5T_NATIVE_DOUBLE, &v) >= 0,
           path_ << ": cannot read attribute '" << name << "' (" << reason() << ")");
  return v;
}

void File::flush() {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: flush on a closed file");
  VG_CHECK(H5Fflush(id_, H5F_SCOPE_LOCAL) >= 0, path_ << ": flush failed (" << reason() << ")");
  if (reserved_) {  // give back what reserve() set aside beyond HDF5's end of allocated space
    reserved_ = false;
    int fd = -1;
    haddr_t end = 0;
    VG_CHECK(descriptor(&fd, &end) && ftruncate(fd, static_cast<off_t>(end)) == 0,
             path_ << ": cannot trim the space reserved at its end");
  }
}

bool File::descriptor(int* fd, std::uint64_t* end) const {
  haddr_t eoa = 0;
  void* handle = nullptr;
  if (H5Fget_eoa(id_, &eoa) < 0 || H5Fget_vfd_handle(id_, H5P_DEFAULT, &handle) < 0 || handle == nullptr) return false;
  *fd = *static_cast<int*>(handle);  // the default (sec2) driver's handle is the descriptor
  *end = eoa;
  return true;
}

bool File::try_flush() {
  const QuietErrors quiet;
  return H5Fflush(id_, H5F_SCOPE_LOCAL) >= 0;
}

void File::reserve(std::int64_t bytes) {
  const QuietErrors quiet;
  VG_CHECK(id_ >= 0, "h5: reserve on a closed file");
  int fd = -1;
  std::uint64_t end = 0;
  VG_CHECK(descriptor(&fd, &end), path_ << ": cannot find the end of the file (" << reason() << ")");
  // Marked first: a failed fallocate may still have grown the file, and the next flush or the
  // close trims it back to HDF5's end.
  reserved_ = true;
  int rc = EINTR;
  while (rc == EINTR) rc = posix_fallocate(fd, static_cast<off_t>(end), static_cast<off_t>(bytes));
  VG_CHECK(rc == 0, path_ << ": no room for " << bytes << " more bytes (" << std::strerror(rc)
                          << "); it holds what was written before");
}

}  // namespace voxgrasp::h5
