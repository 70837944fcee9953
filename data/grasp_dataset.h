// grasps.h5 (DESIGN.md "Files"): the grasp set the classifier, MDN and GMM learn from. One row per
// simulated grasp:
//   voxels  [N, G, G, G] uint8   partial-view occupancy grid of the object (G = 32)
//   size    [N, 3] float32       estimated object extent along object x, y, z (metres)
//   config  [N, 14] float32      grasp configuration θ in the object frame (DESIGN.md conventions)
//   label   [N] uint8            1 = the lift test succeeded
//   type    [N] int32            0 = side, 1 = overhead
//   quality [N] float32          Ferrari–Canny ε (0 for failures)
//   object  [N] int32            object index (splits are made by object)
//   scene   [N] int64            scene (view) index
// The reader accepts any numeric storage type per dataset (HDF5 converts on read) and the grid
// size G found in the file; it throws naming the file and the first missing or misshaped dataset.
// The writer (used by tests and small tools) appends rows and flushes after each append.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace voxgrasp {

// A whole grasp set in memory (rows in file order).
struct GraspSet {
  int grid = 32;
  std::int64_t rows = 0;
  std::vector<std::uint8_t> voxels;  // [rows * grid³]
  std::vector<float> size;           // [rows * 3]
  std::vector<float> config;         // [rows * 14]
  std::vector<std::uint8_t> label;   // [rows]
  std::vector<std::int32_t> type;    // [rows]
  std::vector<float> quality;        // [rows]
  std::vector<std::int32_t> object;  // [rows]
  std::vector<std::int64_t> scene;   // [rows]

  std::int64_t grid_cells() const { return std::int64_t{grid} * grid * grid; }
};

constexpr int kGraspConfigDim = 14;

// Reads every dataset of grasps.h5. Throws "F: no such file", "F has no dataset 'label'",
// "F: dataset 'config' has row shape [13], expected [14]", ...
GraspSet read_grasp_set(const std::string& path);

// Appends rows to a new grasps.h5 (replacing any file at `path`).
class GraspSetWriter {
 public:
  GraspSetWriter(const std::string& path, int grid = 32);
  ~GraspSetWriter();
  GraspSetWriter(GraspSetWriter&&) noexcept;
  GraspSetWriter& operator=(GraspSetWriter&&) noexcept;
  // Appends all rows of `set` (whose grid must equal the writer's) and flushes.
  void append(const GraspSet& set);
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxgrasp
