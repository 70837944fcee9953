// Shards of a datagen job: the job's items (views) [0, total) split into `count` contiguous
// ranges, shard i = [⌊i·total/count⌋, ⌊(i+1)·total/count⌋). Each item keeps its own random
// stream Rng::stream(seed, item), so the rows of a shard are exactly the rows a single process
// writes for those items, and the shards concatenated in index order are the single-process file
// (datagen merge, shard_merge.h). Shard i of N writes `<out>.shard-i-of-N.h5` beside `<out>`.
#pragma once

#include <cstdint>
#include <string>

namespace voxgrasp {

struct Shard {
  int index = 0;
  int count = 0;  // 0: not sharded, the whole job in one file
  bool sharded() const { return count > 0; }
  // "" or the problem: "shard 3/2: index must be in [0, 2)".
  std::string problem() const;
  std::string str() const;  // "1/4"
};

// "I/N" (0 <= I < N) → Shard; throws "--shard 'x': expected I/N with 0 <= I < N, e.g. 0/4".
Shard parse_shard(const std::string& text);

// Items [first, end) of a job.
struct ItemRange {
  std::int64_t first = 0;
  std::int64_t end = 0;
};
// The items of `shard` among `total` (all of them when it is not sharded).
ItemRange shard_items(std::int64_t total, const Shard& shard);

// "<out>.shard-<index>-of-<count>.h5" (out itself when not sharded).
std::string shard_path(const std::string& out, const Shard& shard);

}  // namespace voxgrasp
