// The training-object check of `benchmark` (tools/training_objects.h): an object of a model's
// train or validation split is refused by its SHA-256 and scale wherever its file lies; a test
// split object is allowed; the same file at another scale is only noted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/sha256.h"
#include "data/geometry/primitives.h"
#include "data/io/grasp_dataset.h"
#include "data/io/reconstruction_dataset.h"
#include "tests/expect_error.h"
#include "tools/training_objects.h"

namespace voxgrasp::tools {
namespace {

namespace fs = std::filesystem;

class TrainingObjects : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::path(::testing::TempDir()) / ("vg_training_objects_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "models" / "classifier");
    PrimitiveOptions prim;
    prim.max_extent = 0.12;
    meshes = write_primitive_set((dir / "data" / "primitives").string(), 3, 5, prim);
    // A grasp file of three objects, identities recorded; the classifier trained on object 0,
    // validated on 1, tested on 2.
    GraspSetMeta meta;
    meta.object_names = meshes;
    for (const std::string& m : meshes) {
      meta.object_sha256.push_back(sha256_file_hex(m));
      meta.object_scale.push_back(1.0);
    }
    data = (dir / "data" / "grasps.h5").string();
    GraspSet empty;
    write_grasp_set(data, empty, meta);
    std::ofstream(dir / "models" / "classifier" / "config.yaml") << "data: " << data << "\n";
    std::ofstream(dir / "models" / "classifier" / "split.yaml")
        << "train_objects: [0]\nval_objects: [1]\ntest_objects: [2]\n";
    fs::create_directories(dir / "elsewhere");
    for (int i = 0; i < 3; ++i) fs::copy_file(meshes[i], dir / "elsewhere" / ("copy" + std::to_string(i) + ".obj"));
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string copy(int i) const { return (dir / "elsewhere" / ("copy" + std::to_string(i) + ".obj")).string(); }
  std::string models() const { return (dir / "models").string(); }

  fs::path dir;
  std::vector<std::string> meshes;
  std::string data;
};

TEST_F(TrainingObjects, ATrainingObjectIsRefusedWhereverItsFileLies) {
  test::expect_error([&] { check_not_training_objects({copy(0)}, 1.0, models(), "benchmark"); },
                     "benchmark: object " + copy(0) + " is training object 0 (" + meshes[0] + ") of " + data +
                         ", the classifier's train split (same SHA-256, scale 1)");
  test::expect_error(
      [&] {
        check_not_training_objects({copy(2), copy(1)}, 1.0, models(), "benchmark");
      },
      "the classifier's validation split");
}

// objects.training_objects: skip keeps the held-out objects in order and refuses an empty rest.
TEST_F(TrainingObjects, SkippingLeavesTheTestSplitObjects) {
  EXPECT_EQ(without_training_objects({copy(0), copy(2), copy(1)}, 1.0, models(), "benchmark"),
            std::vector<std::string>{copy(2)});
  EXPECT_EQ(without_training_objects({copy(0), copy(2)}, 0.5, models(), "benchmark").size(), 2u);  // other scale
  test::expect_error(
      [&] {
        without_training_objects({copy(0), copy(1)}, 1.0, models(), "benchmark");
      },
      "benchmark: every one of the 2 objects is a training or validation object");
}

// objects.training_objects: only keeps just the training and validation objects, in order.
TEST_F(TrainingObjects, OnlyKeepsTheTrainingAndValidationObjects) {
  EXPECT_EQ(only_training_objects({copy(2), copy(1), copy(0)}, 1.0, models(), "benchmark"),
            (std::vector<std::string>{copy(1), copy(0)}));
  test::expect_error([&] { only_training_objects({copy(2)}, 1.0, models(), "benchmark"); },
                     "benchmark: none of the 1 objects is a training or validation object");
  test::expect_error(
      [&] {
        only_training_objects({copy(0)}, 0.5, models(), "benchmark");  // another scale is another object
      },
      "none of the 1 objects");
}

// datagen grasps' proposals: only the classifier's train split, by SHA-256 and scale; a classifier
// whose run folder records no identities is refused.
TEST_F(TrainingObjects, ProposalsMarkOnlyTheClassifiersTrainSplit) {
  EXPECT_EQ(classifier_train_objects({copy(2), copy(0), copy(1), copy(0)}, {1.0, 1.0, 1.0, 0.5}, models(), "proposals"),
            (std::vector<std::uint8_t>{0, 1, 0, 0}));
  fs::remove(dir / "models" / "classifier" / "config.yaml");
  test::expect_error([&] { classifier_train_objects({copy(0)}, {1.0}, models(), "proposals"); },
                     "proposals: the classifier in " + models() + " records no object identities");
  // Without split.yaml every object would read as training: refused.
  std::ofstream(dir / "models" / "classifier" / "config.yaml") << "data: " << data << "\n";
  fs::remove(dir / "models" / "classifier" / "split.yaml");
  test::expect_error([&] { classifier_train_objects({copy(2)}, {1.0}, models(), "proposals"); },
                     "proposals: cannot tell the classifier's training objects without its split: ");
}

TEST_F(TrainingObjects, TestSplitObjectsAndOtherScalesPass) {
  EXPECT_NO_THROW(check_not_training_objects({copy(2)}, 1.0, models(), "benchmark"));
  EXPECT_NO_THROW(check_not_training_objects({copy(0)}, 0.5, models(), "benchmark"));
}

TEST_F(TrainingObjects, DataWithoutIdentitiesFallsBackToTheFolderRule) {
  GraspSetMeta meta;
  meta.object_names = meshes;
  GraspSet empty;
  write_grasp_set(data, empty, meta);  // no object_sha256: written as before 2026-12-21
  test::expect_error([&] { check_not_training_objects({copy(2)}, 1.0, models(), "benchmark"); },
                     "is identical to training mesh");
  test::expect_error([&] { check_not_training_objects({meshes[2]}, 1.0, models(), "benchmark"); },
                     "is a training meshes folder of the models");
}

TEST_F(TrainingObjects, TheAutoencodersReconstructionObjectsCountToo) {
  // The classifier's data records nothing; the autoencoder's reconstruction file does.
  GraspSetMeta bare;
  bare.object_names = meshes;
  GraspSet empty;
  write_grasp_set(data, empty, bare);
  ReconstructionMeta meta;
  meta.object_names = {meshes[2]};
  meta.object_sha256 = {sha256_file_hex(meshes[2])};
  meta.object_scale = {1.0};
  const std::string recon = (dir / "recon.h5").string();
  { ReconstructionWriter w = ReconstructionWriter::create(recon, meta); }  // closed on scope exit
  fs::create_directories(dir / "models" / "autoencoder");
  std::ofstream(dir / "models" / "autoencoder" / "config.yaml") << "data: " << recon << "\n";
  std::ofstream(dir / "models" / "autoencoder" / "split.yaml")
      << "train_objects: [0]\nval_objects: []\ntest_objects: []\n";
  test::expect_error([&] { check_not_training_objects({copy(2)}, 1.0, models(), "benchmark"); },
                     "the autoencoder's train split");
}

}  // namespace
}  // namespace voxgrasp::tools
