// core/hdf5_upgrade: files of HDF5's older format (as earlier voxgrasp versions wrote, made here
// with the raw C API and its default, oldest format) convert into files the layer opens, with every
// value bit for bit, the chunking and compression kept; current files are left alone; what cannot
// be copied gives one error and no output.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "core/hdf5_upgrade.h"
#include "tests/core/hdf5_test_files.h"
#include "tests/expect_error.h"

namespace fs = std::filesystem;
using namespace voxgrasp;
using test::expect_error;

namespace {

fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir("voxgrasp_test_h5upgrade", name); }
using test::read_bytes;

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Values whose bits a conversion through another type would change: a NaN with a payload, -0,
// a subnormal, infinities, and plain numbers. 10 rows of [2, 3].
std::vector<float> tricky_floats() {
  std::vector<float> v(10 * 6);
  for (size_t i = 0; i < v.size(); ++i) v[i] = 0.1f * static_cast<float>(i) - 2.0f;
  const std::uint32_t nan_bits = 0x7fc12345u;
  std::memcpy(&v[1], &nan_bits, 4);
  v[2] = -0.0f;
  v[3] = std::numeric_limits<float>::denorm_min();
  v[4] = std::numeric_limits<float>::infinity();
  v[5] = -std::numeric_limits<float>::infinity();
  return v;
}

const std::vector<std::uint8_t> kLabels{0, 1, 255, 3, 4, 128, 6};
const std::vector<double> kWeights{1.5, -2.0, 1e-310, 4.0};  // 1e-310: subnormal
const std::int64_t kCount = -(std::int64_t{1} << 40);
const std::vector<std::string> kNames{"box", "mug with handle", "", "t\xc3\xa4sse"};

void vlen_string_attr(hid_t obj, const char* name, const char* value) {
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  H5Tset_cset(type, H5T_CSET_UTF8);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, type, &value);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
}

void scalar_attr(hid_t obj, const char* name, hid_t file_type, hid_t mem_type, const void* value) {
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(obj, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, mem_type, value);
  H5Aclose(attr);
  H5Sclose(space);
}

