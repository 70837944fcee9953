// core/hdf5_io: extendible chunked datasets appended row by row, attributes, strings, and clear
// errors for missing, non-HDF5, truncated files and missing datasets; HDF5's error printing left
// as the caller had it.
#include <gtest/gtest.h>

#include "tests/expect_error.h"

#include <hdf5.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <string>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "tests/core/hdf5_test_files.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("voxgrasp_test_hdf5_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

using test::expect_error;

// A small file with a [N, 2, 3] float dataset of 5 rows and a [N] uint8 label.
std::string write_sample(const fs::path& dir) {
  const std::string path = (dir / "sample.h5").string();
  h5::File f = h5::File::create(path);
  h5::Dataset x = f.create_dataset("x", h5::DType::kFloat32, {2, 3});
  h5::Dataset label = f.create_dataset("label", h5::DType::kUInt8, {});
  for (int r = 0; r < 5; ++r) {
    std::vector<float> row(6);
    std::iota(row.begin(), row.end(), 10.0f * r);
    x.append(row);
    const std::uint8_t y = static_cast<std::uint8_t>(r % 2);
    label.append(&y, 1);
    f.flush();
  }
  return path;
}

}  // namespace

TEST(Hdf5Io, AppendRowsAndReadRanges) {
  const fs::path dir = temp_dir("append");
  const std::string path = write_sample(dir);
  h5::File f = h5::File::open(path);
  h5::Dataset x = f.dataset("x");
  EXPECT_EQ(x.rows(), 5);
  EXPECT_EQ(x.dtype(), h5::DType::kFloat32);
  EXPECT_EQ(x.row_shape(), (std::vector<std::int64_t>{2, 3}));
  const std::vector<float> rows = x.read<float>(2, 2);
  ASSERT_EQ(rows.size(), 12u);
  EXPECT_EQ(rows[0], 20.0f);
  EXPECT_EQ(rows[5], 25.0f);
  EXPECT_EQ(rows[6], 30.0f);
  EXPECT_EQ(rows[11], 35.0f);
  const auto labels = f.dataset("label").read_all<std::uint8_t>();
  EXPECT_EQ(labels, (std::vector<std::uint8_t>{0, 1, 0, 1, 0}));
  // Reading converts between numeric types.
  const auto labels_int = f.dataset("label").read_all<std::int32_t>();
  EXPECT_EQ(labels_int[3], 1);
  auto names = f.dataset_names();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"label", "x"}));
  fs::remove_all(dir);
}

// reserve() sets space aside past HDF5's end; the next flush gives it back, and the file stays
// readable with what was appended in between. The bound covers the rows and one chunk.
TEST(Hdf5Io, ReserveIsTrimmedByTheNextFlush) {
  const fs::path dir = temp_dir("reserve");
  const std::string path = write_sample(dir);
  {
    h5::File f = h5::File::open(path, h5::File::Mode::kReadWrite);
    h5::Dataset x = f.dataset("x");
    // Rows of 6 floats (24 bytes), default chunks of 256 KiB / 24 bytes = 10922 rows, read back
    // from the opened file.
    EXPECT_EQ(x.append_bytes_bound(3), (3 + 262144 / 24) * 24);
    const auto before = fs::file_size(path);
    f.reserve(4 << 20);
    EXPECT_GE(fs::file_size(path), before + (4 << 20));
    std::vector<float> row(6, 7.0f);
    x.append(row);
    f.flush();
    EXPECT_LT(fs::file_size(path), before + (1 << 20));
  }
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.dataset("x").rows(), 6);
  EXPECT_EQ(f.dataset("x").read<float>(5, 1)[0], 7.0f);
  fs::remove_all(dir);
}

