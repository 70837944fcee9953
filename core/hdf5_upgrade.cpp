// upgrade_file (hdf5_upgrade.h): the old file read with the raw HDF5 C API, the new one written
// through the layer (hdf5_io.h), so that it is in the checksummed format by construction. Every
// object is inspected (and every attribute read) before the output is created, so a file with
// something that cannot be copied fails before writing anything.
#include "core/hdf5_upgrade.h"

#include <hdf5.h>

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/hdf5_detail.h"
#include "core/hdf5_format.h"
#include "core/hdf5_io.h"

namespace voxgrasp::h5 {
namespace {

// Bytes copied per block of an extendible dataset: a whole number of chunks (at least one).
constexpr double kBlockBytes = 8.0 * 1024 * 1024;

using detail::Handle;
using detail::native_type;
using detail::QuietErrors;
using detail::reason;

// Our DType for a stored numeric type; false for anything else.
bool dtype_of(hid_t type, DType* out) {
  const H5T_class_t cls = H5Tget_class(type);
  const size_t size = H5Tget_size(type);
  const bool is_signed = cls == H5T_INTEGER && H5Tget_sign(type) == H5T_SGN_2;
  if (cls == H5T_INTEGER && size == 1 && !is_signed) *out = DType::kUInt8;
  else if (cls == H5T_INTEGER && size == 4 && is_signed) *out = DType::kInt32;
  else if (cls == H5T_INTEGER && size == 8 && is_signed) *out = DType::kInt64;
  else if (cls == H5T_FLOAT && size == 4) *out = DType::kFloat32;
  else if (cls == H5T_FLOAT && size == 8) *out = DType::kFloat64;
  else return false;
  return true;
}

std::string shape_text(const std::vector<hsize_t>& dims) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < dims.size(); ++i) os << (i ? "," : "") << dims[i];
  os << "]";
  return os.str();
}

// `n` strings of a string attribute or dataset `obj` (variable or fixed length), as stored bytes
// up to the first null.
std::vector<std::string> read_strings(hid_t obj, bool is_attr, hid_t type, hid_t space, size_t n,
                                      const std::string& what) {
  std::vector<std::string> out;
  if (n == 0) return out;
  if (H5Tis_variable_str(type) > 0) {
    Handle mem(H5Tcopy(H5T_C_S1));
    VG_CHECK(mem >= 0 && H5Tset_size(mem, H5T_VARIABLE) >= 0 && H5Tset_cset(mem, H5Tget_cset(type)) >= 0,
             what << ": cannot make its string type (" << reason() << ")");
    std::vector<char*> ptrs(n, nullptr);
    const herr_t st =
        is_attr ? H5Aread(obj, mem, ptrs.data()) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
    VG_CHECK(st >= 0, what << ": cannot read its strings (" << reason() << ")");
    for (char* p : ptrs) out.emplace_back(p ? p : "");
#if H5_VERSION_GE(1, 12, 0)
    H5Treclaim(mem, space, H5P_DEFAULT, ptrs.data());
#else
    H5Dvlen_reclaim(mem, space, H5P_DEFAULT, ptrs.data());
#endif
    return out;
  }
  const size_t len = H5Tget_size(type);
  VG_CHECK(len > 0, what << ": cannot read its string length (" << reason() << ")");
  std::vector<char> buf(len * n, '\0');
  Handle mem(H5Tcopy(type));
  const herr_t st =
      is_attr ? H5Aread(obj, mem, buf.data()) : H5Dread(obj, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data());
  VG_CHECK(st >= 0, what << ": cannot read its strings (" << reason() << ")");
  for (size_t i = 0; i < n; ++i) out.emplace_back(buf.data() + i * len, strnlen(buf.data() + i * len, len));
  return out;
}

// One scalar attribute, read before the output is written.
struct Attribute {
  enum class Kind { kString, kInt32, kInt64, kDouble } kind = Kind::kString;
  std::string name;
  std::string text;
  StringType string_type = StringType::kUtf8;
  std::int64_t integer = 0;
  double real = 0;
};