// An extendible dataset [rows, row...] chunked `chunk_rows` rows, deflate `level` (0: none), with
// shuffle when `shuffle`, holding `data`.
void extendible(hid_t file, const char* name, hid_t type, const std::vector<hsize_t>& row, hsize_t rows,
                hsize_t chunk_rows, int level, bool shuffle, const void* data) {
  std::vector<hsize_t> dims{rows}, maxdims{H5S_UNLIMITED}, chunk{chunk_rows};
  for (hsize_t d : row) {
    dims.push_back(d);
    maxdims.push_back(d);
    chunk.push_back(d);
  }
  const hid_t space = H5Screate_simple(static_cast<int>(dims.size()), dims.data(), maxdims.data());
  const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  H5Pset_chunk(dcpl, static_cast<int>(chunk.size()), chunk.data());
  if (shuffle) H5Pset_shuffle(dcpl);
  if (level > 0) H5Pset_deflate(dcpl, static_cast<unsigned>(level));
  const hid_t ds = H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  H5Dwrite(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
  H5Dclose(ds);
  H5Pclose(dcpl);
  H5Sclose(space);
}

// A file in HDF5's default (oldest: superblock 0, version 1 object headers) format with what
// earlier voxgrasp versions wrote: extendible chunked datasets, a fixed one, a scalar,
// variable-length strings, attributes of several types on the file and on datasets.
std::string write_old_file(const fs::path& dir) {
  const std::string path = (dir / "old.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const std::vector<float> x = tricky_floats();
  extendible(file, "x", H5T_NATIVE_FLOAT, {2, 3}, 10, 4, 6, true, x.data());
  extendible(file, "label", H5T_NATIVE_UINT8, {}, kLabels.size(), 3, 0, false, kLabels.data());

  const hsize_t wdims[2] = {2, 2};
  hid_t space = H5Screate_simple(2, wdims, nullptr);
  const hid_t weights = H5Dcreate2(file, "weights", H5T_IEEE_F64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(weights, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, kWeights.data());
  vlen_string_attr(weights, "role", "parameter");
  const std::int32_t n = 4;
  scalar_attr(weights, "n", H5T_STD_I32LE, H5T_NATIVE_INT32, &n);
  H5Dclose(weights);
  H5Sclose(space);

  space = H5Screate(H5S_SCALAR);
  const hid_t count = H5Dcreate2(file, "count", H5T_STD_I64LE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(count, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, &kCount);
  H5Dclose(count);
  H5Sclose(space);

  const hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, H5T_VARIABLE);
  H5Tset_cset(str, H5T_CSET_UTF8);
  const hsize_t nn = kNames.size();
  space = H5Screate_simple(1, &nn, nullptr);
  const hid_t names = H5Dcreate2(file, "names", str, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  std::vector<const char*> ptrs;
  for (const auto& s : kNames) ptrs.push_back(s.c_str());
  H5Dwrite(names, str, H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data());
  H5Dclose(names);
  H5Sclose(space);
  H5Tclose(str);

  vlen_string_attr(file, "note", "written by an older voxgrasp");
  test::write_fixed_ascii_attribute(file, "kind", "classifier");
  const std::int64_t seed = std::int64_t{1} << 50;
  scalar_attr(file, "seed", H5T_STD_I64LE, H5T_NATIVE_INT64, &seed);
  const double scale = 0.1;
  scalar_attr(file, "scale", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &scale);
  const hid_t x_ds = H5Dopen2(file, "x", H5P_DEFAULT);
  const double unit = 1e-3;
  scalar_attr(x_ds, "unit", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &unit);
  H5Dclose(x_ds);
  H5Fclose(file);
  return path;
}

// Chunk rows and the filters (deflate level or -1, shuffle, Fletcher-32) of dataset `name`.
struct Layout {
  hsize_t chunk_rows = 0;
  int deflate = -1;
  bool shuffle = false, fletcher32 = false;
};

Layout layout_of(const std::string& path, const std::string& name) {
  Layout l;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(ds);
  hsize_t chunk[4] = {0};
  if (H5Pget_layout(dcpl) == H5D_CHUNKED) H5Pget_chunk(dcpl, 4, chunk);
  l.chunk_rows = chunk[0];
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0, values[4] = {0};
    size_t nvalues = 4;
    const H5Z_filter_t id =
        H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nvalues, values, 0, nullptr, nullptr);
    if (id == H5Z_FILTER_DEFLATE) l.deflate = static_cast<int>(values[0]);
    if (id == H5Z_FILTER_SHUFFLE) l.shuffle = true;
    if (id == H5Z_FILTER_FLETCHER32) l.fletcher32 = true;
  }
  H5Pclose(dcpl);
  H5Dclose(ds);
  H5Fclose(file);
  return l;
}

// Whether attribute `name` of the root group is a fixed-length string in character set `cset`,
// and its type's size in bytes.
struct AttrType {
  H5T_class_t cls = H5T_NO_CLASS;
  size_t size = 0;
  bool variable = false;
  H5T_cset_t cset = H5T_CSET_ERROR;
};

AttrType attr_type(const std::string& path, const std::string& object, const std::string& name) {
  AttrType t;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t attr = H5Aopen_by_name(file, object.c_str(), name.c_str(), H5P_DEFAULT, H5P_DEFAULT);
  const hid_t type = H5Aget_type(attr);
  t.cls = H5Tget_class(type);
  t.size = H5Tget_size(type);
  if (t.cls == H5T_STRING) {
    t.variable = H5Tis_variable_str(type) > 0;
    t.cset = H5Tget_cset(type);
  }
  H5Tclose(type);
  H5Aclose(attr);
  H5Fclose(file);
  return t;
}

}  // namespace

TEST(Hdf5Upgrade, OldFileConvertsWithEveryValueBitForBit) {
  const fs::path dir = temp_dir("convert");
  const std::string in = write_old_file(dir);
  expect_error([&] { h5::File::open(in); }, "voxgrasp upgrade-h5 " + in);  // the refusal names the fix
  const std::string out = (dir / "new.h5").string();
  const h5::UpgradeResult r = h5::upgrade_file(in, out);
  EXPECT_FALSE(r.already_current);
  EXPECT_EQ(r.datasets, 5);
  EXPECT_EQ(r.attributes, 7);  // note, kind, seed, scale; x: unit; weights: role, n
  EXPECT_FALSE(fs::exists(out + ".part"));
  EXPECT_EQ(read_bytes(out).at(8), 2) << "superblock version";

  h5::File f = h5::File::open(out);  // the format checks of every reader
  EXPECT_EQ(f.dataset_names(), (std::vector<std::string>{"count", "label", "names", "weights", "x"}));
  const h5::Dataset x = f.dataset("x");
  EXPECT_EQ(x.dtype(), h5::DType::kFloat32);
  EXPECT_EQ(x.row_shape(), (std::vector<std::int64_t>{2, 3}));
  EXPECT_TRUE(same_bits(x.read_all<float>(), tricky_floats()));
  const h5::Dataset label = f.dataset("label");
  EXPECT_EQ(label.dtype(), h5::DType::kUInt8);
  EXPECT_EQ(label.read_all<std::uint8_t>(), kLabels);

  h5::Dataset weights = f.try_open_dataset("weights");
  std::vector<std::int64_t> dims;
  ASSERT_TRUE(weights.valid() && weights.try_shape(&dims));
  EXPECT_EQ(dims, (std::vector<std::int64_t>{2, 2}));
  std::vector<double> w(4);
  ASSERT_TRUE(weights.try_read_all(w.data()));
  EXPECT_TRUE(same_bits(w, kWeights));
  std::string role;
  int n = 0;
  EXPECT_TRUE(weights.try_get_attribute("role", &role) && weights.try_get_attribute("n", &n));
  EXPECT_EQ(role, "parameter");
  EXPECT_EQ(n, 4);

  h5::Dataset count = f.try_open_dataset("count");
  ASSERT_TRUE(count.valid() && count.try_shape(&dims));
  EXPECT_TRUE(dims.empty()) << "a scalar stays a scalar";
  std::int64_t c = 0;
  ASSERT_TRUE(count.try_read_all(&c));
  EXPECT_EQ(c, kCount);

  EXPECT_EQ(f.read_strings("names"), kNames);
  EXPECT_EQ(f.attribute_string("note"), "written by an older voxgrasp");
  EXPECT_EQ(f.attribute_string("kind"), "classifier");
  EXPECT_EQ(f.attribute_int("seed"), std::int64_t{1} << 50);
  EXPECT_EQ(f.attribute_double("scale"), 0.1);
  f.close();

  // Chunk rows, deflate level and shuffle as in the source, Fletcher-32 added.
  const Layout lx = layout_of(out, "x");
  EXPECT_EQ(lx.chunk_rows, 4u);
  EXPECT_EQ(lx.deflate, 6);
  EXPECT_TRUE(lx.shuffle);
  EXPECT_TRUE(lx.fletcher32);
  const Layout ll = layout_of(out, "label");
  EXPECT_EQ(ll.chunk_rows, 3u);
  EXPECT_EQ(ll.deflate, -1);
  EXPECT_FALSE(ll.shuffle);
  EXPECT_TRUE(ll.fletcher32);
  // Attribute types: fixed-length ASCII stays so (checkpoints), variable-length becomes fixed UTF-8,
  // integers keep their width.
  const AttrType kind = attr_type(out, ".", "kind"), note = attr_type(out, ".", "note");
  EXPECT_TRUE(kind.cls == H5T_STRING && !kind.variable && kind.cset == H5T_CSET_ASCII);
  EXPECT_TRUE(note.cls == H5T_STRING && !note.variable && note.cset == H5T_CSET_UTF8);
  EXPECT_EQ(attr_type(out, "weights", "n").size, 4u);
  EXPECT_EQ(attr_type(out, ".", "seed").size, 8u);
  EXPECT_EQ(attr_type(out, "x", "unit").cls, H5T_FLOAT);
  fs::remove_all(dir);
}

// Rows are copied a block of whole chunks at a time (8 MiB): 5 rows of 3 MiB in chunks of one row
// take blocks of 2, 2 and 1 rows.
TEST(Hdf5Upgrade, LargeDatasetsAreCopiedInBlocks) {
  const fs::path dir = temp_dir("blocks");
  const std::string in = (dir / "big.h5").string();
  const hsize_t row = 3 * 1024 * 1024 / 4, rows = 5;
  std::vector<float> v(row * rows);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i % 1000003) * 0.5f;
  const hid_t file = H5Fcreate(in.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  extendible(file, "features", H5T_NATIVE_FLOAT, {row}, rows, 1, 1, false, v.data());
  H5Fclose(file);
  const std::string out = (dir / "big_new.h5").string();
  EXPECT_EQ(h5::upgrade_file(in, out).datasets, 1);
  h5::File f = h5::File::open(out);
  EXPECT_TRUE(same_bits(f.dataset("features").read_all<float>(), v));
  f.close();
  EXPECT_EQ(layout_of(out, "features").chunk_rows, 1u);
  EXPECT_EQ(layout_of(out, "features").deflate, 1);
  fs::remove_all(dir);
}

TEST(Hdf5Upgrade, ACurrentFileIsReportedAndLeftAlone) {
  const fs::path dir = temp_dir("current");
  const std::string in = (dir / "current.h5").string();
  {
    h5::File f = h5::File::create(in);
    f.set_attribute("note", "new format");
    f.write_strings("names", {"a"});
  }
  const std::vector<char> before = read_bytes(in);
  const std::string out = (dir / "out.h5").string();
  const h5::UpgradeResult r = h5::upgrade_file(in, out);
  EXPECT_TRUE(r.already_current);
  EXPECT_EQ(r.datasets, 0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out + ".part"));
  EXPECT_EQ(read_bytes(in), before);
  fs::remove_all(dir);
}

