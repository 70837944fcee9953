// core/hdf5_format: the layer writes HDF5's checksummed format (version 2 superblock and object
// headers, Fletcher-32 on every chunk, fixed-length strings) and refuses to read anything else;
// a file with any one byte changed reads as before or gives one voxgrasp::Error.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "tests/core/hdf5_test_files.h"
#include "tests/expect_error.h"

namespace fs = std::filesystem;
using namespace voxgrasp;
using test::expect_error;

namespace {

fs::path temp_dir(const std::string& name) { return test::fresh_temp_dir("voxgrasp_test_h5format", name); }
using test::read_bytes;

void write_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream(path, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// What a reader sees of a file: every dataset's values, the strings and the attributes.
struct Contents {
  std::vector<float> x;
  std::vector<std::uint8_t> label;
  std::vector<double> weights;
  std::vector<std::string> names;
  std::string note;
  std::int64_t count = 0;
  bool operator==(const Contents& o) const {
    return x == o.x && label == o.label && weights == o.weights && names == o.names && note == o.note &&
           count == o.count;
  }
};

// Every kind of object the layer writes: extendible datasets appended in two flushes, a fixed
// dataset, a string list, string and integer attributes.
std::string write_sample(const fs::path& dir) {
  const std::string path = (dir / "sample.h5").string();
  h5::File f = h5::File::create(path);
  h5::Dataset x = f.create_dataset("x", h5::DType::kFloat32, {2, 3});
  h5::Dataset label = f.create_dataset("label", h5::DType::kUInt8, {});
  for (int r = 0; r < 4; ++r) {
    std::vector<float> row(6, 0.5f * r);
    x.append(row);
    const std::uint8_t y = static_cast<std::uint8_t>(r % 2);
    label.append(&y, 1);
    if (r == 1) f.flush();
  }
  const std::vector<double> w{1.5, -2.0, 3.25, 4.0};
  h5::Dataset fixed = f.try_create_fixed_dataset("weights", h5::DType::kFloat64, {2, 2});
  EXPECT_TRUE(fixed.valid() && fixed.try_write_all(w.data()));
  f.write_strings("names", {"box", "mug with handle", ""});
  f.set_attribute("note", "written by the format test");
  f.set_attribute("count", std::int64_t{7});
  f.flush();
  return path;
}

Contents read_sample(const std::string& path) {
  h5::File f = h5::File::open(path);
  Contents c;
  c.x = f.dataset("x").read_all<float>();
  c.label = f.dataset("label").read_all<std::uint8_t>();
  c.weights.resize(4);
  h5::Dataset w = f.try_open_dataset("weights");
  VG_CHECK(w.valid() && w.try_read_all(c.weights.data()), path << ": weights unreadable");
  c.names = f.read_strings("names");
  c.note = f.attribute_string("note");
  c.count = f.attribute_int("count");
  return c;
}

// A file in HDF5's default (oldest) format, as other programs and older voxgrasp versions write.
std::string write_old_format(const fs::path& dir) {
  const std::string path = (dir / "old.h5").string();
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  const hsize_t n = 3;
  const hid_t space = H5Screate_simple(1, &n, nullptr);
  H5Dclose(H5Dcreate2(file, "x", H5T_NATIVE_FLOAT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT));
  H5Sclose(space);
  H5Fclose(file);
  return path;
}

// A file in the checksummed format (the bounds the layer uses) made with the C API, for the
// objects the layer itself never writes. `add` puts them in.
template <typename F>
std::string write_checksummed_with(const fs::path& dir, const std::string& name, F&& add) {
  const std::string path = (dir / name).string();
  const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
  H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  H5Pclose(fapl);
  H5Fset_libver_bounds(file, H5F_LIBVER_V110, H5F_LIBVER_V110);
  add(file);
  H5Fclose(file);
  return path;
}

// True when dataset `name` of `path` is filtered with Fletcher-32.
bool has_fletcher32(const std::string& path, const std::string& name) {
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t ds = H5Dopen2(file, name.c_str(), H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(ds);
  bool found = false;
  for (int i = 0; i < H5Pget_nfilters(dcpl); ++i) {
    unsigned flags = 0;
    size_t nvalues = 0;
    char filter_name[64];
    if (H5Pget_filter2(dcpl, static_cast<unsigned>(i), &flags, &nvalues, nullptr, sizeof(filter_name), filter_name,
                       nullptr) == H5Z_FILTER_FLETCHER32)
      found = true;
  }
  H5Pclose(dcpl);
  H5Dclose(ds);
  H5Fclose(file);
  return found;
}

}  // namespace

TEST(Hdf5Format, WritesChecksummedMetadataChunksAndFixedLengthStrings) {
  const fs::path dir = temp_dir("writes");
  const std::string path = write_sample(dir);
  const std::vector<char> bytes = read_bytes(path);
  ASSERT_GT(bytes.size(), 48u);
  EXPECT_EQ(bytes[8], 2) << "superblock version";
  for (const char* name : {"x", "label", "weights", "names"}) EXPECT_TRUE(has_fletcher32(path, name)) << name;
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t names = H5Dopen2(file, "names", H5P_DEFAULT);
  const hid_t type = H5Dget_type(names);
  EXPECT_EQ(H5Tis_variable_str(type), 0);
  EXPECT_EQ(H5Tget_cset(type), H5T_CSET_UTF8);
  const hid_t attr = H5Aopen(file, "note", H5P_DEFAULT);
  const hid_t attr_type = H5Aget_type(attr);
  EXPECT_EQ(H5Tis_variable_str(attr_type), 0);
  for (hid_t t : {type, attr_type}) H5Tclose(t);
  H5Aclose(attr);
  H5Dclose(names);
  H5Fclose(file);
  const Contents c = read_sample(path);
  EXPECT_EQ(c.names, (std::vector<std::string>{"box", "mug with handle", ""}));
  EXPECT_EQ(c.note, "written by the format test");
  EXPECT_EQ(c.weights, (std::vector<double>{1.5, -2.0, 3.25, 4.0}));
  fs::remove_all(dir);
}

TEST(Hdf5Format, ReopenedForAppendsTheFileStaysChecksummed) {
  const fs::path dir = temp_dir("reopen");
  const std::string path = write_sample(dir);
  {
    h5::File f = h5::File::open(path, h5::File::Mode::kReadWrite);
    h5::Dataset extra = f.create_dataset("extra", h5::DType::kInt32, {});
    const std::int32_t v = 5;
    extra.append(&v, 1);
    f.flush();
  }
  EXPECT_TRUE(has_fletcher32(path, "extra"));
  h5::File f = h5::File::open(path);  // every header still version 2, or this throws
  EXPECT_EQ(f.dataset("extra").read_all<std::int32_t>(), std::vector<std::int32_t>{5});
  fs::remove_all(dir);
}

TEST(Hdf5Format, FilesWithoutChecksumsAreRefusedBeforeHdf5ReadsThem) {
  const fs::path dir = temp_dir("old");
  const std::string path = write_old_format(dir);
  expect_error([&] { h5::File::open(path); },
               path + ": written without metadata checksums (HDF5 superblock version 0)");
  expect_error([&] { h5::File::open(path, h5::File::Mode::kReadWrite); },
               "convert it with `voxgrasp upgrade-h5 " + path + "`");
  EXPECT_FALSE(h5::File::try_open(path).valid());
  fs::remove_all(dir);
}

TEST(Hdf5Format, VariableLengthStringsAreRefused) {
  const fs::path dir = temp_dir("vlen");
  const std::string path = write_checksummed_with(dir, "vlen.h5", [](hid_t file) {
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, H5T_VARIABLE);
    const hsize_t n = 1;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t ds = H5Dcreate2(file, "names", str, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char* value = "box";
    H5Dwrite(ds, str, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
    H5Dclose(ds);
    H5Sclose(space);
    H5Tclose(str);
  });
  h5::File f = h5::File::open(path);
  expect_error([&] { f.read_strings("names"); }, path + ": dataset 'names' holds variable-length strings");
  fs::remove_all(dir);
}

TEST(Hdf5Format, ExternalLinksAreRefused) {
  const fs::path dir = temp_dir("external");
  const std::string path = write_checksummed_with(dir, "external.h5", [](hid_t file) {
    H5Lcreate_external("other.h5", "/x", file, "x", H5P_DEFAULT, H5P_DEFAULT);
  });
  expect_error([&] { h5::File::open(path); }, path + ": an external or user-defined link 'x'");
  fs::remove_all(dir);
}

// Every single byte of a small file changed in turn (each bit pattern XOR 0x5a): the file reads
// exactly as before (the byte was unused) or the first reader to meet it throws voxgrasp::Error.
// Nothing else: no crash, no other exception, no silently different value.
TEST(Hdf5Format, AnyChangedByteReadsAsBeforeOrGivesOneError) {
  const fs::path dir = temp_dir("flip");
  const std::string path = write_sample(dir);
  const Contents original = read_sample(path);
  const std::vector<char> bytes = read_bytes(path);
  const std::string damaged = (dir / "damaged.h5").string();
  int unchanged = 0, refused = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<char> copy = bytes;
    copy[i] = static_cast<char>(copy[i] ^ 0x5a);
    write_bytes(damaged, copy);
    try {
      const Contents c = read_sample(damaged);
      ASSERT_TRUE(c == original) << "byte " << i << " changed what the file reads as, without an error";
      ++unchanged;
    } catch (const Error&) {
      ++refused;
    }
  }
  std::cout << bytes.size() << " bytes changed one at a time: " << refused << " refused with an error, " << unchanged
            << " read as before\n";
  EXPECT_GT(refused, 0);
  fs::remove_all(dir);
}

// Past 8 links or attributes HDF5 moves them to dense storage (a fractal heap and B-trees); a
// damaged one crashed HDF5 1.10.8 while it cleaned up after the checksum failure (fuzz_grasps).
// The layer keeps every link and attribute in the object's header and refuses dense storage.
TEST(Hdf5Format, ManyLinksAndAttributesStayInTheHeaderAndDenseStorageIsRefused) {
  const fs::path dir = temp_dir("dense");
  const std::string path = (dir / "many.h5").string();
  {
    h5::File f = h5::File::create(path);
    for (int i = 0; i < 40; ++i) {
      h5::Dataset d = f.create_dataset("d" + std::to_string(i), h5::DType::kInt32, {});
      for (int a = 0; a < 12; ++a)
        ASSERT_EQ(d.try_set_attribute("a" + std::to_string(a), a), h5::AttributeWrite::kDone);
      f.set_attribute("attribute_" + std::to_string(i), std::int64_t{i});
    }
    f.flush();
  }
  const std::vector<char> bytes = read_bytes(path);
  const std::string text(bytes.begin(), bytes.end());
  for (const char* signature : {"FRHP", "BTHD"}) EXPECT_EQ(text.find(signature), std::string::npos) << signature;
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.dataset_names().size(), 40u);
  EXPECT_EQ(f.attribute_int("attribute_39"), 39);
  int a11 = 0;
  EXPECT_TRUE(f.dataset("d39").try_get_attribute("a11", &a11));
  EXPECT_EQ(a11, 11);

  const std::string dense_links = write_checksummed_with(dir, "dense_links.h5", [](hid_t file) {
    const hid_t space = H5Screate(H5S_SCALAR);
    for (int i = 0; i < 20; ++i)
      H5Dclose(H5Dcreate2(file, ("d" + std::to_string(i)).c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT,
                          H5P_DEFAULT));
    H5Sclose(space);
  });
  expect_error([&] { h5::File::open(dense_links); },
               dense_links + ": root group: a group with links outside its header");
  const std::string dense_attributes = write_checksummed_with(dir, "dense_attributes.h5", [](hid_t file) {
    const hid_t space = H5Screate(H5S_SCALAR);
    const hid_t ds = H5Dcreate2(file, "x", H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    for (int i = 0; i < 20; ++i) {
      const hid_t attr =
          H5Acreate2(ds, ("a" + std::to_string(i)).c_str(), H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(attr, H5T_NATIVE_INT, &i);
      H5Aclose(attr);
    }
    H5Dclose(ds);
    H5Sclose(space);
  });
  expect_error([&] { h5::File::open(dense_attributes); }, dense_attributes + ": 'x': attributes in dense storage");
  fs::remove_all(dir);
}

TEST(Hdf5Format, AStringAttributeTooLargeForAHeaderIsOneClearError) {
  const fs::path dir = temp_dir("long_attribute");
  const std::string path = (dir / "long.h5").string();
  h5::File f = h5::File::create(path);
  expect_error([&] { f.set_attribute("config", std::string(70000, 'x')); },
               "cannot create attribute 'config' (a string attribute of 70000 bytes, over the 60000");
  f.set_attribute("config", std::string(50000, 'y'));  // fits
  f.close();
  EXPECT_EQ(h5::File::open(path).attribute_string("config").size(), 50000u);
  fs::remove_all(dir);
}
