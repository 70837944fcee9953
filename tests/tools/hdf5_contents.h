// Every dataset of an HDF5 file (any group depth) as its shape and bytes, for tests that compare
// two files dataset by dataset (expect_same_datasets): numeric data as the file stores it, variable-length strings as
// their text. Attributes are left out (they hold run times and versions).
#pragma once

#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdint>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace voxgrasp::test {

struct DatasetContents {
  std::vector<hsize_t> shape;
  std::string bytes;  // the values, or the strings joined by '\0'
  bool operator==(const DatasetContents& o) const { return shape == o.shape && bytes == o.bytes; }
};
using Hdf5Contents = std::map<std::string, DatasetContents>;

namespace detail {

inline herr_t visit_dataset(hid_t root, const char* name, const H5O_info_t* info, void* out_ptr) {
  if (info->type != H5O_TYPE_DATASET) return 0;
  auto& out = *static_cast<Hdf5Contents*>(out_ptr);
  const hid_t ds = H5Dopen2(root, name, H5P_DEFAULT);
  if (ds < 0) return -1;
  const hid_t space = H5Dget_space(ds);
  const hid_t type = H5Dget_type(ds);
  DatasetContents c;
  const int rank = H5Sget_simple_extent_ndims(space);
  c.shape.resize(static_cast<size_t>(rank > 0 ? rank : 0));
  if (rank > 0) H5Sget_simple_extent_dims(space, c.shape.data(), nullptr);
  const hssize_t count = H5Sget_simple_extent_npoints(space);
  herr_t status = 0;
  if (H5Tget_class(type) == H5T_STRING && H5Tis_variable_str(type) > 0) {
    std::vector<char*> strings(static_cast<size_t>(count), nullptr);
    const hid_t mem = H5Tcopy(H5T_C_S1);
    H5Tset_size(mem, H5T_VARIABLE);
    H5Tset_cset(mem, H5Tget_cset(type));
    status = count > 0 ? H5Dread(ds, mem, H5S_ALL, H5S_ALL, H5P_DEFAULT, strings.data()) : 0;
    for (char* s : strings) c.bytes += std::string(s ? s : "") + '\0';
    if (count > 0 && status >= 0) H5Dvlen_reclaim(mem, space, H5P_DEFAULT, strings.data());
    H5Tclose(mem);
  } else {
    // Numbers in the machine's layout; fixed-length strings as stored.
    const hid_t native = H5Tget_class(type) == H5T_STRING ? H5Tcopy(type) : H5Tget_native_type(type, H5T_DIR_ASCEND);
    c.bytes.resize(static_cast<size_t>(count) * H5Tget_size(native));
    status = count > 0 ? H5Dread(ds, native, H5S_ALL, H5S_ALL, H5P_DEFAULT, c.bytes.data()) : 0;
    H5Tclose(native);
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  if (status < 0) return -1;
  out[name] = std::move(c);
  return 0;
}

}  // namespace detail

// Throws std::runtime_error naming the file when it cannot be opened or a dataset read.
inline Hdf5Contents read_hdf5_contents(const std::string& path) {
  Hdf5Contents out;
  H5E_auto2_t old_func = nullptr;
  void* old_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &old_func, &old_data);
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  herr_t status = -1;
  if (f >= 0) {
    status = H5Ovisit(f, H5_INDEX_NAME, H5_ITER_NATIVE, detail::visit_dataset, &out);
    H5Fclose(f);
  }
  H5Eset_auto2(H5E_DEFAULT, old_func, old_data);
  if (status < 0) throw std::runtime_error(path + ": cannot read as HDF5");
  return out;
}

// Every dataset of `expected_path` is in `actual_path` with the same shape and bytes, and there
// are no others (GoogleTest assertions).
inline void expect_same_datasets(const std::string& expected_path, const std::string& actual_path) {
  const Hdf5Contents expected = read_hdf5_contents(expected_path);
  Hdf5Contents actual;
  ASSERT_NO_THROW(actual = read_hdf5_contents(actual_path));
  ASSERT_FALSE(expected.empty());
  for (const auto& [name, contents] : expected) {
    auto it = actual.find(name);
    ASSERT_NE(it, actual.end()) << actual_path << " lacks dataset " << name;
    EXPECT_TRUE(it->second == contents) << "dataset " << name << " differs: " << it->second.bytes.size()
                                        << " bytes against " << contents.bytes.size();
  }
  EXPECT_EQ(actual.size(), expected.size());
}

}  // namespace voxgrasp::test
