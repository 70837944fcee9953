// Counts of a grasp set by grasp type (side, overhead) and simulator outcome (held, collision,
// no_contact, slipped, pushed), and the small table `datagen grasps` prints at its end:
//
//   type       grasps     held  collision  no_contact  slipped
//   side         1000     6.1%      40.2%        5.1%    48.6%
//   overhead     1000    18.2%      ...
//   all          2000    12.2%      ...
//
// Sets without an `outcome` column (older or hand-made files) still count held vs failed: their
// failures go to `failed_unknown` and the table gets a "failed (?)" column.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/io/grasp_dataset.h"
#include "data/sim/grasp_simulator.h"

namespace voxgrasp {

struct GraspSetSummary {
  static constexpr int kTypes = 2;             // 0 side, 1 overhead
  static constexpr int kOutcomes = 5;          // GraspOutcome 0..4
  std::int64_t count[kTypes][kOutcomes] = {};  // rows by type × outcome
  std::int64_t failed_unknown[kTypes] = {};    // label-0 rows of a set without outcomes
  std::int64_t scenes = 0;                     // distinct `scene` values (views with rows)

  // type: 0 side, 1 overhead, -1 both.
  std::int64_t rows(int type = -1) const;
  std::int64_t outcome(GraspOutcome o, int type = -1) const;
  std::int64_t held(int type = -1) const { return outcome(GraspOutcome::kHeld, type); }
  // The table above: one line per type and "all", percentages of the line's rows; each line
  // starts with `indent` and ends with '\n'.
  std::string table(const std::string& indent = "  ") const;
  GraspSetSummary& operator+=(const GraspSetSummary& other);  // counts and scenes added
};

// Counts every row of `set` (label, type, outcome and scene are used; voxels may be empty, as from
// read_grasp_labels). Throws when the columns' lengths differ from set.rows.
GraspSetSummary summarize_grasp_set(const GraspSet& set);
// One summary per object index 0..num_objects-1 (the `object` column; an object without rows
// has an empty summary). Throws on an object index outside [0, num_objects).
std::vector<GraspSetSummary> summarize_grasp_set_by_object(const GraspSet& set, std::int32_t num_objects);

// What `voxgrasp datagen summary FILE` prints: the file's rows, objects, scenes and grasp vector
// version, the table above for the whole file, then one table per object source when the file
// records two or more; with `per_object`, a line per object (index, source, side and overhead
// grasps and the share held, the mesh's file name):
//
//   object  source        side   held  overhead   held  name
//     1804  ycb            415   1.7%       385   1.8%  014_lemon.ply
//
// With height_bin > 0 (metres; `--heights BIN`) grasp_height_table below follows, one table per
// object source when the file records two or more ("source ycb:" before each). The file is read
// once. A file some of whose grasps were planned (datagen proposals) says so under its first
// line. Throws naming the file when it cannot be read as a grasp file.
std::string grasp_file_summary(const std::string& path, bool per_object, double height_bin = 0.0);

// Rows and the share of each outcome per grasp type and bin of the perceived box's height (the
// `size` column's z, bins of `bin` metres, counted only when a row has one), e.g.
//
//   type      height cm    grasps     held  collision  no_contact  slipped   pushed
//   side          2-4       46361     2.6%      20.1%       27.9%    39.0%    10.4%
//
// Throws when the set has no size column for its rows or bin <= 0.
std::string grasp_height_table(const GraspSet& set, double bin);

}  // namespace voxgrasp
