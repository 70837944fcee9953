// grasps.h5 (DESIGN.md "Files"): the grasp set the classifier, MDN and GMM learn from. One row per
// simulated grasp:
//   voxels  [N, G, G, G] uint8   partial-view occupancy grid of the object (G = 32)
//   size    [N, 3] float32       estimated object extent along object x, y, z (metres)
//   config  [N, 14] float32      grasp configuration θ in the object frame (DESIGN.md conventions)
//   label   [N] uint8            1 = the lift test succeeded
//   type    [N] int32            0 = side, 1 = overhead
//   quality [N] float32          Ferrari–Canny ε (0 for failures)
//   object  [N] int32            object index into `object_names` (splits are made by object)
//   outcome [N] uint8            GraspOutcome: 0 held, 1 collision, 2 no_contact, 3 slipped, 4 pushed
//                                (optional: older and hand-made files have none)
//   scene   [N] int64            scene (view) item index, the object's first item + its view
//                                (object * views_per_object + view when all have as many); rows
//                                come in non-decreasing scene order (skipped views leave gaps), all
//                                rows of one scene together, so a resumed job continues after the
//                                last one
//   object_names [M] strings     mesh paths or names, in object-index order
//   object_sha256 [M] strings    SHA-256 of each object's mesh file (data/io/object_identity.h;
//                                optional: files before 2026-12-21 and hand-made sets have none)
//   object_scale [M] float64     the scale the job applied to each object's mesh (with object_sha256)
//   object_source [M] strings    the source each object came from ("primitives", a folder's name)
//   object_views [M] int64       views of each object, only when they differ between objects
//                                (objects.sources' views_per_object; data/io/object_views.h)
// Attributes: format ("voxgrasp.grasps/1"), version (code version), seed, views_per_object,
// grasps_per_view, hand (the hand's name), hand_yaml (its YAML path), simulator (the simulator
// settings as YAML), config (the job's YAML), proposals (only when planned grasps replaced some of
// the heuristic's: their settings as YAML, compared on resume), wide_objects (only when the job skipped objects
// wider than the hand: their names, one a line, data/datagen/hand_fit.h); a shard of a sharded job
// (data/datagen/shards.h) also has shard_index, shard_count and shard_complete (1 once the shard's last run finished).
//
// The reader accepts any numeric storage type per dataset (HDF5 converts on read) and the grid
// size G found in the file; it throws naming the file and the first missing or misshaped dataset.
// The writer appends rows and flushes after each append; `scene` is appended last, so the number
// of complete rows is the shortest dataset and open_for_append() drops any partial row.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace voxgrasp {

constexpr int kGraspConfigDim = 14;

// A whole grasp set in memory (rows in file order).
struct GraspSet {
  int grid = 32;
  std::int64_t rows = 0;
  std::vector<std::uint8_t> voxels;   // [rows * grid³]
  std::vector<float> size;            // [rows * 3]
  std::vector<float> config;          // [rows * 14]
  std::vector<std::uint8_t> label;    // [rows]
  std::vector<std::int32_t> type;     // [rows]
  std::vector<float> quality;         // [rows]
  std::vector<std::int32_t> object;   // [rows]
  std::vector<std::uint8_t> outcome;  // [rows] GraspOutcome values, or empty (not recorded)
  std::vector<std::int64_t> scene;    // [rows]
  // How `config`'s angles read (DESIGN.md): 2, relative to each type's canonical palm rotation;
  // 1, files written before the version was recorded.
  int grasp_vector_version = 2;

  std::int64_t grid_cells() const { return std::int64_t{grid} * grid * grid; }
};

// The attributes (and layout) of a grasp file.
struct GraspSetMeta {
  std::vector<std::string> object_names;   // mesh paths or names, object-index order
  std::vector<std::string> object_sha256;  // [M] or empty (not recorded): SHA-256 of each mesh file
  std::vector<double> object_scale;        // [M] with object_sha256: the scale applied to each mesh
  std::vector<std::string> object_source;  // [M] with object_sha256, or empty: each object's source
  std::uint64_t seed = 0;
  std::int64_t views_per_object = 0;
  std::vector<std::int64_t> object_views;  // [M] views of each object, or empty: views_per_object for all
  std::int64_t grasps_per_view = 0;        // rows per written scene; 0: not fixed (hand-made sets)
  std::string hand;                        // HandModel::name()
  std::string hand_yaml;                   // path of the hand YAML
  std::string simulator_yaml;              // the simulator settings (YAML)
  std::string config_yaml;                 // the job's YAML
  std::string proposals_yaml;              // the proposals' settings (YAML), "" = none (datagen_grasps.h)
  std::string version;                     // filled on create from core/version.h; read back on open
  int grasp_vector_version = 2;            // attribute; files without it read back as 1
  // Version 2: the canonical palm rotations as text, "side: [9 numbers], overhead: [9 numbers]"
  // (object_from_palm at zero angles, row-major; data/hand/grasp_config.h writes and reads it).
  std::string canonical_rotations;
  int grid = 32;             // voxels are [N, grid, grid, grid]
  bool with_outcome = true;  // rows carry `outcome` (read back from the file)
  int shard_index = 0;       // shard i of shard_count; shard_count 0: not a shard
  int shard_count = 0;
  bool shard_complete = false;            // read back only: the shard's last run finished its items
  std::vector<std::string> wide_objects;  // read back only: objects skipped as wider than the hand
};

// Reads every dataset of grasps.h5 (`outcome` when present). Throws "F: no such file",
// "F has no dataset 'label'", "F: dataset 'config' has row shape [13], expected [14]",
// "F: outcome[7] is 2 but label[7] is 1", ...
GraspSet read_grasp_set(const std::string& path);
// Rows [start, start + count) of every dataset (`outcome` when present); throws when the range is
// outside the complete rows.
GraspSet read_grasp_set_rows(const std::string& path, std::int64_t start, std::int64_t count);
// Every column but the grids: voxels stays empty (grid is set). For jobs that need the grids only
// to compute encoder features, and read them a batch at a time with GraspGridReader: 288,000
// grids take 9.4 GB in memory.
GraspSet read_grasp_set_without_grids(const std::string& path);
// label, type, object, outcome (when present) and scene only; voxels, size, config and quality
// stay empty: for summaries of large files.
GraspSet read_grasp_labels(const std::string& path);

// The voxel grids of grasps.h5, read a few rows at a time from one open file. rows() counts the
// complete rows, as read_grasp_set does.
class GraspGridReader {
 public:
  explicit GraspGridReader(const std::string& path);  // throws as read_grasp_set does
  ~GraspGridReader();
  GraspGridReader(GraspGridReader&&) noexcept;
  GraspGridReader& operator=(GraspGridReader&&) noexcept;

  int grid() const;
  std::int64_t rows() const;
  // Rows [start, start + count) into out: count · grid³ occupancies, row-major. Throws when the
  // range is outside [0, rows()).
  void read(std::int64_t start, std::int64_t count, std::uint8_t* out) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};
// The attributes of a grasp file; absent ones keep GraspSetMeta's defaults (format is not checked).
GraspSetMeta read_grasp_set_meta(const std::string& path);

// Whether two `proposals` attributes name the same proposals: equal once their first line is
// dropped when it is the models folder's path ("models: ..."), so a run folder moved with its
// models resumes; the model files' SHA-256 and every setting below that line must match.
bool proposals_settings_match(const std::string& a, const std::string& b);

// Appends rows to grasps.h5 and flushes after each append, so an interrupted run keeps every
// complete row. Not thread-safe: one writer thread.
class GraspSetWriter {
 public:
  // A new file (replacing any at `path`) with `meta`'s attributes and layout.
  static GraspSetWriter create(const std::string& path, const GraspSetMeta& meta);
  // An existing file to continue: its seed, views_per_object (and object_views), grasps_per_view, object_names (and
  // object identities, where both record them), hand, grid, `outcome` layout and shard must equal `meta`'s (throws
  // naming the first difference). Rows beyond the shortest dataset are dropped, and so is a last scene with fewer than
  // grasps_per_view rows. A shard's shard_complete is reset to 0 until mark_shard_complete().
  static GraspSetWriter open_for_append(const std::string& path, const GraspSetMeta& meta);

  ~GraspSetWriter();
  GraspSetWriter(GraspSetWriter&&) noexcept;
  GraspSetWriter& operator=(GraspSetWriter&&) noexcept;

  // Appends all rows of `set` and flushes. Its grid must be the file's, `outcome` must be filled
  // exactly when the file has it, and its scenes must not go back before last_scene().
  void append(const GraspSet& set);
  // A shard file: sets shard_complete to 1 (its items are all done).
  void mark_shard_complete();
  // Adds `names` (objects skipped as wider than the hand) to the file's wide_objects, each once,
  // after those already there (a resumed run or the shards of a merge add theirs).
  void add_wide_objects(const std::vector<std::string>& names);
  void close();  // closes the file; rows(), last_scene() and path() stay readable
  std::int64_t rows() const { return rows_; }
  // `scene` of the last row, -1 when empty: the job resumes at last_scene() + 1.
  std::int64_t last_scene() const { return last_scene_; }
  // Complete rows that open_for_append dropped because a kill left their chunk unreadable.
  std::int64_t remade_rows() const { return remade_rows_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  explicit GraspSetWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::string path_;
  std::int64_t rows_ = 0;
  std::int64_t last_scene_ = -1;
  std::int64_t remade_rows_ = 0;
};

// Writes `set` as a new file (the simple way for tests and small tools). `outcome` is stored when
// the set has it; meta.grid and meta.with_outcome are taken from the set.
void write_grasp_set(const std::string& path, const GraspSet& set, GraspSetMeta meta = {});

}  // namespace voxgrasp
