// The grasp-data job end to end on two small primitives: rows, fields, and thread-count invariance.
#include <gtest/gtest.h>

#include <filesystem>

#include "data/datagen_grasps.h"
#include "data/grasp_dataset.h"
#include "data/primitives.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

GraspJobOptions small_job(const fs::path& dir) {
  GraspJobOptions o;
  PrimitiveOptions prim;
  prim.max_extent = 0.12;
  o.mesh_paths = write_primitive_set((dir / "meshes").string(), 2, 3, prim);
  o.hand_yaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";
  auto hand = HandModel::load(o.hand_yaml);
  o.planner = load_heuristic_planner_options(o.hand_yaml, *hand);
  o.views_per_object = 2;
  o.grasps_per_view = 6;
  o.seed = 4;
  o.progress = nullptr;
  return o;
}

TEST(DatagenGrasps, WritesLabelledRowsIndependentOfThreads) {
  fs::path dir = fs::path(::testing::TempDir()) / "vg_datagen_grasps";
  fs::remove_all(dir);
  fs::create_directories(dir);
  GraspJobOptions o = small_job(dir);
  o.out_path = (dir / "a.h5").string();
  o.threads = 1;
  GraspJobSummary s1 = run_grasp_job(o);
  EXPECT_EQ(s1.views, 4);
  EXPECT_EQ(s1.rows, (s1.views - s1.skipped_views) * 6) << s1.str();
  EXPECT_GT(s1.rows, 0) << s1.first_skip_reason;
  GraspSet a = read_grasp_set(o.out_path);
  ASSERT_EQ(a.rows, s1.rows);
  ASSERT_EQ(static_cast<std::int64_t>(a.config.size()), a.rows * 14);
  std::int64_t held = 0;
  for (std::int64_t r = 0; r < a.rows; ++r) {
    EXPECT_LE(a.label[r], 1);
    EXPECT_TRUE(a.type[r] == 0 || a.type[r] == 1);
    EXPECT_TRUE(a.object[r] == 0 || a.object[r] == 1);
    if (a.label[r] == 0) EXPECT_EQ(a.quality[r], 0.0f);
    held += a.label[r];
    for (int c = 0; c < 3; ++c) EXPECT_GT(a.size[r * 3 + c], 0.0f);
  }
  EXPECT_EQ(held, s1.held);
  EXPECT_EQ(s1.outcomes[0] + s1.outcomes[1] + s1.outcomes[2] + s1.outcomes[3], s1.rows);

  o.out_path = (dir / "b.h5").string();
  o.threads = 2;
  run_grasp_job(o);
  GraspSet b = read_grasp_set(o.out_path);
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.config, b.config);
  EXPECT_EQ(a.label, b.label);
  EXPECT_EQ(a.voxels, b.voxels);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace voxgrasp
