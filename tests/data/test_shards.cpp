// The shards of a datagen job (data/datagen/shards.h): contiguous ranges that cover the items once,
// in order, of sizes that differ by at most one; their file names; the I/N parser.
#include <gtest/gtest.h>

#include "tests/expect_error.h"

#include <cstdint>
#include <string>

#include "data/datagen/shards.h"

namespace voxgrasp {
namespace {

using test::expect_error;

TEST(Shards, ContiguousRangesCoverEveryItemOnce) {
  for (const std::int64_t total : {0, 1, 5, 6, 7, 100, 1001}) {
    for (int count = 1; count <= 9; ++count) {
      std::int64_t next = 0;
      for (int i = 0; i < count; ++i) {
        const ItemRange r = shard_items(total, Shard{i, count});
        EXPECT_EQ(r.first, next) << "shard " << i << "/" << count << " of " << total;
        const std::int64_t size = r.end - r.first;
        EXPECT_TRUE(size == total / count || size == total / count + 1)
            << size << " items in shard " << i << "/" << count << " of " << total;
        next = r.end;
      }
      EXPECT_EQ(next, total) << count << " shards of " << total;
    }
  }
  const ItemRange all = shard_items(42, Shard{});
  EXPECT_EQ(all.first, 0);
  EXPECT_EQ(all.end, 42);
  EXPECT_EQ(shard_items(6, Shard{1, 2}).first, 3);
}

TEST(Shards, FileNamesBesideTheOutput) {
  EXPECT_EQ(shard_path("runs/g.h5", Shard{1, 4}), "runs/g.h5.shard-1-of-4.h5");
  EXPECT_EQ(shard_path("runs/g.h5", Shard{}), "runs/g.h5");
}

TEST(Shards, ParsesIOverN) {
  const Shard s = parse_shard("3/8");
  EXPECT_EQ(s.index, 3);
  EXPECT_EQ(s.count, 8);
  EXPECT_EQ(s.str(), "3/8");
  for (const std::string bad : {"8/8", "", "3", "/8", "3/", "-1/8", "3/0", "a/8", "3/8x", " 3/8", "1/9999999999"})
    expect_error([&] { parse_shard(bad); }, "--shard '" + bad + "': expected I/N with 0 <= I < N");
  EXPECT_EQ(Shard({2, 2}).problem(), "shard 2/2: index must be in [0, 2)");
  EXPECT_EQ(Shard({0, 2}).problem(), "");
  expect_error([] { shard_items(10, Shard{5, 3}); }, "index must be in [0, 3)");
}

}  // namespace
}  // namespace voxgrasp
