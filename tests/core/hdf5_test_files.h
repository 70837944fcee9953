// What the HDF5 tests share: a fresh temporary folder, a file's bytes, and a fixed-length string
// attribute written with the C API (as older files and other programs have them).
#pragma once

#include <hdf5.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace voxgrasp::test {

// <temp>/<prefix>_<pid>_<name>, emptied and created.
inline std::filesystem::path fresh_temp_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name);
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

inline std::vector<char> read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A scalar ASCII string attribute of exactly value.size() bytes, null-padded.
inline void write_fixed_ascii_attribute(hid_t obj, const char* name, const std::string& value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, value.size());
  H5Tset_strpad(type, H5T_STR_NULLPAD);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, value.data());
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

// Overwrites the middle byte of the stored chunk of dataset `name` in `path` that holds row
// `row`, as a process killed while rewriting that chunk leaves it; false when it cannot be found.
inline bool damage_chunk(const std::string& path, const std::string& name, hsize_t row) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t set = file < 0 ? -1 : H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t space = set < 0 ? -1 : H5Dget_space(set);
  const hid_t dcpl = set < 0 ? -1 : H5Dget_create_plist(set);
  bool found = false;
  haddr_t address = 0;
  hsize_t bytes = 0;
  if (space >= 0 && dcpl >= 0) {
    const int rank = H5Sget_simple_extent_ndims(space);
    std::vector<hsize_t> chunk(static_cast<size_t>(rank)), offset(static_cast<size_t>(rank), 0);
    H5Pget_chunk(dcpl, rank, chunk.data());
    offset[0] = row / chunk[0] * chunk[0];
    unsigned filters = 0;
    found = H5Dget_chunk_info_by_coord(set, offset.data(), &filters, &address, &bytes) >= 0 && bytes > 0;
  }
  if (dcpl >= 0) H5Pclose(dcpl);
  if (space >= 0) H5Sclose(space);
  if (set >= 0) H5Dclose(set);
  if (file >= 0) H5Fclose(file);
  if (!found) return false;
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  const auto at = static_cast<std::streamoff>(address + bytes / 2);
  f.seekg(at);
  const char old = static_cast<char>(f.get());
  f.seekp(at);
  f.put(static_cast<char>(old ^ 0x5a));
  return static_cast<bool>(f);
}

}  // namespace voxgrasp::test
