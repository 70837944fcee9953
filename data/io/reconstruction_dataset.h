// reconstruction.h5 (DESIGN.md "Files"): the training set of the voxel autoencoder. One row per
// perceived view of an object:
//   partial [N, 32, 32, 32] uint8   partial-view grid (perceived points in the estimated frame)
//   full    [N, 32, 32, 32] uint8   solid voxelization of the true mesh in the same frame and size
//   size    [N, 3] float32          estimated object extent along object x, y, z (metres)
//   object  [N] int32               index into `object_names`
//   view    [N] int64               job item index (the object's first item + its view; object *
//                                   views_per_object + view when every object has as many); rows are
//                                   written in increasing `view` order (skipped views leave gaps),
//                                   so a resumed job continues after the last one
//   object_names [M] strings        mesh paths or names, in object-index order
//   object_sha256 [M] strings       SHA-256 of each object's mesh file, object_scale [M] float64 the
//                                   scale applied (data/io/object_identity.h; optional: files before
//                                   2026-12-21 have none)
//   object_views [M] int64          views of each object, only when they differ between objects
//                                   (objects.sources' views_per_object; data/io/object_views.h)
// Attributes: format ("voxgrasp.reconstruction/1"), version (code version), seed,
// views_per_object, config (the job's YAML); a shard of a sharded job (data/datagen/shards.h) also
// has shard_index, shard_count and shard_complete (1 once the shard's last run finished). The `view` dataset is
// appended last for each row, so the number of complete rows is the shortest dataset; open_for_append() drops any
// partial row.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/geometry/voxel_grid.h"

namespace voxgrasp {

struct ReconstructionItem {
  VoxelGrid partial;
  VoxelGrid full;
  Eigen::Vector3f size = Eigen::Vector3f::Zero();  // metres
  std::int32_t object = 0;
  std::int64_t view = 0;
  bool operator==(const ReconstructionItem& o) const {
    return partial == o.partial && full == o.full && size == o.size && object == o.object && view == o.view;
  }
};

// The attributes of a reconstruction file.
struct ReconstructionMeta {
  std::vector<std::string> object_names;
  std::vector<std::string> object_sha256;  // [M] or empty (not recorded)
  std::vector<double> object_scale;        // [M] with object_sha256
  std::vector<std::string> object_source;  // [M] with object_sha256, or empty: each object's source
  std::uint64_t seed = 0;
  std::int64_t views_per_object = 0;
  std::vector<std::int64_t> object_views;  // [M] views of each object, or empty: views_per_object for all
  std::string config_yaml;
  std::string version;  // filled on create from core/version.h; read back on open
  int shard_index = 0;  // shard i of shard_count; shard_count 0: not a shard
  int shard_count = 0;
  bool shard_complete = false;  // read back only: the shard's last run finished its items
};

// Appends rows to reconstruction.h5 and flushes after each, so an interrupted run keeps every
// complete row. Not thread-safe: one writer thread.
class ReconstructionWriter {
 public:
  // A new file (replacing any at `path`).
  static ReconstructionWriter create(const std::string& path, const ReconstructionMeta& meta);
  // An existing file to continue: its seed, views_per_object (and object_views), object_names and shard must equal
  // `meta`'s (throws naming the first difference); rows beyond the shortest dataset are dropped. A
  // shard's shard_complete is reset to 0 until mark_shard_complete().
  static ReconstructionWriter open_for_append(const std::string& path, const ReconstructionMeta& meta);

  ReconstructionWriter(ReconstructionWriter&&) noexcept;
  ReconstructionWriter& operator=(ReconstructionWriter&&) noexcept;
  ~ReconstructionWriter();

  void append(const ReconstructionItem& item);  // writes one row and flushes
  void mark_shard_complete();                   // a shard file: shard_complete = 1
  std::int64_t rows() const { return rows_; }
  // `view` of the last row, -1 when empty: the job resumes at last_view() + 1.
  std::int64_t last_view() const { return last_view_; }
  // Complete rows that open_for_append dropped because a kill left their chunk unreadable.
  std::int64_t remade_rows() const { return remade_rows_; }
  const std::string& path() const;

 private:
  struct Impl;
  explicit ReconstructionWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::int64_t rows_ = 0;
  std::int64_t last_view_ = -1;
  std::int64_t remade_rows_ = 0;
};

// Reads reconstruction.h5; throws naming the file and a missing dataset or a shape mismatch.
class ReconstructionReader {
 public:
  explicit ReconstructionReader(const std::string& path);
  ReconstructionReader(ReconstructionReader&&) noexcept;
  ReconstructionReader& operator=(ReconstructionReader&&) noexcept;
  ~ReconstructionReader();

  std::int64_t size() const { return rows_; }
  const ReconstructionMeta& meta() const { return meta_; }
  ReconstructionItem read(std::int64_t index) const;
  // Rows [start, start + count) as flat arrays: partial/full [count * 32768] uint8, size [count * 3].
  void read_batch(std::int64_t start, std::int64_t count, std::vector<std::uint8_t>* partial,
                  std::vector<std::uint8_t>* full, std::vector<float>* size,
                  std::vector<std::int32_t>* object = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::int64_t rows_ = 0;
  ReconstructionMeta meta_;
};

}  // namespace voxgrasp
