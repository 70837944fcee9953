// CLI tests of `voxgrasp upgrade-h5`: a run folder with a checkpoint of the older HDF5 format is
// upgraded in place (the old file kept as NAME.h5.old) and then reads as a checkpoint; a second
// run finds everything current; bad paths give one error line each and a non-zero exit after the
// other files were done.
#include <gtest/gtest.h>

#include <hdf5.h>

#include "tests/core/hdf5_test_files.h"
#include "tests/tools/cli_runner.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "nn/checkpoint.h"

namespace fs = std::filesystem;

namespace {

using voxgrasp::test::CliResult;
using voxgrasp::test::run_voxgrasp;

class UpgradeH5Cli : public voxgrasp::test::TempFolderTest {
 protected:
  UpgradeH5Cli() : TempFolderTest("voxgrasp_test_cli_upgrade_h5") {}
};

const std::vector<float> kWeights{1, -2, 3.5f, 0.25f, -0.0f, 6};

// A checkpoint as earlier voxgrasp versions wrote it: HDF5's default (oldest) format, attributes
// kind, config_yaml (fixed ASCII) and format_version (int32), one tensor [2, 3] with its role.
void write_old_checkpoint(const std::string& path) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  voxgrasp::test::write_fixed_ascii_attribute(file, "kind", "gmm");
  voxgrasp::test::write_fixed_ascii_attribute(file, "config_yaml", "components: 2\n");
  const int version = 1;
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(file, "format_version", H5T_STD_I32LE, space, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attr, H5T_NATIVE_INT, &version);
  H5Aclose(attr);
  H5Sclose(space);
  const hsize_t dims[2] = {2, 3};
  const hid_t tspace = H5Screate_simple(2, dims, nullptr);
  const hid_t ds = H5Dcreate2(file, "means", H5T_IEEE_F32LE, tspace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(ds, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, kWeights.data());
  voxgrasp::test::write_fixed_ascii_attribute(ds, "role", "parameter");
  H5Dclose(ds);
  H5Sclose(tspace);
  H5Fclose(file);
}

std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool has(const CliResult& r, const std::string& needle) { return r.output.find(needle) != std::string::npos; }

}  // namespace

TEST_F(UpgradeH5Cli, UpgradesARunFolderInPlaceAndThenFindsItCurrent) {
  fs::create_directories(dir_ / "run" / "models");
  const std::string old_file = path("run/models/gmm.h5");
  write_old_checkpoint(old_file);
  const std::string original = bytes_of(old_file);
  EXPECT_THROW(voxgrasp::read_checkpoint_info(old_file), voxgrasp::Error);
  const std::string current = path("run/current.h5");
  voxgrasp::h5::File::create(current).set_attribute("note", "new");
  std::ofstream(path("run/notes.txt")) << "not an h5 file";

  CliResult r = run_voxgrasp("upgrade-h5 " + path("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, old_file + ": upgraded (1 datasets, 4 attributes); the old file is " + old_file + ".old"))
      << r.output;
  EXPECT_TRUE(has(r, current + ": already current")) << r.output;
  EXPECT_TRUE(has(r, "upgrade-h5: 1 upgraded, 1 already current, 0 skipped, 0 failed")) << r.output;
  EXPECT_EQ(bytes_of(old_file + ".old"), original) << "the backup is the old file itself";
  EXPECT_FALSE(fs::exists(old_file + ".upgrade"));

  const voxgrasp::CheckpointInfo info = voxgrasp::read_checkpoint_info(old_file);
  EXPECT_EQ(info.kind, "gmm");
  EXPECT_EQ(info.config_yaml, "components: 2\n");
  EXPECT_EQ(info.format_version, 1);
  EXPECT_EQ(info.names, std::vector<std::string>{"means"});
  EXPECT_EQ(info.roles, std::vector<std::string>{"parameter"});
  voxgrasp::h5::File f = voxgrasp::h5::File::open(old_file);
  std::vector<float> w(6);
  ASSERT_TRUE(f.try_open_dataset("means").try_read_all(w.data()));
  EXPECT_EQ(w, kWeights);
  f.close();

  r = run_voxgrasp("upgrade-h5 " + path("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, old_file + ": already current")) << r.output;
  EXPECT_TRUE(has(r, "upgrade-h5: 0 upgraded, 2 already current, 0 skipped, 0 failed")) << r.output;
  r = run_voxgrasp("upgrade-h5 --quiet " + path("run"));  // nothing to do: nothing printed
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "");
}

TEST_F(UpgradeH5Cli, NoBackupReplacesTheOldFileAndAFileNamedTwiceIsDoneOnce) {
  const std::string file = path("gmm.h5");
  write_old_checkpoint(file);
  const CliResult r = run_voxgrasp("upgrade-h5 --no-backup " + file + " " + dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, file + ": upgraded (1 datasets, 4 attributes)\n")) << r.output;
  EXPECT_TRUE(has(r, "upgrade-h5: 1 upgraded, 0 already current, 0 skipped, 0 failed")) << r.output;
  EXPECT_FALSE(fs::exists(file + ".old"));
  EXPECT_EQ(voxgrasp::read_checkpoint_info(file).kind, "gmm");
}

TEST_F(UpgradeH5Cli, BadPathsGiveOneErrorLineEachAfterTheOtherFiles) {
  const std::string good = path("b_good.h5");
  write_old_checkpoint(good);
  const std::string text = path("a_text.h5");
  std::ofstream(text) << "not hdf5";
  const std::string taken = path("c_taken.h5");
  write_old_checkpoint(taken);
  std::ofstream(taken + ".old") << "an earlier backup";
  const std::string taken_bytes = bytes_of(taken);

  const CliResult r = run_voxgrasp("upgrade-h5 " + path("missing") + " " + dir_.string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "error: " + path("missing") + ": no such file or folder\n")) << r.output;
  EXPECT_TRUE(has(r, "error: " + text + ": not an HDF5 file\n")) << r.output;
  EXPECT_TRUE(has(r, "error: " + taken + ": the backup name " + taken + ".old is taken")) << r.output;
  EXPECT_TRUE(has(r, good + ": upgraded")) << r.output;
  EXPECT_TRUE(has(r, "upgrade-h5: 1 upgraded, 0 already current, 0 skipped, 3 failed")) << r.output;
  EXPECT_TRUE(has(r, "voxgrasp: error: upgrade-h5: 3 file(s) or path(s) failed")) << r.output;
  EXPECT_EQ(bytes_of(taken), taken_bytes) << "left as it was";
  EXPECT_EQ(bytes_of(taken + ".old"), "an earlier backup");
  EXPECT_EQ(voxgrasp::read_checkpoint_info(good).kind, "gmm");
  EXPECT_NE(run_voxgrasp("upgrade-h5").exit_code, 0);  // a path is required
}
