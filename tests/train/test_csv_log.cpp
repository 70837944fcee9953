// CSV log: header once, rows flushed, append on reopen, partial lines dropped, resume truncation.
#include "train/csv_log.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "core/error.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_test_csv_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p.string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

TEST(CsvLog, WritesHeaderOnceAndFlushesEachRow) {
  const std::string path = temp_path("metrics.csv");
  {
    CsvLog log(path, {"epoch", "train_loss", "phase"});
    EXPECT_EQ(slurp(path), "epoch,train_loss,phase\n");
    log.row().set("epoch", 1).set("train_loss", 0.5).set("phase", "train").write();
    // Flushed: visible before the log is closed.
    EXPECT_EQ(slurp(path), "epoch,train_loss,phase\n1,0.5,train\n");
    log.row().set("epoch", 2).write();  // unset columns are empty
    EXPECT_EQ(log.rows_written(), 2);
  }
  EXPECT_EQ(slurp(path), "epoch,train_loss,phase\n1,0.5,train\n2,,\n");
}

TEST(CsvLog, ReopenAppendsWithoutDuplicatingTheHeader) {
  const std::string path = temp_path("resume.csv");
  {
    CsvLog log(path, {"epoch", "loss"});
    log.write({std::int64_t{1}, 0.25});
  }
  {
    CsvLog log(path, {"epoch", "loss"});
    log.write({std::int64_t{2}, 0.125});
  }
  EXPECT_EQ(slurp(path), "epoch,loss\n1,0.25\n2,0.125\n");
  // A different header is an error naming both.
  try {
    CsvLog other(path, {"epoch", "val_loss"});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("epoch,loss"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("epoch,val_loss"), std::string::npos) << e.what();
  }
}

TEST(CsvLog, DropsAPartialLastLineAndOldRowsOnResume) {
  const std::string path = temp_path("partial.csv");
  {
    std::ofstream out(path, std::ios::binary);
    out << "epoch,loss\n1,0.5\n2,0.4\n3,0.3\n4,0.2";  // interrupted in the middle of row 4
  }
  CsvLog log(path, {"epoch", "loss"});
  EXPECT_EQ(slurp(path), "epoch,loss\n1,0.5\n2,0.4\n3,0.3\n");
  log.drop_rows_after("epoch", 2);  // the checkpoint was at epoch 2
  EXPECT_EQ(slurp(path), "epoch,loss\n1,0.5\n2,0.4\n");
  log.row().set("epoch", 3).set("loss", 0.35).write();
  EXPECT_EQ(slurp(path), "epoch,loss\n1,0.5\n2,0.4\n3,0.35\n");
  EXPECT_THROW(log.drop_rows_after("nope", 1), Error);
}

TEST(CsvLog, RoundTripsQuotingAndFullPrecision) {
  const std::string path = temp_path("quoted.csv");
  const double third = 1.0 / 3.0;
  {
    CsvLog log(path, {"name", "value"});
    log.row().set("name", "a, \"b\"").set("value", third).write();
    log.row().set("name", "nan").set("value", std::nan("")).write();
  }
  const CsvTable t = read_csv(path);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.rows[0][0], "a, \"b\"");
  EXPECT_EQ(t.numbers("value")[0], third);  // max_digits10 round-trips exactly
  EXPECT_TRUE(std::isnan(t.numbers("value")[1]));
  EXPECT_TRUE(t.has("name"));
  EXPECT_FALSE(t.has("epoch"));
  EXPECT_THROW(t.numbers("epoch"), Error);
  EXPECT_EQ(split_csv_line("x,\"y,z\",,\"q\"\"\""), (std::vector<std::string>{"x", "y,z", "", "q\""}));
}

TEST(CsvLog, RejectsBadUse) {
  const std::string path = temp_path("bad.csv");
  EXPECT_THROW(CsvLog(path, {}), Error);
  EXPECT_THROW(CsvLog(path, {"a", "a"}), Error);
  CsvLog log(path, {"a", "b"});
  EXPECT_THROW(log.row().set("c", 1.0), Error);
  EXPECT_THROW(log.write({1.0}), Error);
  EXPECT_THROW(log.row().set("a", "two\nlines").write(), Error);
}

}  // namespace
}  // namespace voxgrasp
