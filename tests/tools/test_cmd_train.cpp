// End to end at toy size with the real binary: `voxgrasp train` for the autoencoder, classifier,
// MDN and GMM (configs/train/small/*.yaml with the data and output replaced), `voxgrasp evaluate`
// printing its tables, SIGINT + --resume, and bad input giving one clear error line each.
#include <gtest/gtest.h>

#include "tests/tools/cli_runner.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "../train/toy_data.h"
#include "core/sha256.h"
#include "data/io/grasp_dataset.h"

namespace fs = std::filesystem;

namespace {

using Result = voxgrasp::test::CliResult;
using voxgrasp::test::run_voxgrasp;

bool contains(const std::string& s, const std::string& what) { return s.find(what) != std::string::npos; }

// The toy grasp set (8 objects x 30 rows) with object identities, as datagen writes them since
// 2026-12-21; sources: each object's source name, or {} for none.
void write_toy_grasps_with_identities(const std::string& file, const std::vector<std::string>& sources) {
  voxgrasp::GraspSetMeta meta;
  for (int o = 0; o < 8; ++o) {
    meta.object_names.push_back("obj" + std::to_string(o));
    meta.object_sha256.push_back(voxgrasp::sha256_hex("toy object " + std::to_string(o)));
    meta.object_scale.push_back(1.0);
  }
  meta.object_source = sources;
  voxgrasp::write_grasp_set(file, voxgrasp::test::make_toy_grasps(8, 30, 2), meta);
}

class TrainCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("vg_cli_train_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    voxgrasp::test::write_toy_reconstruction(path("rec.h5"), 8, 3, 1);
    voxgrasp::test::write_toy_grasps(path("grasps.h5"), 8, 30, 2);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  // `voxgrasp train` on a small config with this test's data and output folder.
  std::string train_args(const std::string& model, const std::string& extra = "") const {
    std::string data = model == "autoencoder" ? path("rec.h5") : path("grasps.h5");
    std::string a = "train -q --config configs/train/small/" + model + ".yaml --set data=" + data + " --out " +
                    path("models") + " --set epochs=2";
    if (model == "gmm")
      a = "train -q --config configs/train/small/gmm.yaml --set data=" + data + " --out " + path("models");
    if (model == "classifier" || model == "mdn") a += " --set encoder=" + path("models/autoencoder.h5");
    return a + " " + extra;
  }
  std::string eval_args(const std::string& model) const {
    std::string data = model == "autoencoder" ? path("rec.h5") : path("grasps.h5");
    return "evaluate --config configs/train/small/" + model + ".yaml --set data=" + data +
           " --set out=" + path("models") +
           (model == "classifier" || model == "mdn" ? " --set encoder=" + path("models/autoencoder.h5") : "");
  }
  fs::path dir_;
};

TEST_F(TrainCli, TrainsAllFourModelsAndEvaluates) {
  for (const char* model : {"autoencoder", "classifier", "mdn", "gmm"}) {
    Result r = run_voxgrasp(train_args(model));
    ASSERT_EQ(r.exit_code, 0) << model << ":\n" << r.output;
    EXPECT_TRUE(fs::exists(path("models/" + std::string(model) + ".h5"))) << model;
    EXPECT_TRUE(fs::exists(path("models/" + std::string(model) + "/config.yaml"))) << model;
  }
  EXPECT_TRUE(fs::exists(path("models/classifier/curves.png")));

  Result r = run_voxgrasp(eval_args("classifier"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* row :
       {"Both", "Side", "Overhead", "accuracy", "precision", "recall", "F1", "expected calibration error"})
    EXPECT_TRUE(contains(r.output, row)) << row << " missing in:\n" << r.output;
  EXPECT_TRUE(contains(r.output, "test objects")) << r.output;
  EXPECT_TRUE(fs::exists(path("models/classifier/reliability.png")));
  std::printf("%s", r.output.c_str());  // the table, for whoever reads the test log

  r = run_voxgrasp(eval_args("classifier") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "\"table\": {\"Both\": {\"count\": ")) << r.output;
  EXPECT_TRUE(contains(r.output, "\"ece\": ")) << r.output;

  r = run_voxgrasp(eval_args("autoencoder"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "voxels: accuracy")) << r.output;
  EXPECT_TRUE(contains(r.output, "F1")) << r.output;
  for (const char* model : {"mdn", "gmm"}) {
    r = run_voxgrasp(eval_args(model) + " --json");
    ASSERT_EQ(r.exit_code, 0) << model << ":\n" << r.output;
    EXPECT_TRUE(contains(r.output, "\"mean_nll\": ")) << r.output;
  }
  // --model / --data form, every row.
  r = run_voxgrasp("evaluate --model " + path("models/gmm.h5") + " --data " + path("grasps.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "mean negative log-likelihood")) << r.output;
  EXPECT_TRUE(contains(r.output, "all rows")) << r.output;
}

// A grasp file of grasp vector version 1 (written before the version was recorded) given to a
// version-2 model: one error naming both versions and the conversion; after `upgrade-h5` the
// same file evaluates.
TEST_F(TrainCli, Version1DataIsRefusedUntilConverted) {
  Result r = run_voxgrasp(train_args("gmm"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  voxgrasp::GraspSetMeta meta;
  meta.hand = "allegro_right";
  meta.grasp_vector_version = 1;
  voxgrasp::write_grasp_set(path("v1.h5"), voxgrasp::test::make_toy_grasps(8, 30, 2), meta);
  const std::string eval = "evaluate --model " + path("models/gmm.h5") + " --data " + path("v1.h5");
  r = run_voxgrasp(eval);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "the data holds grasp vector version 1, the model takes version 2")) << r.output;
  EXPECT_TRUE(contains(r.output, "voxgrasp upgrade-h5")) << r.output;
  EXPECT_TRUE(contains(r.output, "voxgrasp: error: gmm: the data holds")) << r.output;
  r = run_voxgrasp("upgrade-h5 " + path("v1.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "grasp vector version 1 -> 2 (240 rows")) << r.output;
  EXPECT_TRUE(fs::exists(path("v1.h5.v1")));
  r = run_voxgrasp(eval);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_voxgrasp("upgrade-h5 " + path("v1.h5"));  // nothing left to do
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "already current")) << r.output;
}

TEST_F(TrainCli, EvaluateFlagsObjectsTheModelTrainedOn) {
  write_toy_grasps_with_identities(path("ided.h5"), {});
  Result r = run_voxgrasp("train -q --config configs/train/small/gmm.yaml --set data=" + path("ided.h5") + " --out " +
                          path("models"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string eval = "evaluate --model " + path("models/gmm.h5") + " --data " + path("ided.h5") + " --split " +
                           path("models/gmm/split.yaml");
  r = run_voxgrasp(eval + " --json");  // the test objects: held out, nothing flagged
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "\"training_objects\": 0")) << r.output;
  r = run_voxgrasp(eval + " --part train");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "evaluated objects are training or validation objects of this model")) << r.output;
  r = run_voxgrasp(eval + " --part train --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(contains(r.output, "\"training_objects\": 0")) << r.output;
}

TEST_F(TrainCli, EvaluatePrintsTheTablePerObjectSource) {
  std::vector<std::string> sources;
  for (int o = 0; o < 8; ++o) sources.push_back(o % 2 ? "scans" : "primitives");
  write_toy_grasps_with_identities(path("mixed.h5"), sources);
  ASSERT_EQ(run_voxgrasp(train_args("autoencoder")).exit_code, 0);
  Result r =
      run_voxgrasp("train -q --config configs/train/small/classifier.yaml --set data=" + path("mixed.h5") +
                   " --set encoder=" + path("models/autoencoder.h5") + " --out " + path("models") + " --set epochs=2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_voxgrasp("evaluate --model " + path("models/classifier.h5") + " --data " + path("mixed.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "source primitives: 120 grasps")) << r.output;
  EXPECT_TRUE(contains(r.output, "source scans: 120 grasps")) << r.output;
  r = run_voxgrasp("evaluate --model " + path("models/classifier.h5") + " --data " + path("mixed.h5") + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "\"sources\": {\"primitives\": {\"Both\": ")) << r.output;
  // The priors' NLL per source too.
  r = run_voxgrasp("train -q --config configs/train/small/gmm.yaml --set data=" + path("mixed.h5") + " --out " +
                   path("models"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_voxgrasp("evaluate --model " + path("models/gmm.h5") + " --data " + path("mixed.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "source primitives: mean negative log-likelihood ")) << r.output;
  EXPECT_TRUE(contains(r.output, "source scans: mean negative log-likelihood ")) << r.output;
}

// source_repeats lists the training rows of a source several times (and says so in log.txt); a
// source the data does not record is one error naming the recorded ones.
TEST_F(TrainCli, SourceRepeatsWeightTheRowsOfASource) {
  std::vector<std::string> sources;
  for (int o = 0; o < 8; ++o) sources.push_back(o % 2 ? "scans" : "primitives");
  write_toy_grasps_with_identities(path("mixed.h5"), sources);
  ASSERT_EQ(run_voxgrasp(train_args("autoencoder")).exit_code, 0);
  const std::string train = "train -q --config configs/train/small/classifier.yaml --set data=" + path("mixed.h5") +
                            " --set encoder=" + path("models/autoencoder.h5") + " --set epochs=1 --out ";
  Result r = run_voxgrasp(train + path("models") + " --set source_repeats.scans=3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream log(path("models/classifier/log.txt"));
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  // Per source: 4 objects of 30 rows, 1 test and 1 validation object, so 2 x 30 training rows.
  EXPECT_TRUE(contains(text, "source_repeats: scans x3 (120 training rows listed as 240)")) << text;
  const size_t first = text.find("source_repeats:");
  EXPECT_EQ(text.find("source_repeats:", first + 1), std::string::npos) << "one process loads its data once:\n" << text;
  r = run_voxgrasp(train + path("models2") + " --set source_repeats.ycb=2");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(
      contains(r.output, "source_repeats names source 'ycb', but the data records the sources primitives, scans"))
      << r.output;
  r = run_voxgrasp(train + path("models3") + " --set source_repeats.scans=0");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "key 'source_repeats.scans' is 0, must be >= 1")) << r.output;
}

TEST_F(TrainCli, SigintStopsSavesAndResumeCompletes) {
  ASSERT_EQ(run_voxgrasp(train_args("autoencoder")).exit_code, 0);
  // A long classifier run: interrupt it once its first checkpoint exists.
  const std::string log = path("int.log");
  const std::string cmd = "cd " + std::string(VOXGRASP_SOURCE_DIR) + " && exec " + std::string(VOXGRASP_BIN_DIR) +
                          "/voxgrasp " + train_args("classifier", "--set epochs=100000 --set batch_size=4") + " > " +
                          log + " 2>&1";
  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const fs::path last = path("models/classifier/checkpoints/last.h5");
  for (int i = 0; i < 600 && !fs::exists(last); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ASSERT_TRUE(fs::exists(last)) << "no checkpoint after 60 s";
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  std::ifstream in(log);
  std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status)) << out;
  EXPECT_EQ(WEXITSTATUS(status), 130) << out;
  EXPECT_TRUE(contains(out, "interrupted; resume with --resume")) << out;
  EXPECT_FALSE(fs::exists(path("models/classifier.h5")));
  // Resume with a shorter run so it finishes: the loop position is kept, the epoch count is the config's.
  Result r = run_voxgrasp(train_args("classifier", "--set epochs=3 --set batch_size=4 --resume"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("models/classifier.h5"))) << r.output;
}

// `member: 2` trains an ensemble's second classifier beside the first (classifier_2.h5, with
// AdamW here); `evaluate --ensemble` scores the pair's mean logit; a member that is not a
// classifier, or an mdn member, is one error.
TEST_F(TrainCli, EnsembleMemberTrainsAndEvaluates) {
  ASSERT_EQ(run_voxgrasp(train_args("autoencoder")).exit_code, 0);
  ASSERT_EQ(run_voxgrasp(train_args("classifier")).exit_code, 0);
  Result r = run_voxgrasp(
      train_args("classifier", "--set member=2 --set optimizer.weight_decay=0.01 --set optimizer.decoupled=true"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(path("models/classifier_2.h5")));
  EXPECT_TRUE(fs::exists(path("models/classifier_2/split.yaml")));
  const std::string eval = "evaluate --model " + path("models/classifier.h5") + " --data " + path("grasps.h5") +
                           " --split " + path("models/classifier/split.yaml");
  r = run_voxgrasp(eval + " --ensemble " + path("models/classifier_2.h5"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "(ensemble of 2: the mean logit)")) << r.output;
  // The member's own table through its config.
  r = run_voxgrasp(eval_args("classifier") + " --set member=2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "classifier_2.h5")) << r.output;

  ASSERT_EQ(run_voxgrasp(train_args("gmm")).exit_code, 0);
  r = run_voxgrasp(eval + " --ensemble " + path("models/gmm.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "is a 'gmm' checkpoint, expected 'classifier'")) << r.output;
  r = run_voxgrasp(train_args("mdn", "--set member=2"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "member")) << r.output;
  r = run_voxgrasp(train_args("classifier", "--set member=3 --set optimizer.type=sgd --set optimizer.decoupled=true"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "optimizer.decoupled (AdamW) needs type adam")) << r.output;
}

TEST_F(TrainCli, BadInputGivesOneErrorLine) {
  Result r =
      run_voxgrasp("train --config configs/train/small/gmm.yaml --set data=" + path("none.h5") + " --out " + path("m"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "voxgrasp: error: ") && contains(r.output, "none.h5") &&
              contains(r.output, "no such file"))
      << r.output;

  r = run_voxgrasp("train --config configs/train/small/gmm.yaml --set data=" + path("rec.h5") + " --out " + path("m"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "has no dataset 'voxels'")) << r.output;

  r = run_voxgrasp("train --config configs/train/small/gmm.yaml --set model=resnet --out " + path("m"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "key 'model' is 'resnet'")) << r.output;

  r = run_voxgrasp("train --config configs/train/small/classifier.yaml --set optimizer.betta1=0.8 --out " + path("m"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "optimizer.betta1")) << r.output;

  r = run_voxgrasp("train --config configs/train/small/classifier.yaml --set epochs=many --out " + path("m"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "'epochs'") && contains(r.output, "integer")) << r.output;

  ASSERT_EQ(run_voxgrasp(train_args("gmm")).exit_code, 0);
  r = run_voxgrasp(train_args("classifier", "--set encoder=" + path("models/gmm.h5")));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "is a 'gmm' checkpoint, expected 'autoencoder'")) << r.output;

  r = run_voxgrasp("evaluate --model " + path("models/gmm.h5") + " --data " + path("rec.h5"));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.output, "has no dataset 'voxels'")) << r.output;
}

}  // namespace
