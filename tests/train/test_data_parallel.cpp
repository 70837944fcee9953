// Data-parallel training (train/train_loop.h) on replicas that are threads of this process
// (tests/core/thread_replicas.h), so it is tested in every build, MPI or not: the replicas,
// each a slice of every batch, train the model one process trains with the same global batch,
// to summation order (stated tolerance kSumOrder); every replica ends with the same weights; a
// run stopped on some replica count resumes on another; rank 0 alone writes the run folder; a
// failure there ends every replica; replica counts that leave a replica without rows are refused.
#include <gtest/gtest.h>

#include <cstring>
#include <memory>

#include "core/error.h"
#include "nn/checkpoint.h"
#include "tests/core/thread_replicas.h"
#include "tests/expect_error.h"
#include "train/csv_log.h"
#include "train/train_job.h"
#include "train/trainer_classifier.h"
#include "train_test_util.h"

namespace voxgrasp {
namespace {

using test::close_tensors;
using test::TempDir;
using test::ThreadReplicaGroup;
namespace fs = std::filesystem;

// The relative difference allowed between a model trained on replicas and one trained alone:
// only the order of float sums differs (the slices' partial gradients, batch norm's partial
// statistics), amplified by a few dozen Adam/SGD steps (measured: at most 7e-7 here).
constexpr double kSumOrder = 1e-5;

class DataParallel : public TempDir {
 protected:
  void SetUp() override {
    TempDir::SetUp();
    test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
    test::write_toy_grasps(path("grasps.h5"), 8, 30, 2);
    encoder_ = write_tiny_autoencoder();
  }

  TrainJob job_for(const std::string& model, const std::string& out, int epochs) {
    TrainJob j = job(model, model == "autoencoder" ? path("rec.h5") : path("grasps.h5"), out, epochs);
    if (model != "autoencoder") j.encoder = encoder_;
    return j;
  }

  // Runs `job` on `ranks` thread replicas (resume as given); returns each replica's summary.
  std::vector<TrainJobSummary> run_on_replicas(const TrainJob& job, int ranks, bool resume) {
    ThreadReplicaGroup group(ranks);
    std::vector<TrainJobSummary> out(static_cast<size_t>(ranks));
    group.run([&](int r) { out[static_cast<size_t>(r)] = run_train_job(job, resume, nullptr, &group.replica(r)); });
    return out;
  }

  // `model` trained alone and on `ranks` replicas: the models agree to kSumOrder.
  void expect_replicas_train_the_same_model(const std::string& model, int ranks, int epochs) {
    const TrainJob alone = job_for(model, path("alone"), epochs);
    ASSERT_TRUE(run_train_job(alone, false, nullptr).completed);
    TrainJob many = alone;
    many.out = path("replicas");
    const std::vector<TrainJobSummary> s = run_on_replicas(many, ranks, false);
    for (const TrainJobSummary& r : s) ASSERT_TRUE(r.completed) << r.message;
    double diff = 0.0;
    EXPECT_TRUE(close_tensors(path("alone/" + model + ".h5"), path("replicas/" + model + ".h5"), kSumOrder, &diff));
    std::cout << model << " on " << ranks << " replicas against alone: largest relative difference " << diff << "\n";
    // The run folder is rank 0's, complete, with a metrics row per epoch.
    CsvTable t = read_csv(path("replicas/" + model + "/metrics.csv"));
    EXPECT_EQ(t.rows.size(), static_cast<size_t>(epochs));
    EXPECT_TRUE(fs::exists(path("replicas/" + model + "/checkpoints/last.h5")));
  }