TEST(Hdf5Upgrade, WhatCannotBeCopiedGivesOneErrorAndNoOutput) {
  const fs::path dir = temp_dir("refused");
  const std::string out = (dir / "out.h5").string();
  const auto expect_refused = [&](const std::string& in, const std::string& needle) {
    expect_error([&] { h5::upgrade_file(in, out); }, needle);
    EXPECT_FALSE(fs::exists(out)) << in;
    EXPECT_FALSE(fs::exists(out + ".part")) << in;
  };
  const auto old_file = [&](const std::string& name, auto&& add) {
    const std::string path = (dir / name).string();
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    add(file);
    H5Fclose(file);
    return path;
  };
  const float one = 1.0f;
  const std::string nested = old_file("nested.h5", [&](hid_t file) {
    extendible(file, "a", H5T_NATIVE_FLOAT, {}, 1, 1, 0, false, &one);
    const hid_t g = H5Gcreate2(file, "group", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    extendible(g, "inner", H5T_NATIVE_FLOAT, {}, 1, 1, 0, false, &one);
    H5Gclose(g);
  });
  expect_refused(nested, nested + " holds a group 'group' (nested groups cannot be copied)");

  const std::string compound = old_file("compound.h5", [](hid_t file) {
    const hid_t type = H5Tcreate(H5T_COMPOUND, 8);
    H5Tinsert(type, "a", 0, H5T_NATIVE_FLOAT);
    H5Tinsert(type, "b", 4, H5T_NATIVE_FLOAT);
    const hsize_t n = 1;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    H5Dclose(H5Dcreate2(file, "pairs", type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
    H5Sclose(space);
    H5Tclose(type);
  });
  expect_refused(compound, compound + ": dataset 'pairs' has element type class 6");

  const std::string empty_rows = old_file("empty_rows.h5", [](hid_t file) {
    const hsize_t dims[2] = {0, 0}, maxdims[2] = {H5S_UNLIMITED, H5S_UNLIMITED}, chunk[2] = {4, 1};
    const hid_t space = H5Screate_simple(2, dims, maxdims);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 2, chunk);
    H5Dclose(H5Dcreate2(file, "odd", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, dcpl, H5P_DEFAULT));
    H5Pclose(dcpl);
    H5Sclose(space);
  });
  expect_refused(empty_rows, empty_rows + ": dataset 'odd' has rows of shape [0]");

  // A chunk that does not inflate fails the copy once the output exists: the half-written file
  // is removed.
  const std::string damaged = old_file("damaged.h5", [](hid_t file) {
    const std::vector<float> v(8, 2.0f);
    extendible(file, "x", H5T_NATIVE_FLOAT, {}, 8, 4, 6, false, v.data());
  });
  {
    const hid_t file = H5Fopen(damaged.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t ds = H5Dopen2(file, "x", H5P_DEFAULT);
    const hid_t space = H5Dget_space(ds);
    hsize_t offset[1] = {0}, size = 0;
    haddr_t address = 0;
    unsigned mask = 0;
    ASSERT_GE(H5Dget_chunk_info(ds, space, 1, offset, &mask, &address, &size), 0);
    H5Sclose(space);
    H5Dclose(ds);
    H5Fclose(file);
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(address));
    const std::string garbage(size, '\xff');
    f.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  expect_refused(damaged, damaged + ": dataset 'x': read of rows [0, 8) failed");

  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "not hdf5";
  expect_refused(text, text + ": not an HDF5 file");
  expect_refused((dir / "missing.h5").string(), "missing.h5: no such file");
  fs::remove_all(dir);
}
