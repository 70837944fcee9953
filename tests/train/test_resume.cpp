// Interrupting a run (at a batch boundary, as SIGINT does, or by a kill that leaves only the last
// epoch's checkpoint and a half-written temp file) and resuming reaches the same final model and
// checkpoint, bit for bit, as an uninterrupted run with the same seed and threads.
#include <gtest/gtest.h>

#include <fstream>

#include "train/csv_log.h"
#include "train/train_job.h"
#include "train_test_util.h"

namespace voxgrasp {
namespace {

using test::same_tensors;
using test::TempDir;
namespace fs = std::filesystem;

class Resume : public TempDir {};

TEST_F(Resume, ClassifierInterruptedMidEpochResumesBitwise) {
  test::write_toy_grasps(path("grasps.h5"), 8, 24, 7);
  const std::string enc = write_tiny_autoencoder();
  TrainJob a = job("classifier", path("grasps.h5"), path("a"), 3);
  a.encoder = enc;
  ASSERT_TRUE(run_train_job(a, false, nullptr).completed);

  TrainJob b = a;
  b.out = path("b");
  b.loop.stop_after_batches = 5;  // mid epoch 0 (8 batches per epoch)
  TrainJobSummary s = run_train_job(b, false, nullptr);
  EXPECT_TRUE(s.interrupted);
  EXPECT_FALSE(s.completed);
  EXPECT_FALSE(fs::exists(path("b/classifier.h5")));
  b.loop.stop_after_batches = 7;  // into epoch 1
  EXPECT_TRUE(run_train_job(b, true, nullptr).interrupted);
  b.loop.stop_after_batches = -1;
  ASSERT_TRUE(run_train_job(b, true, nullptr).completed);

  EXPECT_TRUE(same_tensors(path("a/classifier.h5"), path("b/classifier.h5")));
  EXPECT_TRUE(same_tensors(path("a/classifier/checkpoints/last.h5"), path("b/classifier/checkpoints/last.h5")));
  EXPECT_EQ(read_csv(path("b/classifier/metrics.csv")).rows.size(), 3u);
  EXPECT_EQ(read_csv(path("a/classifier/metrics.csv")).numbers("val_loss"),
            read_csv(path("b/classifier/metrics.csv")).numbers("val_loss"));
}

TEST_F(Resume, AutoencoderKilledResumesFromLastEpochBitwise) {
  test::write_toy_reconstruction(path("rec.h5"), 8, 4, 3);
  TrainJob a = job("autoencoder", path("rec.h5"), path("a"), 3);
  a.loop.batch_size = 4;
  ASSERT_TRUE(run_train_job(a, false, nullptr).completed);

  // Run epoch 0 and stop at the start of epoch 1 (the epoch checkpoint a kill would leave).
  TrainJob b = a;
  b.out = path("b");
  const std::int64_t per_epoch = 5;  // 8 objects -> 2 test, 1 val, 5 train objects x 4 views = 20 rows / 4
  b.loop.stop_after_batches = per_epoch;
  ASSERT_TRUE(run_train_job(b, false, nullptr).interrupted);
  const std::string last = path("b/autoencoder/checkpoints/last.h5");
  fs::copy_file(last, path("saved_last.h5"));
  // Keep training into epoch 2, then "kill": the last checkpoint is put back to the epoch-1 one
  // and a cut-off temp file is left where the next write was going.
  b.loop.stop_after_batches = per_epoch + 2;
  ASSERT_TRUE(run_train_job(b, true, nullptr).interrupted);
  fs::copy_file(path("saved_last.h5"), last, fs::copy_options::overwrite_existing);
  { std::ofstream(last + ".tmp") << "truncated"; }
  b.loop.stop_after_batches = -1;
  ASSERT_TRUE(run_train_job(b, true, nullptr).completed);

  EXPECT_TRUE(same_tensors(path("a/autoencoder.h5"), path("b/autoencoder.h5")));
  EXPECT_TRUE(same_tensors(path("a/autoencoder/checkpoints/last.h5"), last));
  EXPECT_EQ(read_csv(path("b/autoencoder/metrics.csv")).numbers("epoch"), (std::vector<double>{0, 1, 2}));
}

TEST_F(Resume, DifferentSeedGivesDifferentModel) {
  // The bitwise comparisons above can fail: a different shuffle seed changes the weights.
  test::write_toy_grasps(path("grasps.h5"), 8, 24, 7);
  const std::string enc = write_tiny_autoencoder();
  TrainJob a = job("classifier", path("grasps.h5"), path("a"), 1);
  a.encoder = enc;
  ASSERT_TRUE(run_train_job(a, false, nullptr).completed);
  TrainJob b = a;
  b.out = path("b");
  b.loop.seed = a.loop.seed + 1;
  ASSERT_TRUE(run_train_job(b, false, nullptr).completed);
  EXPECT_FALSE(same_tensors(path("a/classifier.h5"), path("b/classifier.h5")));
}

}  // namespace
}  // namespace voxgrasp
