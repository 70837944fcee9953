// `voxgrasp datagen merge`: the shards of one datagen job (data/datagen/shards.h) joined into the
// file a single process would have written: the rows of shard 0, then shard 1, ... (the shards'
// items are contiguous ranges in order), every dataset equal to the single-process file's, the
// attributes shard 0's without the shard ones. Works for grasps.h5 and reconstruction.h5 (told
// apart by their `format` attribute).
//
// Refuses, with one error naming the file, shards that do not belong together: a file that is not
// a shard, another kind of file, another shard count, another seed / config / objects / code
// version (every attribute but the shard ones), a shard given twice or missing, a shard whose last
// run did not finish. The merged file is written beside the output as `<out>.part` and renamed
// onto `<out>` at the end, so a failed merge leaves no partial output; the shards are kept.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace voxgrasp {

struct MergeSummary {
  std::string kind;  // "grasps" or "reconstruction"
  std::string out_path;
  int shards = 0;
  std::int64_t rows = 0;  // rows of the merged file
  double seconds = 0.0;
  std::string table;  // grasps: the grasp-set table by type and outcome (GraspSetSummary::table)
  // "datagen merge: 2 shards, 80 grasps rows in 0.1 s -> F" and the table.
  std::string str() const;
};

// The files `<out>.shard-<i>-of-<n>.h5` in out's folder, sorted by name (none: empty).
std::vector<std::string> find_shard_files(const std::string& out_path);

// Joins `shard_paths` (any order) into `out_path` (replaced). Throws "datagen merge: <problem>".
MergeSummary merge_shards(const std::vector<std::string>& shard_paths, const std::string& out_path);

}  // namespace voxgrasp