// Every attribute of `obj` (the file or a dataset, called `what` in messages), in name order.
std::vector<Attribute> read_attributes(hid_t obj, const std::string& what) {
  std::vector<std::string> names;
  const auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
  };
  hsize_t index = 0;
  VG_CHECK(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &index, collect, &names) >= 0,
           what << ": cannot list its attributes (" << reason() << ")");
  std::vector<Attribute> out;
  for (const auto& name : names) {
    const std::string where = what + ": attribute '" + name + "'";
    Handle attr(H5Aopen(obj, name.c_str(), H5P_DEFAULT));
    VG_CHECK(attr >= 0, where << ": cannot open it (" << reason() << ")");
    Handle space(H5Aget_space(attr));
    Handle type(H5Aget_type(attr));
    VG_CHECK(space >= 0 && type >= 0, where << ": cannot read its type (" << reason() << ")");
    if (H5Sget_simple_extent_type(space) != H5S_SCALAR) {
      std::vector<hsize_t> dims(static_cast<size_t>(std::max(0, H5Sget_simple_extent_ndims(space))));
      if (!dims.empty()) H5Sget_simple_extent_dims(space, dims.data(), nullptr);
      VG_FAIL(where << " has shape " << shape_text(dims) << "; upgrade-h5 copies scalar attributes only");
    }
    Attribute a;
    a.name = name;
    const H5T_class_t cls = H5Tget_class(type);
    const size_t size = H5Tget_size(type);
    if (cls == H5T_STRING) {
      a.kind = Attribute::Kind::kString;
      a.text = read_strings(attr, true, type, space, 1, where)[0];
      const bool fixed_ascii = H5Tis_variable_str(type) == 0 && H5Tget_cset(type) == H5T_CSET_ASCII;
      a.string_type = fixed_ascii ? StringType::kFixedAscii : StringType::kUtf8;
    } else if (cls == H5T_INTEGER) {
      const bool is_signed = H5Tget_sign(type) == H5T_SGN_2;
      if (size < 4 || (size == 4 && is_signed)) {  // fits int32
        std::int32_t v = 0;
        VG_CHECK(H5Aread(attr, H5T_NATIVE_INT32, &v) >= 0, where << ": cannot read it (" << reason() << ")");
        a.kind = Attribute::Kind::kInt32;
        a.integer = v;
      } else if (size == 8 && !is_signed) {
        std::uint64_t v = 0;
        VG_CHECK(H5Aread(attr, H5T_NATIVE_UINT64, &v) >= 0, where << ": cannot read it (" << reason() << ")");
        VG_CHECK(v <= static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()),
                 where << " holds " << v << ", more than a signed 64-bit integer holds");
        a.kind = Attribute::Kind::kInt64;
        a.integer = static_cast<std::int64_t>(v);
      } else if (size <= 8) {
        VG_CHECK(H5Aread(attr, H5T_NATIVE_INT64, &a.integer) >= 0, where << ": cannot read it (" << reason() << ")");
        a.kind = Attribute::Kind::kInt64;
      } else {
        VG_FAIL(where << " is a " << size << "-byte integer; upgrade-h5 copies integers of up to 8 bytes");
      }
    } else if (cls == H5T_FLOAT && (size == 4 || size == 8)) {
      VG_CHECK(H5Aread(attr, H5T_NATIVE_DOUBLE, &a.real) >= 0, where << ": cannot read it (" << reason() << ")");
      a.kind = Attribute::Kind::kDouble;
    } else {
      VG_FAIL(where << " has type class " << static_cast<int>(cls) << " (" << size
                    << " bytes); upgrade-h5 copies string, integer and float attributes only");
    }
    out.push_back(std::move(a));
  }
  return out;
}

// Writes `attrs` to `obj` of the output file, naming `what` in messages.
void write_attributes(Object& obj, const std::vector<Attribute>& attrs, const std::string& what) {
  for (const auto& a : attrs) {
    AttributeWrite w = AttributeWrite::kNotCreated;
    switch (a.kind) {
      case Attribute::Kind::kString: w = obj.try_set_attribute(a.name, a.text, a.string_type); break;
      case Attribute::Kind::kInt32: w = obj.try_set_attribute(a.name, static_cast<std::int32_t>(a.integer)); break;
      case Attribute::Kind::kInt64: w = obj.try_set_attribute(a.name, a.integer); break;
      case Attribute::Kind::kDouble: w = obj.try_set_attribute(a.name, a.real); break;
    }
    VG_CHECK(w != AttributeWrite::kNotCreated, what << ": cannot create attribute '" << a.name << "'");
    VG_CHECK(w == AttributeWrite::kDone, what << ": cannot write attribute '" << a.name << "'");
  }
}

