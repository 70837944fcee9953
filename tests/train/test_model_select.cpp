// `select` decides which weights become the model: the epoch with the lowest validation loss
// (best, the default) or the last epoch's, with the choice recorded in <kind>/model.yaml.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>

#include "core/error.h"
#include "train/csv_log.h"
#include "train/dataset_split.h"
#include "train/train_job.h"
#include "train_test_util.h"

namespace voxgrasp {
namespace {

using test::same_tensors;
using test::TempDir;
namespace fs = std::filesystem;

class ModelSelectTest : public TempDir {};

TEST_F(ModelSelectTest, BestIsTheLowestValidationEpochLastIsTheEnd) {
  test::write_toy_grasps(path("grasps.h5"), 8, 24, 3);
  const std::string enc = write_tiny_autoencoder();
  const int epochs = 8;  // this toy run's validation loss is lowest before its end
  TrainJob best = job("classifier", path("grasps.h5"), path("best"), epochs);
  best.encoder = enc;
  best.optimizer.lr = 0.05;                         // large steps: the validation loss does not fall every epoch
  ASSERT_EQ(best.loop.select, ModelSelect::kBest);  // the default
  const TrainJobSummary sb = run_train_job(best, false, nullptr);
  ASSERT_TRUE(sb.completed);

  const std::vector<double> val = read_csv(path("best/classifier/metrics.csv")).numbers("val_loss");
  ASSERT_EQ(val.size(), static_cast<size_t>(epochs));
  const int argmin = static_cast<int>(std::min_element(val.begin(), val.end()) - val.begin());
  ASSERT_NE(argmin, epochs - 1) << "the toy run's validation loss must not be lowest at its end for this test";
  EXPECT_TRUE(same_tensors(path("best/classifier.h5"), path("best/classifier/checkpoints/best.h5")));
  const YAML::Node yb = YAML::LoadFile(path("best/classifier/model.yaml"));
  EXPECT_EQ(yb["select"].as<std::string>(), "best");
  EXPECT_EQ(yb["epoch"].as<int>(), argmin + 1);
  EXPECT_EQ(yb["epochs"].as<int>(), epochs);
  EXPECT_NEAR(yb["val_loss"].as<double>(), val[static_cast<size_t>(argmin)], 1e-6);

  TrainJob last = best;
  last.out = path("last");
  last.loop.select = ModelSelect::kLast;
  ASSERT_TRUE(run_train_job(last, false, nullptr).completed);
  EXPECT_FALSE(same_tensors(path("last/classifier.h5"), path("best/classifier.h5")));
  const YAML::Node yl = YAML::LoadFile(path("last/classifier/model.yaml"));
  EXPECT_EQ(yl["select"].as<std::string>(), "last");
  EXPECT_EQ(yl["epoch"].as<int>(), epochs);
  // Same seed, same run: the last model differs from the best one only by the choice.
  EXPECT_TRUE(same_tensors(path("last/classifier/checkpoints/best.h5"), path("best/classifier/checkpoints/best.h5")));
}

// An ensemble member (member: 2) writes classifier_2.h5 and its own run folder beside the
// classifier, from other seeds: other weights, the classifier's split whatever its own split
// settings; a member before the classifier, or of another model, is refused.
TEST_F(ModelSelectTest, EnsembleMemberHasItsOwnFilesAndSeeds) {
  test::write_toy_grasps(path("grasps.h5"), 8, 24, 3);
  TrainJob first = job("classifier", path("grasps.h5"), path("m"), 2);
  first.encoder = write_tiny_autoencoder();
  TrainJob early = first;
  early.member = 2;
  try {
    run_train_job(early, false, nullptr);
    FAIL() << "a member before the classifier";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("train the classifier (member 1) first"), std::string::npos) << e.what();
  }
  fs::remove_all(path("m/classifier_2"));
  ASSERT_TRUE(run_train_job(first, false, nullptr).completed);
  TrainJob second = first;
  second.member = 2;
  second.split.seed = 99;  // ignored: the member keeps the classifier's objects
  std::vector<std::int32_t> objects;
  for (std::int32_t o = 0; o < 8; ++o) objects.push_back(o);
  ASSERT_NE(split_by_object(objects, second.split).test_objects, split_by_object(objects, first.split).test_objects)
      << "seed 99 must split the toy objects otherwise for this test";
  EXPECT_EQ(second.name(), "classifier_2");
  const TrainJobSummary s = run_train_job(second, false, nullptr);
  ASSERT_TRUE(s.completed);
  EXPECT_EQ(s.model_path, path("m/classifier_2.h5"));
  ASSERT_TRUE(fs::exists(path("m/classifier_2/split.yaml")));
  EXPECT_EQ(YAML::LoadFile(path("m/classifier_2/split.yaml"))["test_objects"].as<std::vector<int>>(),
            YAML::LoadFile(path("m/classifier/split.yaml"))["test_objects"].as<std::vector<int>>());
  EXPECT_FALSE(same_tensors(path("m/classifier_2.h5"), path("m/classifier.h5")));
  TrainJob mdn = job("mdn", path("grasps.h5"), path("m"), 2);
  mdn.encoder = first.encoder;
  mdn.member = 2;
  try {
    run_train_job(mdn, false, nullptr);
    FAIL() << "no error for an mdn member";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("member"), std::string::npos) << e.what();
  }
}

TEST(ModelSelectNames, ParseAndName) {
  EXPECT_EQ(parse_model_select("best"), ModelSelect::kBest);
  EXPECT_EQ(parse_model_select("last"), ModelSelect::kLast);
  EXPECT_STREQ(model_select_name(ModelSelect::kLast), "last");
  try {
    parse_model_select("worst");
    FAIL() << "no error for 'worst'";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'worst'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace voxgrasp
