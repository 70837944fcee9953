// The one HDF5 layer: small RAII classes over the HDF5 C API, used by the datasets (data/) and
// the checkpoints (nn/). Files are created and opened with clear errors; datasets are either
// chunked + gzip-compressed extendible [N, row_shape...] datasets, appended row by row and read
// back by row ranges, or fixed-shape datasets written and read whole; files and datasets carry
// scalar and string attributes; files hold string lists. HDF5 types stay in hdf5_io.cpp; handles
// are held as int64 (hid_t in HDF5 ≥ 1.10).
//
//   h5::File f = h5::File::create("out/grasps.h5");
//   h5::Dataset label = f.create_dataset("label", h5::DType::kUInt8, {});        // [N]
//   h5::Dataset vox = f.create_dataset("voxels", h5::DType::kUInt8, {32, 32, 32}); // [N, 32, 32, 32]
//   vox.append(cells.data(), 1); label.append(&y, 1); f.flush();
//
// Errors: the plain calls throw voxgrasp::Error naming the file, the dataset and HDF5's own reason
// from its error stack. The try_ calls never throw: they return false, an invalid object or a
// status, and leave the wording to the caller (checkpoints name the checkpoint instead).
//
// HDF5's automatic error printing (its error stack on stderr) is silenced for the duration of each
// call into this layer and the caller's handler is restored on return, so the layer prints
// nothing and a program's own HDF5 settings outside it are left as they were.
//
// Not thread-safe (the Debian HDF5 is built without the thread-safe option): use one thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace voxgrasp::h5 {

enum class DType { kUInt8, kInt32, kInt64, kFloat32, kFloat64 };
const char* dtype_name(DType t);

template <typename T>
struct DTypeOf;
template <>
struct DTypeOf<std::uint8_t> {
  static constexpr DType value = DType::kUInt8;
};
template <>
struct DTypeOf<std::int32_t> {
  static constexpr DType value = DType::kInt32;
};
template <>
struct DTypeOf<std::int64_t> {
  static constexpr DType value = DType::kInt64;
};
template <>
struct DTypeOf<float> {
  static constexpr DType value = DType::kFloat32;
};
template <>
struct DTypeOf<double> {
  static constexpr DType value = DType::kFloat64;
};

struct DatasetOptions {
  // Rows per chunk; 0 picks about 256 KiB per chunk (at least 1 row).
  std::int64_t chunk_rows = 0;
  // gzip (deflate) level 0..9; 0 = uncompressed.
  int compression = 4;
  // Byte shuffle before deflate (helps float data).
  bool shuffle = true;
};

// Bytes File::reserve's callers add to the datasets' append_bytes_bound for the metadata an
// append changes (chunk index, object headers) and deflate's worst-case growth.
constexpr std::int64_t kReserveSlack = 256 * 1024;

// How a string attribute is stored. Strings are fixed-length (hdf5_format.h): h5py reads them
// as bytes.
enum class StringType {
  kUtf8,        // UTF-8 of the string's length (at least 1), null-padded (the datasets)
  kFixedAscii,  // ASCII of the string's length (at least 1), null-padded (checkpoints)
};

// How a try_set_attribute call ended.
enum class AttributeWrite { kDone, kNotCreated, kNotWritten };

// What a file (its root group) and a dataset share: an HDF5 identifier and attributes.
class Object {
 public:
  bool valid() const { return id_ >= 0; }

  // Replaces attribute `name` with a scalar string stored as `type`.
  AttributeWrite try_set_attribute(const std::string& name, const std::string& value, StringType type);
  // Replaces attribute `name` with a scalar 32-bit little-endian integer.
  AttributeWrite try_set_attribute(const std::string& name, std::int32_t value);
  // The same with a 64-bit little-endian integer, or a little-endian IEEE double.
  AttributeWrite try_set_attribute(const std::string& name, std::int64_t value);
  AttributeWrite try_set_attribute(const std::string& name, double value);
  // A scalar string attribute (fixed or variable length, any character set) or one converted to
  // int; false, leaving `value` as it was, when it is absent or unreadable.
  bool try_get_attribute(const std::string& name, std::string* value) const;
  bool try_get_attribute(const std::string& name, int* value) const;