// The reservation suffices: with exactly the room the bound asks for (a file size limit at the
// file's end + Σ append_bytes_bound + kReserveSlack), appending incompressible rows to a
// compressed, chunked dataset and flushing succeeds; with 1 byte less the reservation fails before
// anything is written and the file keeps its rows. Each case runs in a child process (the limit
// is per process; SIGXFSZ ignored so that writes fail with EFBIG).
TEST(Hdf5Io, TheReservationBoundIsEnough) {
  const fs::path dir = temp_dir("bound");
  const std::string path = (dir / "grids.h5").string();
  constexpr std::int64_t kRows = 10, kRowBytes = 16 * 16 * 16;
  {
    h5::File f = h5::File::create(path);
    h5::DatasetOptions opts;
    opts.chunk_rows = 4;
    h5::Dataset d = f.create_dataset("grid", h5::DType::kUInt8, {16, 16, 16}, opts);
    std::vector<std::uint8_t> rows(3 * kRowBytes, 7);
    d.append(rows.data(), 3);
    f.flush();
  }
  auto run_child = [&](std::int64_t less) {
    const pid_t pid = fork();
    if (pid == 0) {
      h5::File f = h5::File::open(path, h5::File::Mode::kReadWrite);
      h5::Dataset d = f.dataset("grid");
      const std::int64_t bytes = d.append_bytes_bound(kRows) + h5::kReserveSlack;
      signal(SIGXFSZ, SIG_IGN);
      const auto limit = static_cast<rlim_t>(static_cast<std::int64_t>(fs::file_size(path)) + bytes - less);
      const rlimit r{limit, limit};
      setrlimit(RLIMIT_FSIZE, &r);
      try {
        f.reserve(bytes);
      } catch (const Error&) {
        _exit(2);  // no room: nothing written
      }
      std::vector<std::uint8_t> rows(kRows * kRowBytes);
      std::uint32_t x = 12345;
      for (auto& b : rows) b = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);  // incompressible
      try {
        d.append(rows.data(), kRows);
        f.flush();
      } catch (const Error&) {
        _exit(3);  // the bound was too small
      }
      _exit(0);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run_child(1), 2) << "one byte short: the reservation fails";
  EXPECT_EQ(h5::File::open(path).dataset("grid").rows(), 3) << "and the file keeps its rows";
  EXPECT_EQ(run_child(0), 0) << "the bound's room is enough";
  EXPECT_EQ(h5::File::open(path).dataset("grid").rows(), 3 + kRows);
  fs::remove_all(dir);
}

TEST(Hdf5Io, ReopenAppendAndResize) {
  const fs::path dir = temp_dir("reopen");
  const std::string path = write_sample(dir);
  {
    h5::File f = h5::File::open(path, h5::File::Mode::kReadWrite);
    h5::Dataset label = f.dataset("label");
    const std::vector<std::uint8_t> more{7, 8, 9};
    label.append(more);
    EXPECT_EQ(label.rows(), 8);
    label.resize(6);  // drop the last two rows
    f.flush();
  }
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.dataset("label").read_all<std::uint8_t>(), (std::vector<std::uint8_t>{0, 1, 0, 1, 0, 7}));
  fs::remove_all(dir);
}

// A kill while an append rewrites the last chunk leaves that chunk unreadable (its bytes no longer
// match its recorded size and checksum): intact_rows() stops before it, the rows before it read
// back, and once resized the dataset takes appends again.
TEST(Hdf5Io, IntactRowsStopBeforeADamagedLastChunk) {
  const fs::path dir = temp_dir("intact");
  const std::string path = (dir / "t.h5").string();
  const auto values = [](std::int64_t from, std::int64_t n) {
    std::vector<float> v(static_cast<size_t>(n * 3));
    std::iota(v.begin(), v.end(), static_cast<float>(from * 3));
    return v;
  };
  {
    h5::File f = h5::File::create(path);
    h5::DatasetOptions o;
    o.chunk_rows = 4;
    h5::Dataset d = f.create_dataset("x", h5::DType::kFloat32, {3}, o);
    d.append(values(0, 10));  // chunks [0, 4), [4, 8), [8, 10)
    EXPECT_EQ(d.intact_rows(), 10);
  }
  ASSERT_TRUE(voxgrasp::test::damage_chunk(path, "x", 9));
  {
    h5::File f = h5::File::open(path, h5::File::Mode::kReadWrite);
    h5::Dataset d = f.dataset("x");
    EXPECT_EQ(d.rows(), 10);
    EXPECT_EQ(d.intact_rows(), 8);
    EXPECT_THROW(d.read<float>(8, 2), Error);
    EXPECT_EQ(d.read<float>(0, 8), values(0, 8));
    d.resize(8);
    d.append(values(8, 3));
    f.flush();
  }
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.dataset("x").read_all<float>(), values(0, 11));
  EXPECT_EQ(f.dataset("x").intact_rows(), 11);
  fs::remove_all(dir);
}