// How one root-level dataset is copied, worked out before anything is written.
struct Plan {
  enum class Kind { kRows, kFixed, kStrings } kind = Kind::kFixed;
  std::string name;
  DType dtype = DType::kUInt8;
  std::vector<hsize_t> dims;  // the source's shape ({} for a scalar)
  DatasetOptions options;     // kRows: the source's chunk rows, deflate level and shuffle
  std::vector<std::string> strings;
  std::vector<Attribute> attributes;
};

// The compression settings of chunked dataset `ds` (`rank` dims) into `options`.
void read_filters(hid_t ds, int rank, const std::string& where, DatasetOptions* options) {
  Handle dcpl(H5Dget_create_plist(ds));
  VG_CHECK(dcpl >= 0, where << ": cannot read its creation properties (" << reason() << ")");
  std::vector<hsize_t> chunk(static_cast<size_t>(rank));
  VG_CHECK(H5Pget_layout(dcpl) == H5D_CHUNKED && H5Pget_chunk(dcpl, rank, chunk.data()) == rank && chunk[0] > 0,
           where << " is extendible but its chunk shape cannot be read (" << reason() << ")");
  options->chunk_rows = static_cast<std::int64_t>(chunk[0]);
  options->compression = 0;
  options->shuffle = false;  // the layer shuffles only before deflate
  const int n = H5Pget_nfilters(dcpl);
  VG_CHECK(n >= 0, where << ": cannot list its filters (" << reason() << ")");
  for (int i = 0; i < n; ++i) {
    unsigned flags = 0;
    unsigned values[8] = {0};
    size_t nvalues = 8;
    char filter_name[64] = {0};
    const H5Z_filter_t id = H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nvalues, values,
                                           sizeof(filter_name), filter_name, nullptr);
    if (id == H5Z_FILTER_DEFLATE && nvalues >= 1 && values[0] <= 9) {
      options->compression = static_cast<int>(values[0]);
    } else if (id == H5Z_FILTER_SHUFFLE) {
      options->shuffle = true;
    } else if (id != H5Z_FILTER_FLETCHER32) {  // the layer adds Fletcher-32 to every dataset
      VG_FAIL(where << " uses filter " << id << " ('" << filter_name
                    << "'); upgrade-h5 copies deflate, shuffle and Fletcher-32 only");
    }
  }
}

Plan plan_dataset(hid_t file, const std::string& name, const std::string& in) {
  const std::string where = in + ": dataset '" + name + "'";
  Plan p;
  p.name = name;
  Handle ds(H5Dopen2(file, name.c_str(), H5P_DEFAULT));
  VG_CHECK(ds >= 0, where << ": cannot open it (" << reason() << ")");
  Handle space(H5Dget_space(ds));
  Handle type(H5Dget_type(ds));
  VG_CHECK(space >= 0 && type >= 0, where << ": cannot read its shape and type (" << reason() << ")");
  const int rank = H5Sget_simple_extent_ndims(space);
  VG_CHECK(rank >= 0, where << ": cannot read its shape (" << reason() << ")");
  p.dims.resize(static_cast<size_t>(rank));
  std::vector<hsize_t> maxdims(static_cast<size_t>(rank));
  if (rank > 0) H5Sget_simple_extent_dims(space, p.dims.data(), maxdims.data());
  p.attributes = read_attributes(ds, where);
  if (H5Tget_class(type) == H5T_STRING) {
    VG_CHECK(rank == 1,
             where << " holds strings in shape " << shape_text(p.dims) << "; upgrade-h5 copies 1-D string lists only");
    p.kind = Plan::Kind::kStrings;
    p.strings = read_strings(ds, false, type, space, static_cast<size_t>(p.dims[0]), where);
    return p;
  }
  VG_CHECK(dtype_of(type, &p.dtype), where << " has element type class " << static_cast<int>(H5Tget_class(type)) << " ("
                                           << H5Tget_size(type)
                                           << " bytes); upgrade-h5 copies uint8, int32, int64, float32, float64 "
                                              "and strings only");
  if (rank > 0 && maxdims[0] == H5S_UNLIMITED) {
    const std::vector<hsize_t> row(p.dims.begin() + 1, p.dims.end());
    VG_CHECK(std::find(row.begin(), row.end(), hsize_t{0}) == row.end(),
             where << " has rows of shape " << shape_text(row) << "; the layer's rows have no dimension of 0");
    p.kind = Plan::Kind::kRows;
    read_filters(ds, rank, where, &p.options);
  } else {
    p.kind = Plan::Kind::kFixed;  // a finite maximum shape is dropped: the layer's are fixed
  }
  return p;
}