 protected:
  Object() = default;
  ~Object() = default;

  std::int64_t id_ = -1;
};

// One dataset: either [rows, row_shape...] with an extendible first dimension (create_dataset,
// dataset), or of fixed shape, written and read whole (try_create_fixed_dataset, try_open_dataset).
class Dataset : public Object {
 public:
  Dataset() = default;
  ~Dataset();
  Dataset(Dataset&& other) noexcept;
  Dataset& operator=(Dataset&& other) noexcept;
  Dataset(const Dataset&) = delete;
  Dataset& operator=(const Dataset&) = delete;

  const std::string& name() const { return name_; }
  // dtype() and row_shape() are filled by File::dataset and File::create_dataset.
  DType dtype() const { return dtype_; }
  std::int64_t rows() const;
  // Dimensions after the first ({} for a 1-D dataset [N]).
  const std::vector<std::int64_t>& row_shape() const { return row_shape_; }
  std::int64_t row_elements() const;

  // Appends `count` rows (count * row_elements() values, row-major). Throws on a dtype mismatch.
  template <typename T>
  void append(const T* data, std::int64_t count) {
    append_raw(data, DTypeOf<T>::value, count);
  }
  template <typename T>
  void append(const std::vector<T>& data) {
    append_raw(data.data(), DTypeOf<T>::value, rows_of(data.size()));
  }
  // Rows [start, start + count) as count * row_elements() values. Throws when out of range.
  template <typename T>
  std::vector<T> read(std::int64_t start, std::int64_t count) const {
    std::vector<T> out(static_cast<size_t>(count * row_elements()));
    read_into(start, count, out.data());
    return out;
  }
  // The same into `out`, which holds count * row_elements() values.
  template <typename T>
  void read_into(std::int64_t start, std::int64_t count, T* out) const {
    read_raw(out, DTypeOf<T>::value, start, count);
  }
  template <typename T>
  std::vector<T> read_all() const {
    return read<T>(0, rows());
  }
  // A bound on the bytes that appending `rows` rows adds to the file: the rows and the partly
  // filled chunk that is written again (deflate does not grow these beyond their raw size by more
  // than the slack File::reserve's callers add). For File::reserve.
  std::int64_t append_bytes_bound(std::int64_t rows) const;
  // Shrinks (or grows, zero-filled) the first dimension: used on resume to drop a partial row.
  void resize(std::int64_t rows);
  // The rows that read back whole: rows(), or the first row of the last chunk when that chunk
  // fails its checks (Fletcher-32, deflate). An append rewrites the last chunk in place before
  // HDF5 updates the chunk's recorded size, so a process killed between the two leaves that one
  // chunk unreadable; the chunks before it are never written again. Used on resume.
  std::int64_t intact_rows() const;

  // Every dimension ({} for a scalar); false when the shape cannot be read.
  bool try_shape(std::vector<std::int64_t>* dims) const;
  // The whole dataset from / into `data` (as many values as the shape holds, converting).
  template <typename T>
  bool try_write_all(const T* data) {
    return try_write_all_raw(data, DTypeOf<T>::value);
  }
  template <typename T>
  bool try_read_all(T* out) const {
    return try_read_all_raw(out, DTypeOf<T>::value);
  }

 private:
  friend class File;
  void append_raw(const void* data, DType type, std::int64_t count);
  void read_raw(void* out, DType type, std::int64_t start, std::int64_t count) const;
  // Rows [start, start + count) into `out` (in range); false when HDF5 cannot read them.
  bool try_read_rows(void* out, DType type, std::int64_t start, std::int64_t count) const;
  bool try_write_all_raw(const void* data, DType type);
  bool try_read_all_raw(void* out, DType type) const;
  std::int64_t rows_of(size_t values) const;

  std::string name_;
  std::string file_;  // for messages
  DType dtype_ = DType::kUInt8;
  std::vector<std::int64_t> row_shape_;
  std::int64_t chunk_rows_ = 1;  // rows per chunk (1 for a contiguous dataset)
};

