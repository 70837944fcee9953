// The trainers learn on tiny generated data, write their run folders and model files, and reject
// bad input with one clear error each.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "core/hdf5_io.h"
#include "nn/checkpoint.h"
#include "nn/gmm.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "tests/expect_error.h"
#include "train/csv_log.h"
#include "train/train_job.h"
#include "train_test_util.h"

namespace voxgrasp {
namespace {

using test::TempDir;
namespace fs = std::filesystem;

class Trainers : public TempDir {};

// The θ statistics a trainer stored: set from the data (not the identity), near the mean and std
// of every row of the toy set (the training rows are most of them).
void expect_theta_statistics_from(const GraspSet& set, const TensorF& mean, const TensorF& stddev) {
  ASSERT_EQ(mean.size(), 14);
  for (int j = 0; j < 14; ++j) {
    double sum = 0.0, sum_sq = 0.0;
    for (std::int64_t r = 0; r < set.rows; ++r) {
      const double v = set.config[static_cast<size_t>(r * 14 + j)];
      sum += v;
      sum_sq += v * v;
    }
    const double m = sum / set.rows, s = std::sqrt(std::max(0.0, sum_sq / set.rows - m * m));
    EXPECT_NE(stddev[j], 1.0f) << "theta " << j;
    EXPECT_NEAR(mean[j], m, 0.5 * s) << "theta " << j;
    EXPECT_NEAR(stddev[j], s, 0.5 * s) << "theta " << j;
  }
}

TEST_F(Trainers, AutoencoderLossFallsAndRunFolderIsComplete) {
  test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
  TrainJob j = job("autoencoder", path("rec.h5"), path("models"), 5);
  j.optimizer.lr = 0.5;
  j.optimizer.milestones = {10};
  TrainJobSummary s = run_train_job(j, false, nullptr);
  ASSERT_TRUE(s.completed) << s.message;
  for (const char* f :
       {"models/autoencoder.h5", "models/autoencoder/config.yaml", "models/autoencoder/log.txt",
        "models/autoencoder/metrics.csv", "models/autoencoder/curves.png", "models/autoencoder/split.yaml",
        "models/autoencoder/checkpoints/last.h5", "models/autoencoder/checkpoints/best.h5"})
    EXPECT_TRUE(fs::exists(path(f))) << f;
  CsvTable t = read_csv(path("models/autoencoder/metrics.csv"));
  ASSERT_EQ(t.rows.size(), 5u);
  auto loss = t.numbers("train_loss");
  EXPECT_LT(loss.back(), 0.85 * loss.front()) << "autoencoder training loss did not fall";
  EXPECT_TRUE(t.has("val_voxel_f1"));
  EXPECT_EQ(read_checkpoint_info(path("models/autoencoder.h5")).kind, "autoencoder");
}

TEST_F(Trainers, ClassifierLearnsToyLabels) {
  test::write_toy_grasps(path("grasps.h5"), 8, 40, 2);
  TrainJob j = job("classifier", path("grasps.h5"), path("models"), 30);
  j.optimizer.step_size = 10;
  j.split.val_fraction = 0.25;
  j.encoder = write_tiny_autoencoder();
  TrainJobSummary s = run_train_job(j, false, nullptr);
  ASSERT_TRUE(s.completed) << s.message;
  CsvTable t = read_csv(path("models/classifier/metrics.csv"));
  auto acc = t.numbers("val_accuracy");
  EXPECT_GT(acc.back(), 0.75) << "validation accuracy after 30 epochs";
  auto loss = t.numbers("train_loss");
  EXPECT_LT(loss.back(), loss.front());
  EXPECT_TRUE(fs::exists(path("models/classifier/features.h5")));
  const CheckpointInfo info = read_checkpoint_info(path("models/classifier.h5"));
  EXPECT_EQ(info.kind, "classifier");
  // The trainer set the input statistics from its training rows.
  GraspSuccessNet<float> net(grasp_net_config_from_checkpoint_yaml(info.config_yaml));
  load_checkpoint(path("models/classifier.h5"), "classifier", net);
  const GraspSet set = test::make_toy_grasps(8, 40, 2);
  expect_theta_statistics_from(set, net.find_buffer("config.input.mean")->value,
                               net.find_buffer("config.input.std")->value);
}

TEST_F(Trainers, MdnNllFalls) {
  test::write_toy_grasps(path("grasps.h5"), 8, 40, 3);
  TrainJob j = job("mdn", path("grasps.h5"), path("models"), 8);
  j.encoder = write_tiny_autoencoder();
  TrainJobSummary s = run_train_job(j, false, nullptr);
  ASSERT_TRUE(s.completed) << s.message;
  CsvTable t = read_csv(path("models/mdn/metrics.csv"));
  auto nll = t.numbers("val_nll"), loss = t.numbers("train_loss");
  // The MDN sees the grasp type (grasp vector version 2), which explains most of the toy θ's
  // spread (overhead palms 1.6 higher and turned 2 rad): its first epoch's validation NLL is
  // already near where this tiny set lets it go. The training NLL falls by more than half a nat,
  // and the validation NLL does not rise.
  EXPECT_LT(loss.back(), loss.front() - 0.5) << "training NLL " << ::testing::PrintToString(loss);
  EXPECT_LT(nll.back(), nll.front() + 0.2) << "validation NLL " << ::testing::PrintToString(nll);
  // The trainer set the θ statistics from its training rows (successful grasps only), tiled
  // over the components.
  const CheckpointInfo info = read_checkpoint_info(path("models/mdn.h5"));
  Mdn<float> mdn(mdn_config_from_checkpoint_yaml(info.config_yaml));
  load_checkpoint(path("models/mdn.h5"), "mdn", mdn);
  GraspSet positives = test::make_toy_grasps(8, 40, 3);
  std::vector<float> config;
  for (std::int64_t r = 0; r < positives.rows; ++r)
    if (positives.label[static_cast<size_t>(r)])
      config.insert(config.end(), positives.config.begin() + r * 14, positives.config.begin() + (r + 1) * 14);
  positives.config = config;
  positives.rows = static_cast<std::int64_t>(config.size() / 14);
  const TensorF& mean = mdn.find_buffer("theta.mean")->value;
  const TensorF& stddev = mdn.find_buffer("theta.std")->value;
  ASSERT_EQ(mean.size(), 14 * mdn.config().components);
  TensorF first_mean(Shape{14}), first_std(Shape{14});
  for (int j = 0; j < 14; ++j) {
    first_mean[j] = mean[j];
    first_std[j] = stddev[j];
    for (int k = 1; k < mdn.config().components; ++k) {
      EXPECT_EQ(mean[k * 14 + j], mean[j]);
      EXPECT_EQ(stddev[k * 14 + j], stddev[j]);
    }
  }
  expect_theta_statistics_from(positives, first_mean, first_std);
}

TEST_F(Trainers, GmmFitsTwoComponents) {
  test::write_toy_grasps(path("grasps.h5"), 8, 40, 4);
  TrainJob j = job("gmm", path("grasps.h5"), path("models"), 1);
  TrainJobSummary s = run_train_job(j, false, nullptr);
  ASSERT_TRUE(s.completed) << s.message;
  // Grasp vector version 2: one mixture per grasp type, each with the job's 2 components.
  const GraspGmm g = load_grasp_gmm(path("models/gmm.h5"));
  EXPECT_EQ(g.grasp_vector_version, 2);
  ASSERT_EQ(g.mixtures.size(), 2u);
  EXPECT_EQ(g.mixtures[0].components(), 2);
  EXPECT_EQ(g.dim(), 14);
  // The toy data puts overhead palms 1.6 higher than side ones (θ[2]).
  EXPECT_GT(g.mixtures[1].means().col(2).minCoeff() - g.mixtures[0].means().col(2).maxCoeff(), 1.0);
  CsvTable t = read_csv(path("models/gmm/metrics.csv"));
  EXPECT_TRUE(std::isfinite(t.numbers("val_nll").at(0)));
}

TEST_F(Trainers, BadInputGivesOneClearError) {
  // Missing data file.
  TrainJob j = job("classifier", path("missing.h5"), path("models"), 1);
  j.encoder = write_tiny_autoencoder();
  std::string e = test::error_message_of([&] { run_train_job(j, false, nullptr); });
  EXPECT_NE(e.find("missing.h5"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;

  // An HDF5 file without the grasp datasets.
  {
    h5::File f = h5::File::create(path("other.h5"));
    f.create_dataset("label", h5::DType::kUInt8, {});
  }
  j.data = path("other.h5");
  e = test::error_message_of([&] { run_train_job(j, false, nullptr); });
  EXPECT_NE(e.find("has no dataset 'voxels'"), std::string::npos) << e;

  // Unknown model.
  TrainJob u = job("resnet", path("grasps.h5"), path("models"), 1);
  e = test::error_message_of([&] { run_train_job(u, false, nullptr); });
  EXPECT_NE(e.find("model is 'resnet'"), std::string::npos) << e;

  // A checkpoint of another kind as the encoder.
  test::write_toy_grasps(path("grasps.h5"), 6, 10, 1);
  TrainJob g = job("gmm", path("grasps.h5"), path("gm"), 1);
  run_train_job(g, false, nullptr);
  j.data = path("grasps.h5");
  j.encoder = path("gm/gmm.h5");
  e = test::error_message_of([&] { run_train_job(j, false, nullptr); });
  EXPECT_NE(e.find("is a 'gmm' checkpoint, expected 'autoencoder'"), std::string::npos) << e;

  // Resuming a run folder whose checkpoint belongs to another model kind.
  j.encoder = write_tiny_autoencoder();
  j.out = path("m2");
  ASSERT_TRUE(run_train_job(j, false, nullptr).completed);
  TrainJob m = job("mdn", path("grasps.h5"), path("m2"), 1);
  m.encoder = j.encoder;
  fs::create_directories(path("m2/mdn/checkpoints"));
  fs::copy_file(path("m2/classifier/checkpoints/last.h5"), path("m2/mdn/checkpoints/last.h5"));
  e = test::error_message_of([&] { run_train_job(m, true, nullptr); });
  EXPECT_NE(e.find("kind is 'train/classifier', expected 'train/mdn'"), std::string::npos) << e;

  // Starting over an existing run without --resume.
  e = test::error_message_of([&] { run_train_job(j, false, nullptr); });
  EXPECT_NE(e.find("pass --resume"), std::string::npos) << e;
}

}  // namespace
}  // namespace voxgrasp