// Rows of extendible dataset `src` appended to `dst` a block of whole chunks at a time.
template <typename T>
void copy_rows(hid_t src, const Plan& p, Dataset* dst, const std::string& where) {
  const std::int64_t rows = static_cast<std::int64_t>(p.dims[0]);
  const std::int64_t row_elements = dst->row_elements();
  const double chunk_bytes = static_cast<double>(p.options.chunk_rows) * row_elements * sizeof(T);
  const std::int64_t block =
      p.options.chunk_rows * std::max<std::int64_t>(1, static_cast<std::int64_t>(kBlockBytes / chunk_bytes));
  std::vector<T> buf;
  Handle fspace(H5Dget_space(src));
  VG_CHECK(fspace >= 0, where << ": cannot read its shape (" << reason() << ")");
  for (std::int64_t start = 0; start < rows; start += block) {
    const std::int64_t count = std::min(block, rows - start);
    buf.resize(static_cast<size_t>(count * row_elements));
    std::vector<hsize_t> offset(p.dims.size(), 0), extent = p.dims;
    offset[0] = static_cast<hsize_t>(start);
    extent[0] = static_cast<hsize_t>(count);
    Handle mspace(H5Screate_simple(static_cast<int>(extent.size()), extent.data(), nullptr));
    VG_CHECK(mspace >= 0 &&
                 H5Sselect_hyperslab(fspace, H5S_SELECT_SET, offset.data(), nullptr, extent.data(), nullptr) >= 0 &&
                 H5Dread(src, native_type(p.dtype), mspace, fspace, H5P_DEFAULT, buf.data()) >= 0,
             where << ": read of rows [" << start << ", " << start + count << ") failed (" << reason() << ")");
    dst->append(buf.data(), count);
  }
}

// The whole of fixed-shape dataset `src` written to `dst`.
template <typename T>
void copy_whole(hid_t src, const Plan& p, Dataset* dst, const std::string& where, const std::string& part) {
  size_t n = 1;
  for (hsize_t d : p.dims) n *= static_cast<size_t>(d);
  if (n == 0) return;
  std::vector<T> buf(n);
  VG_CHECK(H5Dread(src, native_type(p.dtype), H5S_ALL, H5S_ALL, H5P_DEFAULT, buf.data()) >= 0,
           where << ": cannot read it (" << reason() << ")");
  VG_CHECK(dst->try_write_all(buf.data()), part << ": cannot write dataset '" << p.name << "'");
}

template <typename T>
void copy_dataset_as(hid_t src, const Plan& p, File* out, const std::string& where) {
  if (p.kind == Plan::Kind::kRows) {
    const std::vector<std::int64_t> row_shape(p.dims.begin() + 1, p.dims.end());
    Dataset dst = out->create_dataset(p.name, p.dtype, row_shape, p.options);
    copy_rows<T>(src, p, &dst, where);
    write_attributes(dst, p.attributes, out->path() + ": dataset '" + p.name + "'");
  } else {
    const std::vector<std::int64_t> dims(p.dims.begin(), p.dims.end());
    Dataset dst = out->try_create_fixed_dataset(p.name, p.dtype, dims);
    VG_CHECK(dst.valid(), out->path() << ": cannot create dataset '" << p.name << "'");
    copy_whole<T>(src, p, &dst, where, out->path());
    write_attributes(dst, p.attributes, out->path() + ": dataset '" + p.name + "'");
  }
}