class File : public Object {
 public:
  enum class Mode { kRead, kReadWrite };

  File() = default;
  ~File();
  File(File&& other) noexcept;
  File& operator=(File&& other) noexcept;
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  // Creates (truncating) `path`; its folder must exist. Throws naming the path.
  static File create(const std::string& path);
  // Opens an existing HDF5 file in the checksummed format this layer writes (hdf5_format.h);
  // throws "F: no such file", "F: not an HDF5 file", "F: written without metadata checksums
  // ..." or the HDF5 reason (e.g. a truncated file).
  static File open(const std::string& path, Mode mode = Mode::kRead);
  // open(path, kReadWrite) for a job that resumes writing `path`, which a kill may have left
  // shorter than its superblock records (HDF5 trims the free end of the file before it records
  // the new end): such a file is grown back to the recorded size first (`*extended` true).
  static File open_for_resume(const std::string& path, bool* extended = nullptr);
  static bool exists(const std::string& path);
  // The same without the checks and messages: an invalid File on failure.
  static File try_create(const std::string& path);
  static File try_open(const std::string& path, Mode mode = Mode::kRead);

  const std::string& path() const { return path_; }

  bool has_dataset(const std::string& name) const;
  // Throws "F has no dataset 'name'".
  Dataset dataset(const std::string& name) const;
  // A new extendible dataset [0, row_shape...]. Throws when it exists.
  Dataset create_dataset(const std::string& name, DType type, const std::vector<std::int64_t>& row_shape,
                         const DatasetOptions& options = {});
  std::vector<std::string> dataset_names() const;
  // A new dataset of fixed shape `dims` ({} = a scalar), uncompressed, one chunk checked by
  // Fletcher-32 (contiguous when it has no elements); any
  // existing dataset opened for whole reads. Invalid on failure.
  Dataset try_create_fixed_dataset(const std::string& name, DType type, const std::vector<std::int64_t>& dims);
  Dataset try_open_dataset(const std::string& name) const;
  // The links of the root group in name order: their number (-1 when they cannot be listed) and
  // the name of link `index`.
  std::int64_t try_link_count() const;
  bool try_link_name(std::int64_t index, std::string* name) const;

  // A 1-D dataset of fixed-length UTF-8 strings, null-padded to the longest (h5py reads bytes).
  void write_strings(const std::string& name, const std::vector<std::string>& values);
  std::vector<std::string> read_strings(const std::string& name) const;

  // File-level attributes (scalars; strings are fixed-length UTF-8). Setting replaces.
  void set_attribute(const std::string& name, const std::string& value);
  void set_attribute(const std::string& name, const char* value) { set_attribute(name, std::string(value)); }
  void set_attribute(const std::string& name, std::int64_t value);
  void set_attribute(const std::string& name, double value);
  bool has_attribute(const std::string& name) const;
  // Throw "F has no attribute 'name'" or name the wrong type.
  std::string attribute_string(const std::string& name) const;
  std::int64_t attribute_int(const std::string& name) const;
  double attribute_double(const std::string& name) const;

  // Writes everything buffered (data and metadata) to disk, then trims what reserve() set aside.
  void flush();
  bool try_flush();
  // Makes sure the next `bytes` bytes past the file's end can be written (posix_fallocate from
  // HDF5's end of allocated space), so that appends and the flush after them cannot run out of
  // disk half way, which would leave the file unreadable. Throws "F: no room for N more bytes
  // (reason); it holds what was written before" when the disk is full (a file size limit raises
  // SIGXFSZ, which ends the process unless it is ignored; the file stays intact either way). The
  // next flush() trims the file back to HDF5's end. Copy-on-write file systems (btrfs, ZFS) need
  // new blocks for HDF5's in-place metadata rewrites as well, which this does not cover.
  void reserve(std::int64_t bytes);
  void close();

 private:
  // The file descriptor (default driver) and HDF5's end of allocated space; false on failure.
  bool descriptor(int* fd, std::uint64_t* end) const;
  std::string path_;
  bool reserved_ = false;  // reserve() grew the file past HDF5's end
};

}  // namespace voxgrasp::h5