  std::string encoder_;
};

TEST_F(DataParallel, ClassifierOnTwoReplicasIsTheModelTrainedAlone) {
  expect_replicas_train_the_same_model("classifier", 2, 4);
}

TEST_F(DataParallel, MdnOnThreeReplicasIsTheModelTrainedAlone) { expect_replicas_train_the_same_model("mdn", 3, 4); }

// The autoencoder's batch norm normalises channels of volumes: statistics over B·D·H·W summed
// over the replicas.
TEST_F(DataParallel, AutoencoderOnTwoReplicasIsTheModelTrainedAlone) {
  expect_replicas_train_the_same_model("autoencoder", 2, 2);
}

// Every replica holds the same weights at the end, bit for bit (sums give every replica the
// same bits, so every replica takes the same steps).
TEST_F(DataParallel, EveryReplicaEndsWithTheSameWeights) {
  const GraspSet set = read_grasp_set_without_grids(path("grasps.h5"));
  VoxelAutoencoder<float> ae(autoencoder_config_from_yaml(std::string(test::kTinyAutoencoderYaml)));
  GraspNetConfig cfg = grasp_net_config_from_yaml(std::string(test::kTinyClassifierYaml));
  cfg.encoder = ae.config().encoder;
  Tensor<float> features(Shape{set.rows, cfg.encoder.latent});
  Rng rng(3);
  for (Index i = 0; i < features.size(); ++i) features[i] = static_cast<float>(rng.uniform(-1.0, 1.0));
  std::vector<std::int64_t> rows(static_cast<size_t>(set.rows));
  for (std::int64_t i = 0; i < set.rows; ++i) rows[static_cast<size_t>(i)] = i;
  TrainLoopOptions options;
  options.epochs = 2;
  options.batch_size = 16;
  options.progress = false;
  OptimizerSettings optimizer;
  ThreadReplicaGroup group(2);
  std::vector<std::unique_ptr<ClassifierTrainer>> trainers(2);
  group.run([&](int r) {
    auto& t = trainers[static_cast<size_t>(r)];
    t = std::make_unique<ClassifierTrainer>(cfg, optimizer, ae.encoder(), set, features, rows,
                                            std::vector<std::int64_t>{});
    RunFolder run(path("run"), "classifier", r == 0);
    ASSERT_TRUE(
        run_train_loop(*t, options, *optimizer.make_schedule(), run, false, nullptr, &group.replica(r)).completed);
  });
  const auto p0 = trainers[0]->model().parameters(), p1 = trainers[1]->model().parameters();
  ASSERT_EQ(p0.size(), p1.size());
  for (size_t i = 0; i < p0.size(); ++i)
    ASSERT_EQ(std::memcmp(p0[i]->value.data(), p1[i]->value.data(), sizeof(float) * p0[i]->value.size()), 0)
        << p0[i]->name;
  const auto b0 = trainers[0]->model().buffers(), b1 = trainers[1]->model().buffers();
  for (size_t i = 0; i < b0.size(); ++i)
    ASSERT_EQ(std::memcmp(b0[i]->value.data(), b1[i]->value.data(), sizeof(float) * b0[i]->value.size()), 0)
        << b0[i]->name;
}

// Stopped at a batch boundary on 2 replicas, resumed alone, and the other way round: both reach
// the uninterrupted model (to summation order).
TEST_F(DataParallel, ResumesOnAnotherReplicaCount) {
  const TrainJob alone = job_for("classifier", path("alone"), 4);
  ASSERT_TRUE(run_train_job(alone, false, nullptr).completed);

  TrainJob a = alone;
  a.out = path("two_then_one");
  a.loop.stop_after_batches = 5;
  for (const TrainJobSummary& r : run_on_replicas(a, 2, false)) ASSERT_TRUE(r.interrupted) << r.message;
  a.loop.stop_after_batches = -1;
  ASSERT_TRUE(run_train_job(a, true, nullptr).completed);
  EXPECT_TRUE(close_tensors(path("alone/classifier.h5"), path("two_then_one/classifier.h5"), kSumOrder));

  TrainJob b = alone;
  b.out = path("one_then_three");
  b.loop.stop_after_batches = 7;
  ASSERT_TRUE(run_train_job(b, false, nullptr).interrupted);
  b.loop.stop_after_batches = -1;
  for (const TrainJobSummary& r : run_on_replicas(b, 3, true)) ASSERT_TRUE(r.completed) << r.message;
  EXPECT_TRUE(close_tensors(path("alone/classifier.h5"), path("one_then_three/classifier.h5"), kSumOrder));
}

// Rank 0 cannot write its metrics (a folder has the file's name): every replica ends, rank 0 with
// the reason, the others quietly; nothing is left waiting.
TEST_F(DataParallel, RankZeroFailureEndsEveryReplica) {
  TrainJob j = job_for("classifier", path("m"), 2);
  fs::create_directories(path("m/classifier/metrics.csv/x"));
  ThreadReplicaGroup group(2);
  std::vector<std::string> errors(2);
  std::vector<int> quiet(2, -1);
  group.run([&](int r) {
    try {
      run_train_job(j, false, nullptr, &group.replica(r));
    } catch (const ReplicaFailure& e) {
      errors[static_cast<size_t>(r)] = e.what();
      quiet[static_cast<size_t>(r)] = e.quiet() ? 1 : 0;
    }
  });
  EXPECT_EQ(quiet, (std::vector<int>{0, 1}));
  EXPECT_NE(errors[0].find("rank 0: "), std::string::npos) << errors[0];
  EXPECT_NE(errors[0].find("metrics.csv"), std::string::npos) << errors[0];
  EXPECT_FALSE(fs::exists(path("m/classifier.h5")));
}

// 8 objects · 30 grasps, 80% for training at most: batches of 16 leave remainders; a batch of 2
// cannot feed 3 replicas.
TEST_F(DataParallel, ReplicaCountsThatLeaveAReplicaWithoutRowsAreRefused) {
  TrainJob j = job_for("classifier", path("m"), 1);
  j.loop.batch_size = 2;
  ThreadReplicaGroup group(3);
  std::vector<std::string> errors(3);
  group.run([&](int r) {
    try {
      run_train_job(j, false, nullptr, &group.replica(r));
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(r)] = e.what();
    }
  });
  for (const std::string& e : errors)
    EXPECT_NE(e.find("batch_size 2 is smaller than the 3 replicas"), std::string::npos) << e;
}

}  // namespace
}  // namespace voxgrasp
