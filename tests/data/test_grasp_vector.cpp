// Grasp vector version 2 (DESIGN.md): canonical palm rotations from the hand YAML, nominal grasps
// near zero angles, version-1 vectors, JSON files and grasp files converted keeping every pose.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "core/random.h"
#include "data/datagen/grasp_vector_conversion.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "data/io/grasp_dataset.h"
#include "tests/data/hand_files.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

using test::kHandYaml;
using test::kUrdf;
using test::slurp;

// The shipped hand YAML with its grasp_vector map replaced by `grasp_vector` (YAML lines).
std::string hand_yaml_with(const std::string& grasp_vector) {
  std::string yaml = slurp(kHandYaml);
  const auto begin = yaml.find("grasp_vector:");
  const auto end = yaml.find("\n\n", begin);
  EXPECT_NE(begin, std::string::npos);
  return yaml.substr(0, begin) + grasp_vector + yaml.substr(end);
}

Eigen::VectorXd random_theta(Rng& rng) {
  Eigen::VectorXd t(14);
  for (int i = 0; i < 14; ++i) t[i] = rng.uniform(-1.0, 1.0);
  return t;
}

TEST(GraspVector, CanonicalRotationsTurnThePalmAsTheHandYamlSays) {
  auto hand = HandModel::load(kHandYaml);
  EXPECT_EQ(hand->grasp_vector_version(), 2);
  const PalmFrame& palm = hand->palm();
  const Eigen::Matrix3d& side = hand->canonical_rotation(GraspType::kSide);
  const Eigen::Matrix3d& over = hand->canonical_rotation(GraspType::kOverhead);
  for (const Eigen::Matrix3d* c : {&side, &over}) {
    EXPECT_LT((c->transpose() * *c - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_NEAR(c->determinant(), 1.0, 1e-12);
  }
  EXPECT_LT((side * palm.normal - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);  // towards the object, along −x
  EXPECT_LT((side * palm.fingers - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);  // fingers up
  EXPECT_LT((over * palm.normal - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);  // straight down
  EXPECT_LT((over * palm.thumb - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

// Version 1 put every overhead grasp at pitch ±π/2 (its singularity); version 2 keeps the
// heuristic planner's side and overhead grasps, on every face, near pitch 0: the turn about the
// object's vertical is yaw (side) or roll (overhead); thumb-down side grasps sit at roll −π/2.
TEST(GraspVector, NominalGraspsSitAwayFromTheSingularity) {
  auto hand = HandModel::load(kHandYaml);
  HeuristicPlanner planner(hand, load_heuristic_planner_options(kHandYaml, *hand));  // thumb down
  Rng rng(3);
  const Eigen::Vector3d size(0.08, 0.06, 0.14);
  for (int type = 0; type < 2; ++type) {
    double max_abs_pitch = 0.0, min_abs_v1_pitch = 10.0, max_side_roll_error = 0.0;
    for (int i = 0; i < 200; ++i) {
      const PlannedGrasp g = planner.sample(size, rng, type);
      max_abs_pitch = std::max(max_abs_pitch, std::abs(g.theta[4]));
      if (type == 0) max_side_roll_error = std::max(max_side_roll_error, std::abs(g.theta[3] + M_PI / 2));
      const Eigen::Matrix3d R = planner.to_config(g).object_from_palm.linear();
      min_abs_v1_pitch = std::min(min_abs_v1_pitch, std::abs(rpy_from_rotation(R)[1]));
    }
    // orientation_noise is 0.2 rad per rotation-vector component: at most 0.35 rad in all.
    EXPECT_LT(max_abs_pitch, 0.4) << "type " << type;
    EXPECT_LT(max_side_roll_error, 0.4) << "type " << type;
    if (type == 1) EXPECT_GT(min_abs_v1_pitch, M_PI / 2 - 0.4) << "version 1 overhead pitch";
  }
}

TEST(GraspVector, ConvertingVersion1KeepsThePose) {
  auto hand = HandModel::load(kHandYaml);
  Rng rng(5);
  const GraspVectorConvention v1;
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd theta1 = random_theta(rng);
    const GraspType type = i % 2 ? GraspType::kOverhead : GraspType::kSide;
    const Eigen::VectorXd theta2 = convert_grasp_vector(theta1, type, v1, hand->grasp_vector());
    const GraspConfig g = grasp_from_vector(*hand, theta2, type);
    EXPECT_LT((g.object_from_palm.linear() - rotation_from_rpy(theta1[3], theta1[4], theta1[5])).norm(), 1e-9);
    EXPECT_EQ(theta2.head<3>(), theta1.head<3>());
    EXPECT_EQ(theta2.tail<8>(), theta1.tail<8>());
    // And back.
    EXPECT_LT((convert_grasp_vector(theta2, type, hand->grasp_vector(), v1) - theta1).norm(), 1e-9);
  }
}

TEST(GraspVector, JsonRecordsTheVersionAndVersion1FilesAreConverted) {
  auto hand = HandModel::load(kHandYaml);
  Eigen::VectorXd theta(14);
  theta << 0.05, -0.02, 0.11, 0.3, -0.7, 2.5, 0.1, 0.2, -0.1, 0.3, 0.0, 0.5, 1.0, 0.4;
  const GraspRecord r = make_grasp_record(*hand, grasp_from_vector(*hand, theta, GraspType::kOverhead));
  const std::string json = grasp_record_to_json(*hand, r);
  EXPECT_NE(json.find("\"grasp_vector_version\": 2"), std::string::npos) << json;
  EXPECT_NE(json.find("\"canonical_rotation\": ["), std::string::npos) << json;
  // A file from before the version was written: its config holds version-1 angles.
  std::ostringstream old;
  old << R"({"hand": "allegro_right", "type": 1, "config": [)";
  for (int i = 0; i < 14; ++i) old << (i ? ", " : "") << theta[i];
  old << "]}";
  const GraspRecord back = grasp_record_from_json(old.str(), *hand, "old.json");
  const GraspConfig g = record_to_grasp(*hand, back);
  EXPECT_LT((g.object_from_palm.linear() - rotation_from_rpy(theta[3], theta[4], theta[5])).norm(), 1e-9);
  std::string v3 = json;
  v3.replace(v3.find("\"grasp_vector_version\": 2"), 25, "\"grasp_vector_version\": 3");
  EXPECT_NE(test::error_message_of([&] { grasp_record_from_json(v3, *hand, "v3.json"); }).find("expected 1 or 2"),
            std::string::npos);
}

TEST(GraspVector, CanonicalRotationsTextRoundTrips) {
  auto hand = HandModel::load(kHandYaml);
  const std::string text = canonical_rotations_text(hand->grasp_vector());
  const GraspVectorConvention back = grasp_vector_convention_from_text(2, text, "F.h5");
  for (int t = 0; t < 2; ++t) EXPECT_LT((back.canonical[t] - hand->grasp_vector().canonical[t]).norm(), 1e-15);
  EXPECT_EQ(canonical_rotations_text(GraspVectorConvention{}), "");
  EXPECT_NE(test::error_message_of([] { grasp_vector_convention_from_text(2, "side: [1, 0]", "F.h5"); }).find("F.h5"),
            std::string::npos);
  EXPECT_NE(test::error_message_of([] {
              grasp_vector_convention_from_text(2, "side: [1,0,0,0,1,0,0,0,2], overhead: [1,0,0,0,1,0,0,0,1]", "F.h5");
            }).find("not a rotation"),
            std::string::npos);
}

TEST(GraspVector, HandYamlErrorsNameTheKey) {
  const std::string urdf = slurp(kUrdf);
  auto message = [&](const std::string& gv) {
    return test::error_message_of([&] { HandModel::from_strings(urdf, hand_yaml_with(gv), "hand.yaml"); });
  };
  EXPECT_NE(message("grasp_vector:\n  version: 3").find("grasp_vector.version is 3"), std::string::npos);
  EXPECT_NE(message("grasp_vector:\n  version: 2\n  side: {normal: [-1, 0, 0], thumb: [0, 0, -1]}")
                .find("grasp_vector.overhead"),
            std::string::npos);
  EXPECT_NE(message("grasp_vector:\n  version: 2\n  side: {normal: [-1, 0, 0], thumb: [1, 0, 0]}\n"
                    "  overhead: {normal: [0, 0, -1], thumb: [0, 1, 0]}")
                .find("must not be parallel"),
            std::string::npos);
  EXPECT_NE(message("grasp_vector:\n  version: 2\n  sides: {}").find("unknown key 'grasp_vector.sides'"),
            std::string::npos);
  // Without the map: version 1, identity rotations.
  auto v1 = HandModel::from_strings(urdf, hand_yaml_with("# none"), "hand.yaml");
  EXPECT_EQ(v1->grasp_vector_version(), 1);
  EXPECT_EQ(v1->canonical_rotation(GraspType::kOverhead), Eigen::Matrix3d::Identity());
}

TEST(GraspVector, Version1GraspFilesConvertRowByRow) {
  auto hand = HandModel::load(kHandYaml);
  const std::string dir = ::testing::TempDir() + "grasp_vector_conversion";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  GraspSet set;
  set.grid = 4;
  set.rows = 6;
  set.voxels.assign(6 * 64, 1);
  set.size.assign(18, 0.1f);
  Rng rng(9);
  for (int r = 0; r < 6; ++r) {
    const Eigen::VectorXd t = random_theta(rng);
    for (int d = 0; d < 14; ++d) set.config.push_back(static_cast<float>(t[d]));
  }
  set.label = {1, 0, 1, 0, 1, 0};
  set.type = {0, 1, 1, 0, 1, 0};
  set.quality.assign(6, 0.0f);
  set.object = {0, 0, 1, 1, 2, 2};
  set.scene = {0, 0, 1, 1, 2, 2};
  GraspSetMeta meta;
  meta.object_names = {"a", "b", "c"};
  meta.hand = hand->name();
  meta.grasp_vector_version = 1;
  write_grasp_set(dir + "/v1.h5", set, meta);
  ASSERT_TRUE(is_version_1_grasp_file(dir + "/v1.h5"));
  EXPECT_EQ(read_grasp_set(dir + "/v1.h5").grasp_vector_version, 1);
  EXPECT_EQ(convert_grasp_file_version(dir + "/v1.h5", dir + "/v2.h5", *hand), 6);
  EXPECT_FALSE(is_version_1_grasp_file(dir + "/v2.h5"));
  const GraspSet out = read_grasp_set(dir + "/v2.h5");
  const GraspSetMeta out_meta = read_grasp_set_meta(dir + "/v2.h5");
  EXPECT_EQ(out.grasp_vector_version, 2);
  EXPECT_EQ(out_meta.canonical_rotations, canonical_rotations_text(hand->grasp_vector()));
  EXPECT_EQ(out.label, set.label);
  EXPECT_EQ(out.voxels, set.voxels);
  for (int r = 0; r < 6; ++r) {
    const float* a = set.config.data() + r * 14;
    const float* b = out.config.data() + r * 14;
    const GraspConfig g =
        grasp_from_vector(*hand, Eigen::Map<const Eigen::VectorXf>(b, 14).cast<double>(), GraspType(set.type[r]));
    EXPECT_LT((g.object_from_palm.linear() - rotation_from_rpy(a[3], a[4], a[5])).norm(), 1e-5) << "row " << r;
    EXPECT_EQ(a[0], b[0]);
    EXPECT_EQ(a[13], b[13]);
  }
  EXPECT_NE(test::error_message_of([&] {
              convert_grasp_file_version(dir + "/v2.h5", dir + "/v3.h5", *hand);
            }).find("holds grasp vector version 2"),
            std::string::npos);
}

}  // namespace
}  // namespace voxgrasp