// A kill between HDF5's trim of the file's free end and its superblock's new end leaves the file
// shorter than the superblock says: open() refuses it, open_for_resume() grows it back and opens.
TEST(Hdf5Io, OpenForResumeGrowsBackAFileCutShortOfItsRecordedEnd) {
  const fs::path dir = temp_dir("short");
  const std::string path = write_sample(dir);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size - 1);
  expect_error([&] { h5::File::open(path, h5::File::Mode::kReadWrite); }, "truncated");
  bool extended = false;
  {
    h5::File f = h5::File::open_for_resume(path, &extended);
    EXPECT_TRUE(extended);
    EXPECT_EQ(fs::file_size(path), size);
    EXPECT_EQ(f.dataset("label").rows(), 5);
  }
  h5::File::open_for_resume(path, &extended);  // a whole file: opened as it is
  EXPECT_FALSE(extended);
  fs::resize_file(path, 100);  // the superblock is whole, what it points at is gone (zeros)
  expect_error([&] { h5::File::open_for_resume(path); }, "corrupt");
  fs::remove_all(dir);
}

TEST(Hdf5Io, AttributesAndStrings) {
  const fs::path dir = temp_dir("attrs");
  const std::string path = (dir / "a.h5").string();
  {
    h5::File f = h5::File::create(path);
    f.set_attribute("seed", std::int64_t{42});
    f.set_attribute("mu", 0.5);
    f.set_attribute("config", "a: 1\nb: [1, 2]\n");
    f.set_attribute("config", "replaced: true\n");
    f.write_strings("names", {"box.obj", "", "ünïcode/mesh.ply"});
  }
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.attribute_int("seed"), 42);
  EXPECT_DOUBLE_EQ(f.attribute_double("mu"), 0.5);
  EXPECT_DOUBLE_EQ(f.attribute_double("seed"), 42.0);
  EXPECT_EQ(f.attribute_string("config"), "replaced: true\n");
  EXPECT_TRUE(f.has_attribute("mu"));
  EXPECT_FALSE(f.has_attribute("nope"));
  EXPECT_EQ(f.read_strings("names"), (std::vector<std::string>{"box.obj", "", "ünïcode/mesh.ply"}));
  expect_error([&] { f.attribute_string("nope"); }, "has no attribute 'nope'");
  expect_error([&] { f.attribute_int("mu"); }, "is not an integer");
  fs::remove_all(dir);
}

TEST(Hdf5Io, GridsAreCompressed) {
  const fs::path dir = temp_dir("compress");
  const std::string path = (dir / "grids.h5").string();
  {
    h5::File f = h5::File::create(path);
    h5::Dataset g = f.create_dataset("partial", h5::DType::kUInt8, {32, 32, 32});
    std::vector<std::uint8_t> row(32 * 32 * 32, 0);
    for (int r = 0; r < 64; ++r) {
      row[static_cast<size_t>(r) * 100] = 1;
      g.append(row.data(), 1);
    }
    f.flush();
  }
  // 64 rows of 32 KiB = 2 MiB raw; mostly zeros compress to a few KiB.
  EXPECT_LT(fs::file_size(path), 200u * 1024u);
  h5::File f = h5::File::open(path);
  const auto back = f.dataset("partial").read<std::uint8_t>(63, 1);
  EXPECT_EQ(back[6300], 1);
  EXPECT_EQ(std::accumulate(back.begin(), back.end(), 0), 64);
  fs::remove_all(dir);
}

TEST(Hdf5Io, ClearErrors) {
  const fs::path dir = temp_dir("errors");
  const std::string good = write_sample(dir);

  expect_error([&] { h5::File::open((dir / "missing.h5").string()); }, "no such file");

  const std::string text = (dir / "text.h5").string();
  std::ofstream(text) << "this is not an HDF5 file\n";
  expect_error([&] { h5::File::open(text); }, "not an HDF5 file");

  // Truncated: the first half of a valid file.
  const std::string truncated = (dir / "truncated.h5").string();
  fs::copy_file(good, truncated);
  fs::resize_file(truncated, fs::file_size(good) / 2);
  bool threw = false;
  try {
    h5::File f = h5::File::open(truncated);
    // Opening may succeed when the superblock survives; reading the data must then fail.
    f.dataset("x").read_all<float>();
  } catch (const Error& e) {
    threw = true;
    EXPECT_NE(std::string(e.what()).find(truncated), std::string::npos) << e.what();
  }
  EXPECT_TRUE(threw) << "a truncated file was read without an error";

  h5::File f = h5::File::open(good, h5::File::Mode::kReadWrite);
  expect_error([&] { f.dataset("quality"); }, "has no dataset 'quality'");
  expect_error([&] { f.dataset("x").read<float>(4, 2); }, "has 5 rows");
  const std::int32_t wrong = 1;
  expect_error([&] { f.dataset("label").append(&wrong, 1); }, "holds uint8, cannot append int32");
  expect_error([&] { f.dataset("x").append(std::vector<float>(5)); }, "not a whole number of rows");
  expect_error([&] { f.create_dataset("x", h5::DType::kFloat32, {2, 3}); }, "already has a dataset 'x'");
  expect_error([&] { h5::File::create((dir / "no_such_dir" / "a.h5").string()); }, "cannot create");
  fs::remove_all(dir);
}