void copy_dataset(hid_t file, const Plan& p, File* out, const std::string& in) {
  const std::string where = in + ": dataset '" + p.name + "'";
  if (p.kind == Plan::Kind::kStrings) {
    out->write_strings(p.name, p.strings);
    Dataset dst = out->try_open_dataset(p.name);
    VG_CHECK(dst.valid(), out->path() << ": cannot reopen string dataset '" << p.name << "'");
    write_attributes(dst, p.attributes, out->path() + ": dataset '" + p.name + "'");
    return;
  }
  Handle src(H5Dopen2(file, p.name.c_str(), H5P_DEFAULT));
  VG_CHECK(src >= 0, where << ": cannot open it (" << reason() << ")");
  switch (p.dtype) {
    case DType::kUInt8: copy_dataset_as<std::uint8_t>(src, p, out, where); break;
    case DType::kInt32: copy_dataset_as<std::int32_t>(src, p, out, where); break;
    case DType::kInt64: copy_dataset_as<std::int64_t>(src, p, out, where); break;
    case DType::kFloat32: copy_dataset_as<float>(src, p, out, where); break;
    case DType::kFloat64: copy_dataset_as<double>(src, p, out, where); break;
  }
}

// The names of the root group's links, each a hard link to a dataset; throws naming the first
// link that is anything else.
std::vector<std::string> dataset_links(hid_t file, const std::string& in) {
  struct Listing {
    std::vector<std::string> names;
    std::string problem;
  } listing;
  const auto visit = [](hid_t group, const char* name, const H5L_info_t* info, void* data) -> herr_t {
    auto* l = static_cast<Listing*>(data);
    if (info->type != H5L_TYPE_HARD) {
      l->problem = std::string("a soft, external or user-defined link '") + name + "'";
      return 1;
    }
    Handle obj(H5Oopen(group, name, H5P_DEFAULT));
    const H5I_type_t type = obj < 0 ? H5I_BADID : H5Iget_type(obj);
    if (type == H5I_GROUP) l->problem = std::string("a group '") + name + "' (nested groups cannot be copied)";
    else if (type == H5I_DATATYPE) l->problem = std::string("a named datatype '") + name + "'";
    else if (type != H5I_DATASET) l->problem = std::string("an object '") + name + "' that cannot be opened";
    if (!l->problem.empty()) return 1;
    l->names.push_back(name);
    return 0;
  };
  hsize_t index = 0;
  const herr_t st = H5Literate(file, H5_INDEX_NAME, H5_ITER_INC, &index, visit, &listing);
  VG_CHECK(listing.problem.empty(),
           in << " holds " << listing.problem << "; upgrade-h5 copies root-level datasets and attributes only");
  VG_CHECK(st >= 0, in << ": cannot list its root group (" << reason() << ")");
  return listing.names;
}

bool is_regular_file(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace

UpgradeResult upgrade_file(const std::string& in, const std::string& out) {
  const QuietErrors quiet;
  VG_CHECK(is_regular_file(in), in << ": no such file");
  UpgradeResult result;
  const std::string problem = check_file_format(in);
  if (problem.empty()) {
    if (File::try_open(in).valid()) {
      result.already_current = true;
      return result;
    }
    // A checksummed superblock over objects without checksums (or a corrupt file): converted
    // when HDF5 opens it, else refused below with HDF5's reason.
  } else {
    VG_CHECK(problem.rfind(kOldFormatProblem, 0) == 0, in << ": " << problem);
  }
  const std::string part = out + ".part";
  try {
    Handle src(H5Fopen(in.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    VG_CHECK(src >= 0, in << ": cannot open HDF5 file, corrupt or truncated? (" << reason() << ")");
    const std::vector<Attribute> file_attributes = read_attributes(src, in);
    std::vector<Plan> plans;
    for (const auto& name : dataset_links(src, in)) plans.push_back(plan_dataset(src, name, in));
    File dst = File::create(part);
    write_attributes(dst, file_attributes, part);
    result.attributes += static_cast<std::int64_t>(file_attributes.size());
    for (const auto& p : plans) {
      copy_dataset(src, p, &dst, in);
      ++result.datasets;
      result.attributes += static_cast<std::int64_t>(p.attributes.size());
    }
    dst.flush();
    dst.close();
    File::open(part);  // the format checks of every reader
  } catch (...) {
    std::remove(part.c_str());
    throw;
  }
  if (std::rename(part.c_str(), out.c_str()) != 0) {
    const int err = errno;
    std::remove(part.c_str());
    VG_FAIL(in << ": cannot rename '" << part << "' to '" << out << "' (" << std::strerror(err) << ")");
  }
  return result;
}

}  // namespace voxgrasp::h5
