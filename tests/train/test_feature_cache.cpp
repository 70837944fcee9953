// Encoder features computed from a grasp file a batch at a time equal those computed from the grids
// in memory (bit for bit in the same batches), for all rows and for a scattered subset; the rest of
// the file is read without its grids.
#include <gtest/gtest.h>

#include <vector>

#include "data/io/grasp_dataset.h"
#include "nn/voxel_autoencoder.h"
#include "tests/expect_error.h"
#include "toy_data.h"
#include "train/feature_cache.h"
#include "train_test_util.h"

namespace voxgrasp {
namespace {

class FeatureCache : public test::TempDir {};

EncoderConfig tiny_encoder() {
  EncoderConfig c;  // grid 32 like the toy grasps, few channels
  c.channels = {2, 3, 3, 4};
  c.fc = 8;
  c.latent = 6;
  return c;
}

TEST_F(FeatureCache, FeaturesFromTheFileEqualFeaturesFromMemory) {
  test::write_toy_grasps(path("g.h5"), 5, 7, 3);  // 35 rows
  const GraspSet all = read_grasp_set(path("g.h5"));
  const GraspSet no_grids = read_grasp_set_without_grids(path("g.h5"));
  EXPECT_TRUE(no_grids.voxels.empty());
  EXPECT_EQ(no_grids.rows, all.rows);
  EXPECT_EQ(no_grids.grid, all.grid);
  EXPECT_EQ(no_grids.config, all.config);
  EXPECT_EQ(no_grids.size, all.size);
  EXPECT_EQ(no_grids.label, all.label);

  const GraspGridReader reader(path("g.h5"));
  ASSERT_EQ(reader.rows(), all.rows);
  std::vector<std::uint8_t> some(static_cast<size_t>(3 * all.grid_cells()));
  reader.read(10, 3, some.data());
  EXPECT_TRUE(std::equal(some.begin(), some.end(), all.voxels.begin() + 10 * all.grid_cells()));

  VoxelEncoder<float> encoder(tiny_encoder());
  // Batch 8 over 35 rows: a short last batch.
  const Tensor<float> mem = encoder_features(encoder, all.voxels.data(), all.rows, all.grid, 8);
  const Tensor<float> file = encoder_features(encoder, grid_rows(reader), all.rows, all.grid, 8);
  ASSERT_EQ(mem.shape(), file.shape());
  for (Index i = 0; i < mem.size(); ++i) ASSERT_EQ(mem[i], file[i]) << "feature " << i;

  // Runs of consecutive rows and single rows, out of order, across batch boundaries.
  const std::vector<std::int64_t> rows{0, 1, 2, 9, 20, 21, 22, 23, 24, 25, 26, 27, 28, 34, 5};
  const Tensor<float> picked = encoder_features_of_rows(encoder, grid_rows(reader), all.rows, all.grid, rows, 4);
  const Index latent = encoder.config().latent;
  std::vector<bool> is_picked(static_cast<size_t>(all.rows), false);
  for (std::int64_t r : rows) is_picked[static_cast<size_t>(r)] = true;
  for (std::int64_t r = 0; r < all.rows; ++r)
    for (Index k = 0; k < latent; ++k)
      ASSERT_NEAR(picked[r * latent + k], is_picked[static_cast<size_t>(r)] ? mem[r * latent + k] : 0.0f, 1e-5)
          << "row " << r << " feature " << k;  // other batches: rounding may differ
}

// The grasps of one view share its grid: runs of equal grids are encoded once, and every row of a
// run gets the same features, those of its grid encoded alone (up to rounding of other batches).
TEST_F(FeatureCache, RowsOfOneGridShareItsFeatures) {
  test::write_toy_grasps(path("g.h5"), 4, 5, 3);  // 20 rows
  const GraspSet all = read_grasp_set(path("g.h5"));
  const std::int64_t cells = all.grid_cells();
  // Rows: grid 0 ×3, grid 1 ×1, grid 2 ×4, grid 0 again ×2 (not merged with the first run).
  const std::vector<int> source{0, 0, 0, 1, 2, 2, 2, 2, 0, 0};
  std::vector<std::uint8_t> voxels;
  for (int g : source)
    voxels.insert(voxels.end(), all.voxels.begin() + g * cells, all.voxels.begin() + (g + 1) * cells);
  VoxelEncoder<float> encoder(tiny_encoder());
  const std::int64_t n = static_cast<std::int64_t>(source.size());
  const Tensor<float> f = encoder_features(encoder, voxels.data(), n, all.grid, 2);  // batches of 2 distinct grids
  const Tensor<float> alone = encoder_features(encoder, all.voxels.data(), 3, all.grid, 1);
  const Index latent = encoder.config().latent;
  for (std::int64_t r = 0; r < n; ++r)
    for (Index k = 0; k < latent; ++k) {
      ASSERT_NEAR(f[r * latent + k], alone[source[static_cast<size_t>(r)] * latent + k], 1e-5) << "row " << r;
      if (r > 0 && source[static_cast<size_t>(r)] == source[static_cast<size_t>(r - 1)])
        ASSERT_EQ(f[r * latent + k], f[(r - 1) * latent + k]) << "row " << r;
    }
}

TEST_F(FeatureCache, ReadingPastTheRowsFailsNamingTheFile) {
  test::write_toy_grasps(path("g.h5"), 2, 3, 1);  // 6 rows
  const GraspGridReader reader(path("g.h5"));
  std::vector<std::uint8_t> out(static_cast<size_t>(2 * 32 * 32 * 32));
  test::expect_error([&] { reader.read(5, 2, out.data()); }, path("g.h5") + ": grids [5, 7) outside the 6");
  test::expect_error([] { GraspGridReader("/nonexistent/g.h5"); }, "/nonexistent/g.h5");
}

}  // namespace
}  // namespace voxgrasp
