// The format checks of hdf5_format.h: the superblock and the object headers' first bytes, read
// with pread, before HDF5 parses them. Layouts from the HDF5 File Format Specification (version
// 3.0): superblock versions 2 and 3 (IV.A.1.b), version 2 object header prefix (IV.A.1.b of the
// data object headers).
#include "core/hdf5_format.h"

#include <hdf5.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <sstream>

namespace voxgrasp::h5 {
namespace {

#if H5_VERSION_GE(1, 12, 0)
using LinkInfo = H5L_info1_t;
#define VOXGRASP_H5_ITERATE H5Literate1
#else
using LinkInfo = H5L_info_t;
#define VOXGRASP_H5_ITERATE H5Literate
#endif

// A file opened for reading its first bytes; closed at scope exit.
class RawFile {
 public:
  explicit RawFile(const std::string& path) : fd_(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
    struct stat st;
    if (fd_ >= 0 && ::fstat(fd_, &st) == 0) size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~RawFile() {
    if (fd_ >= 0) ::close(fd_);
  }
  RawFile(const RawFile&) = delete;
  RawFile& operator=(const RawFile&) = delete;

  bool ok() const { return fd_ >= 0; }
  std::uint64_t size() const { return size_; }
  // `n` bytes at `offset` into out; false when the file holds fewer.
  bool read(std::uint64_t offset, void* out, size_t n) const {
    if (offset > size_ || n > size_ - offset) return false;
    size_t done = 0;
    while (done < n) {
      const ssize_t r = ::pread(fd_, static_cast<char*>(out) + done, n - done, static_cast<off_t>(offset + done));
      if (r <= 0) return false;
      done += static_cast<size_t>(r);
    }
    return true;
  }

 private:
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// Little-endian unsigned integer of `bytes` bytes (1..8).
std::uint64_t little_endian(const unsigned char* p, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

// "" when a version 2 object header starts at `address` and its first chunk (and checksum) lies
// inside the file; else the reason.
std::string header_problem(const RawFile& file, std::uint64_t address) {
  // Signature (4), version (1), flags (1), four times (16, if flags bit 5), two attribute phase
  // limits (4, if flags bit 4), the size of chunk 0 (1 << (flags & 3) bytes).
  unsigned char b[4 + 1 + 1 + 16 + 4 + 8];
  std::ostringstream os;
  if (!file.read(address, b, 6)) {
    os << "an object at byte " << address << ", past the file's end (" << file.size() << " bytes; truncated?)";
    return os.str();
  }
  if (std::memcmp(b, "OHDR", 4) != 0 || b[4] != 2) {
    os << "an object header at byte " << address
       << " without a checksum (not a version 2 header: an older voxgrasp, another program, or corrupt)";
    return os.str();
  }
  const unsigned flags = b[5];
  const size_t prefix = 6 + ((flags & 0x20) ? 16 : 0) + ((flags & 0x10) ? 4 : 0);
  const int size_bytes = 1 << (flags & 0x03);
  if (!file.read(address, b, prefix + size_bytes)) {
    os << "an object header at byte " << address << " cut off by the file's end (truncated?)";
    return os.str();
  }
  const std::uint64_t chunk0 = little_endian(b + prefix, size_bytes);
  const std::uint64_t end = address + prefix + size_bytes;
  if (chunk0 > file.size() || end + chunk0 + 4 > file.size()) {
    os << "an object header at byte " << address << " claiming " << chunk0 << " bytes, past the file's end ("
       << file.size() << " bytes; truncated or corrupt)";
    return os.str();
  }
  return "";
}

struct Walk {
  const RawFile* file = nullptr;
  std::set<haddr_t> visited;  // object addresses (hard links may form cycles)
  std::string prefix;         // path of the group being listed, "" for the root
  std::string problem;
};

herr_t visit_link(hid_t group, const char* name, const LinkInfo* info, void* data);

// "" when `object`'s attributes are stored in its header (compact), else the reason. Dense
// storage (a fractal heap and a B-tree, used past 8 attributes by default) is never written by the
// layer, and HDF5 1.10 crashes on some damaged ones while cleaning up after the checksum failure.
std::string attribute_storage_problem(hid_t object) {
#if H5_VERSION_GE(1, 12, 0)
  H5O_info2_t info;
  H5O_native_info_t native;
  if (H5Oget_info3(object, &info, H5O_INFO_NUM_ATTRS) < 0 ||
      H5Oget_native_info(object, &native, H5O_NATIVE_INFO_HDR) < 0)
    return "an object whose header cannot be read (corrupt)";
  const std::uint64_t present = native.hdr.mesg.present;
#else
  H5O_info_t info;
  if (H5Oget_info2(object, &info, H5O_INFO_HDR | H5O_INFO_NUM_ATTRS) < 0)
    return "an object whose header cannot be read (corrupt)";
  const std::uint64_t present = info.hdr.mesg.present;
#endif
  constexpr std::uint64_t kAttributeMessage = std::uint64_t{1} << 0x0C;  // message type 12
  if (info.num_attrs > 0 && !(present & kAttributeMessage))
    return "attributes in dense storage (voxgrasp keeps them in the object header)";
  return "";
}

// "" when `group` keeps its links in its header (compact), else the reason (dense storage, as
// for attributes above, or the version 1 symbol table, which has no checksum).
std::string link_storage_problem(hid_t group) {
  H5G_info_t info;
  if (H5Gget_info(group, &info) < 0) return "a group whose links cannot be read (corrupt)";
  if (info.storage_type != H5G_STORAGE_TYPE_COMPACT)
    return "a group with links outside its header (voxgrasp keeps them in the header)";
  return "";
}

// Lists the links of `group` (path `prefix`) into walk; false when a problem stopped it.
bool walk_group(hid_t group, const std::string& prefix, Walk* walk) {
  for (const std::string& problem : {link_storage_problem(group), attribute_storage_problem(group)}) {
    if (!problem.empty()) {
      walk->problem = (prefix.empty() ? std::string("root group") : "'" + prefix.substr(0, prefix.size() - 1) + "'") +
                      ": " + problem;
      return false;
    }
  }
  const std::string outer = walk->prefix;
  walk->prefix = prefix;
  hsize_t index = 0;
  const herr_t status = VOXGRASP_H5_ITERATE(group, H5_INDEX_NAME, H5_ITER_INC, &index, visit_link, walk);
  walk->prefix = outer;
  if (walk->problem.empty() && status < 0) walk->problem = "links that cannot be listed (corrupt)";
  return walk->problem.empty();
}

herr_t visit_link(hid_t group, const char* name, const LinkInfo* info, void* data) {
  auto* walk = static_cast<Walk*>(data);
  const std::string path = walk->prefix + name;
  if (info->type == H5L_TYPE_SOFT) return 0;  // its target has a hard link, or it cannot be opened
  if (info->type != H5L_TYPE_HARD) {
    walk->problem = "an external or user-defined link '" + path + "' (voxgrasp files hold none)";
    return 1;
  }
  const haddr_t address = info->u.address;
  if (!walk->visited.insert(address).second) return 0;
  const std::string problem = header_problem(*walk->file, address);
  if (!problem.empty()) {
    walk->problem = "'" + path + "': " + problem;
    return 1;
  }
  const hid_t object = H5Oopen(group, name, H5P_DEFAULT);  // its header is checksummed: safe to parse
  if (object < 0) return 0;                                // read where it is used, with that reader's message
  bool ok = true;
  if (H5Iget_type(object) == H5I_GROUP) {
    ok = walk_group(object, path + "/", walk);
  } else {
    const std::string attributes = attribute_storage_problem(object);
    if (!attributes.empty()) {
      walk->problem = "'" + path + "': " + attributes;
      ok = false;
    }
  }
  H5Oclose(object);
  return ok ? 0 : 1;
}

}  // namespace

const char kOldFormatProblem[] = "written without metadata checksums";

std::string check_file_format(const std::string& path) {
  const RawFile file(path);
  if (!file.ok()) return "cannot open it for reading (" + std::string(std::strerror(errno)) + ")";
  // Signature (8), version (1), size of offsets (1), size of lengths (1), consistency flags (1),
  // base address, superblock extension address, end-of-file address, root object header address
  // (8 bytes each), checksum (4).
  unsigned char b[48];
  static const unsigned char kSignature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  if (!file.read(0, b, 9) || std::memcmp(b, kSignature, 8) != 0) return "not an HDF5 file";
  std::ostringstream os;
  if (b[8] < 2) {
    os << kOldFormatProblem << " (HDF5 superblock version " << int(b[8])
       << ") by an older voxgrasp or another program; voxgrasp reads only the checksummed files it writes: "
          "convert it with `voxgrasp upgrade-h5 "
       << path << "` (docs/perception.md, \"HDF5 layer\")";
    return os.str();
  }
  if (b[8] > 3) {
    os << "HDF5 superblock version " << int(b[8]) << ", which voxgrasp does not write (another program's, or corrupt)";
    return os.str();
  }
  if (!file.read(0, b, sizeof(b))) return "an HDF5 file cut off inside its superblock (truncated)";
  if (b[9] != 8 || b[10] != 8) {
    os << int(b[9]) << "-byte addresses and " << int(b[10])
       << "-byte lengths; voxgrasp writes 8-byte ones (corrupt or another program's)";
    return os.str();
  }
  const std::uint64_t base = little_endian(b + 12, 8);
  const std::uint64_t root = little_endian(b + 36, 8);
  if (base != 0) return "a user block or a base address other than 0 (not a voxgrasp file, or corrupt)";
  const std::string problem = header_problem(file, root);
  return problem.empty() ? "" : "root group: " + problem;
}

std::string check_object_headers(std::int64_t file, const std::string& path) {
  const RawFile raw(path);
  if (!raw.ok()) return "cannot open it for reading (" + std::string(std::strerror(errno)) + ")";
  Walk walk;
  walk.file = &raw;
  walk_group(static_cast<hid_t>(file), "", &walk);
  return walk.problem;
}

}  // namespace voxgrasp::h5