// The layer silences HDF5's error printing only while it runs: the handler a program installed
// is in place again after each call, failed or not.
TEST(Hdf5Io, RestoresTheCallersErrorPrinting) {
  H5E_auto2_t before = nullptr;
  void* before_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &before, &before_data);
  ASSERT_NE(before, nullptr);
  const fs::path dir = temp_dir("printing");
  const std::string path = write_sample(dir);
  expect_error([&] { h5::File::open((dir / "none.h5").string()); }, "no such file");
  EXPECT_FALSE(h5::File::try_open((dir / "none.h5").string()).valid());
  {
    h5::File f = h5::File::open(path);
    expect_error([&] { f.set_attribute("x", 1.0); }, "cannot create attribute 'x'");
    std::string value;
    EXPECT_FALSE(f.try_get_attribute("x", &value));
  }
  H5E_auto2_t after = nullptr;
  void* after_data = nullptr;
  H5Eget_auto2(H5E_DEFAULT, &after, &after_data);
  EXPECT_EQ(after, before);
  EXPECT_EQ(after_data, before_data);
  fs::remove_all(dir);
}

// Found by fuzz_grasps (tests/fuzz): a corrupt header claimed 553,648,130 strings in a 31 KB file,
// and reading them first allocated 4.4 GB of pointers. A dataset whose shape holds far more bytes
// than the file stores of it is now refused where it is opened, naming it.
TEST(Hdf5Io, ShapesThatTheFileCannotHoldAreRejected) {
  const fs::path dir = temp_dir("claims");
  const std::string path = (dir / "claims.h5").string();
  {  // Chunked datasets extended without writing: their chunks are never stored.
    // In the checksummed format the layer reads (core/hdf5_format.h).
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_V18);
    const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    H5Fset_libver_bounds(file, H5F_LIBVER_V110, H5F_LIBVER_V110);
    const hsize_t grid_dims[2] = {hsize_t{1} << 30, 32}, grid_max[2] = {H5S_UNLIMITED, 32}, grid_chunk[2] = {64, 32};
    const hid_t grid_space = H5Screate_simple(2, grid_dims, grid_max);
    const hid_t grid_dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(grid_dcpl, 2, grid_chunk);
    H5Dclose(H5Dcreate2(file, "grids", H5T_NATIVE_UINT8, grid_space, H5P_DEFAULT, grid_dcpl, H5P_DEFAULT));
    const hsize_t name_dims[1] = {553648130}, name_max[1] = {H5S_UNLIMITED}, name_chunk[1] = {64};
    const hid_t name_space = H5Screate_simple(1, name_dims, name_max);
    const hid_t name_dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(name_dcpl, 1, name_chunk);
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, H5T_VARIABLE);
    H5Dclose(H5Dcreate2(file, "names", str, name_space, H5P_DEFAULT, name_dcpl, H5P_DEFAULT));
    for (hid_t id : {grid_space, name_space}) H5Sclose(id);
    for (hid_t id : {grid_dcpl, name_dcpl}) H5Pclose(id);
    H5Tclose(str);
    H5Fclose(file);
  }
  h5::File f = h5::File::open(path);
  expect_error([&] { f.dataset("grids"); }, "dataset 'grids' has shape [1073741824,32]");
  expect_error([&] { f.dataset("grids"); }, "(truncated or corrupt)");
  expect_error([&] { f.read_strings("names"); }, "dataset 'names' has shape [553648130]");
  EXPECT_FALSE(f.try_open_dataset("grids").valid());
  // What the file does store is read as before.
  const std::string good = write_sample(dir);
  EXPECT_EQ(h5::File::open(good).dataset("x").read_all<float>().size(), 30u);
  fs::remove_all(dir);
}
