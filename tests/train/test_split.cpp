// Splits by object: no object in two parts, deterministic per seed, recorded and read back.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "core/error.h"
#include "train/dataset_split.h"

namespace voxgrasp {
namespace {

std::vector<std::int32_t> objects_of_rows(int objects, int per) {
  std::vector<std::int32_t> v;
  for (int r = 0; r < per; ++r)
    for (int o = 0; o < objects; ++o) v.push_back(o * 3 + 1);  // non-contiguous ids, interleaved rows
  return v;
}

TEST(Split, NoObjectInTwoPartsAndEveryRowOnce) {
  const auto obj = objects_of_rows(20, 5);
  SplitOptions opt;
  opt.test_fraction = 0.2;
  opt.val_fraction = 0.1;
  opt.seed = 3;
  DatasetSplit s = split_by_object(obj, opt);
  EXPECT_EQ(s.test_objects.size(), 4u);
  EXPECT_EQ(s.val_objects.size(), 2u);
  EXPECT_EQ(s.train_objects.size(), 14u);
  std::set<std::int64_t> rows;
  for (SplitPart p : {SplitPart::kTrain, SplitPart::kVal, SplitPart::kTest}) {
    for (auto r : s.rows(obj, p)) {
      EXPECT_TRUE(rows.insert(r).second) << "row " << r << " in two parts";
      const auto objs = s.objects(p);
      EXPECT_TRUE(std::binary_search(objs.begin(), objs.end(), obj[static_cast<size_t>(r)]));
    }
  }
  EXPECT_EQ(rows.size(), obj.size());
  std::set<std::int32_t> train(s.train_objects.begin(), s.train_objects.end());
  for (auto o : s.test_objects) EXPECT_FALSE(train.count(o)) << "object " << o << " in train and test";
}

TEST(Split, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const auto obj = objects_of_rows(30, 2);
  SplitOptions a;
  a.seed = 1;
  SplitOptions b = a;
  b.seed = 2;
  EXPECT_EQ(split_by_object(obj, a).test_objects, split_by_object(obj, a).test_objects);
  EXPECT_NE(split_by_object(obj, a).test_objects, split_by_object(obj, b).test_objects);
}

TEST(Split, YamlRoundTrip) {
  const auto obj = objects_of_rows(10, 3);
  DatasetSplit s = split_by_object(obj, SplitOptions{});
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vg_split_" + std::to_string(::getpid()) + ".yaml")).string();
  write_split_yaml(path, s);
  DatasetSplit r = read_split_yaml(path);
  EXPECT_EQ(r.train_objects, s.train_objects);
  EXPECT_EQ(r.val_objects, s.val_objects);
  EXPECT_EQ(r.test_objects, s.test_objects);
  EXPECT_EQ(r.rows(obj, SplitPart::kTest), s.rows(obj, SplitPart::kTest));
  std::filesystem::remove(path);
}

TEST(Split, Errors) {
  EXPECT_THROW(split_by_object({0, 0, 1}, SplitOptions{}), Error);  // 2 objects: 1 test + 1 val + 0 train
  SplitOptions bad;
  bad.test_fraction = 0.7;
  bad.val_fraction = 0.4;
  EXPECT_THROW(split_by_object({0, 1, 2, 3}, bad), Error);
  try {
    read_split_yaml("/nonexistent/split.yaml");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
  }
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vg_split_bad_" + std::to_string(::getpid()) + ".yaml")).string();
  std::ofstream(path) << "train_objects: [1, 2]\nval_objects: []\ntest_objects: [2]\n";
  try {
    read_split_yaml(path);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("object 2 is listed in two parts"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Split, EachSourceIsSplitOnItsOwn) {
  // 20 objects: 0-15 primitives, 16-19 scans; two rows each.
  std::vector<std::int32_t> rows;
  std::vector<std::string> source;
  for (int o = 0; o < 20; ++o) {
    rows.push_back(o);
    rows.push_back(o);
    source.push_back(o < 16 ? "primitives" : "scans");
  }
  SplitOptions opt;
  opt.test_fraction = 0.25;
  opt.val_fraction = 0.25;
  const DatasetSplit s = split_by_object(rows, opt, source);
  for (SplitPart part : {SplitPart::kTrain, SplitPart::kVal, SplitPart::kTest}) {
    int prims = 0, scans = 0;
    for (std::int32_t o : s.objects(part)) (o < 16 ? prims : scans) += 1;
    EXPECT_GE(prims, 1) << split_part_name(part);
    EXPECT_GE(scans, 1) << split_part_name(part) << ": every source has objects in every part";
  }
  ASSERT_EQ(s.by_source.size(), 2u);
  EXPECT_EQ(s.by_source[0].source, "primitives");
  EXPECT_EQ(s.by_source[0].train + s.by_source[0].val + s.by_source[0].test, 16);
  EXPECT_EQ(s.by_source[1].test, 1);  // 25% of 4
  // One source (or none) is the split of before, object for object.
  const DatasetSplit one = split_by_object(rows, opt, std::vector<std::string>(20, "primitives"));
  const DatasetSplit none = split_by_object(rows, opt);
  EXPECT_EQ(one.train_objects, none.train_objects);
  EXPECT_EQ(one.test_objects, none.test_objects);
  EXPECT_TRUE(one.by_source.empty());
  // A source too small for its parts is named.
  std::vector<std::string> tiny(source);
  tiny[19] = "bowl";
  try {
    split_by_object(rows, opt, tiny);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("of source 'bowl'"), std::string::npos) << e.what();
  }
}

// The same mesh at several scales (one identity, several objects) goes to one part; with every
// identity distinct the split is the per-object one.
TEST(Split, ObjectsOfOneMeshStayTogether) {
  // 12 primitives (0..11) and 3 scans at 3 scales each: objects 12 + 3k + s have identity "scan k".
  std::vector<std::int32_t> rows;
  std::vector<std::string> source, identity;
  for (int o = 0; o < 21; ++o) {
    for (int r = 0; r < 3; ++r) rows.push_back(o);
    source.push_back(o < 12 ? "primitives" : "scans");
    identity.push_back(o < 12 ? "prim " + std::to_string(o) : "scan " + std::to_string((o - 12) / 3));
  }
  SplitOptions opt;
  opt.test_fraction = 0.25;
  opt.val_fraction = 0.25;
  opt.seed = 5;
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    opt.seed = seed;
    const DatasetSplit s = split_by_object(rows, opt, source, identity);
    std::map<std::string, std::set<int>> parts_of;  // identity -> parts holding it
    int part_index = 0;
    for (SplitPart part : {SplitPart::kTrain, SplitPart::kVal, SplitPart::kTest}) {
      for (std::int32_t o : s.objects(part)) parts_of[identity[static_cast<size_t>(o)]].insert(part_index);
      ++part_index;
    }
    for (const auto& [id, parts] : parts_of) EXPECT_EQ(parts.size(), 1u) << id << " in several parts, seed " << seed;
    ASSERT_EQ(s.by_source.size(), 2u);
    EXPECT_EQ(s.by_source[1].train, 3) << "the scans' one training mesh at its 3 scales";
    EXPECT_EQ(s.by_source[1].val, 3);
    EXPECT_EQ(s.by_source[1].test, 3);
  }
  std::vector<std::string> distinct(21);
  for (int o = 0; o < 21; ++o) distinct[static_cast<size_t>(o)] = "object " + std::to_string(o);
  const DatasetSplit grouped = split_by_object(rows, opt, source, distinct), plain = split_by_object(rows, opt, source);
  EXPECT_EQ(grouped.train_objects, plain.train_objects);
  EXPECT_EQ(grouped.val_objects, plain.val_objects);
  EXPECT_EQ(grouped.test_objects, plain.test_objects);
  // Across sources: the scans at scale 1 as "scans", at two more scales as "scans_scaled"; each
  // scaled copy follows its mesh's part.
  std::vector<std::string> two_sources(source);
  for (int o = 12; o < 21; ++o)
    if ((o - 12) % 3 != 0) two_sources[static_cast<size_t>(o)] = "scans_scaled";
  for (std::uint64_t seed = 0; seed < 8; ++seed) {
    opt.seed = seed;
    const DatasetSplit s = split_by_object(rows, opt, two_sources, identity);
    for (int k = 0; k < 3; ++k) {
      const int base = 12 + 3 * k;
      for (SplitPart part : {SplitPart::kTrain, SplitPart::kVal, SplitPart::kTest}) {
        const std::vector<std::int32_t> in = s.objects(part);
        const bool has_base = std::count(in.begin(), in.end(), base) > 0;
        EXPECT_EQ(std::count(in.begin(), in.end(), base + 1) > 0, has_base) << "seed " << seed << " scan " << k;
        EXPECT_EQ(std::count(in.begin(), in.end(), base + 2) > 0, has_base) << "seed " << seed << " scan " << k;
      }
    }
    ASSERT_EQ(s.by_source.size(), 3u);
    EXPECT_EQ(s.by_source[2].source, "scans_scaled");
    EXPECT_EQ(s.by_source[2].train + s.by_source[2].val + s.by_source[2].test, 6);
  }
  // Too few distinct meshes for the parts: named as meshes.
  std::vector<std::string> two(identity);
  for (int o = 12; o < 21; ++o) two[static_cast<size_t>(o)] = o < 15 ? "scan 0" : "scan 1";
  try {
    split_by_object(rows, opt, source, two);
    ADD_FAILURE() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2 distinct meshes (9 objects) of source 'scans'"), std::string::npos)
        << e.what();
  }
}

TEST(Split, SourceRepeatsListRowsOfASourceSeveralTimes) {
  // Rows 0..5 of objects 0, 0, 1, 2, 2, 3; objects 1 and 3 are scans.
  const std::vector<std::int32_t> object_of_row = {0, 0, 1, 2, 2, 3};
  const std::vector<std::string> source = {"primitives", "ycb", "primitives", "ycb"};
  const std::vector<std::int64_t> rows = {0, 2, 3, 5};
  EXPECT_EQ(repeat_rows_by_source(rows, object_of_row, source, {}), rows);
  EXPECT_EQ(repeat_rows_by_source(rows, object_of_row, source, {{"ycb", 3}}),
            (std::vector<std::int64_t>{0, 2, 2, 2, 3, 5, 5, 5}));
  EXPECT_EQ(repeat_rows_by_source(rows, object_of_row, source, {{"ycb", 1}, {"primitives", 2}}),
            (std::vector<std::int64_t>{0, 0, 2, 3, 3, 5}));
  auto error_of = [&](const std::vector<std::string>& src, const std::map<std::string, int>& repeats) {
    try {
      repeat_rows_by_source(rows, object_of_row, src, repeats);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      error_of(source, {{"scans", 2}}).find("names source 'scans', but the data records the sources primitives, ycb"),
      std::string::npos)
      << error_of(source, {{"scans", 2}});
  EXPECT_NE(error_of({}, {{"ycb", 2}}).find("records no object sources"), std::string::npos);
  EXPECT_NE(error_of(source, {{"ycb", 0}}).find("must be >= 1"), std::string::npos);
}

}  // namespace
}  // namespace voxgrasp
