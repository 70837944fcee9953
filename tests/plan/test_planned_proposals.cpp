// The planner as a source of training grasps (plan/planned_proposals.h) on small random-weight
// models: the count and the side / overhead split asked for, grasp vectors of the hand's size,
// the same proposals for the same view and seed (also from two threads at once, which share the
// pool of models), others for another seed, and one clear error for a models folder without
// the prior.
#include "plan/planned_proposals.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "core/random.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/view_pipeline.h"
#include "data/geometry/primitives.h"
#include "tests/expect_error.h"
#include "tests/plan/random_models.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

const std::string kHandYaml = std::string(VOXGRASP_SOURCE_DIR) + "/configs/hands/allegro.yaml";

class PlannedProposalsTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("voxgrasp_planned_proposals_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    test::write_random_plan_models(dir_ / "models");
    PrimitiveOptions prim;
    prim.max_extent = 0.12;
    const std::vector<std::string> meshes = write_primitive_set((dir_ / "objects").string(), 1, 21, prim);
    objects_ = new std::vector<SceneObject>(
        load_scene_objects(meshes, {1.0}, RenderOptions{}, SceneSamplerOptions{}, /*with_sim=*/false, 0, 1, "test"));
    Rng rng = Rng::stream(3, 0);
    view_ = new View(make_view((*objects_)[0], SensorNoiseOptions{}, PerceptionOptions{}, rng));
    hand_ = HandModel::load(kHandYaml);
  }
  static void TearDownTestSuite() {
    delete view_;
    delete objects_;
    fs::remove_all(dir_);
  }
  static PlannedProposals proposer(int sets = 1) {
    PlannerOptions po;
    po.lbfgsb.max_iterations = 20;
    return PlannedProposals(hand_, (dir_ / "models").string(), PriorKind::kMdn,
                            load_heuristic_planner_options(kHandYaml, *hand_), po, sets);
  }

  static inline fs::path dir_;
  static inline std::vector<SceneObject>* objects_ = nullptr;
  static inline View* view_ = nullptr;
  static inline std::shared_ptr<const HandModel> hand_;
};

bool same(const std::vector<PlannedGrasp>& a, const std::vector<PlannedGrasp>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].type != b[i].type || a[i].theta != b[i].theta) return false;
  return true;
}

TEST_F(PlannedProposalsTest, GivesTheCountAskedForHalfSideHalfOverhead) {
  ASSERT_TRUE(static_cast<bool>(*view_)) << view_->skip_reason;
  const PlannedProposals p = proposer();
  const std::vector<PlannedGrasp> g = p.propose(*view_, 5, 11);
  ASSERT_EQ(g.size(), 5u);
  int side = 0;
  for (const PlannedGrasp& x : g) {
    EXPECT_EQ(x.theta.size(), hand_->grasp_dims());
    EXPECT_TRUE(x.theta.allFinite());
    side += x.type == GraspType::kSide;
  }
  EXPECT_EQ(side, 3);  // side takes the odd one
  EXPECT_TRUE(p.propose(*view_, 0, 11).empty());
}

TEST_F(PlannedProposalsTest, DependsOnTheViewAndTheSeedOnly) {
  ASSERT_TRUE(static_cast<bool>(*view_)) << view_->skip_reason;
  const PlannedProposals p = proposer(2);
  EXPECT_EQ(p.pooled(), 2);  // loaded up front, one per thread
  const std::vector<PlannedGrasp> a = p.propose(*view_, 4, 11);
  EXPECT_TRUE(same(a, p.propose(*view_, 4, 11)));
  EXPECT_FALSE(same(a, p.propose(*view_, 4, 12)));
  // A set that planned another view first gives the same proposals as a fresh proposer's.
  View other = *view_;
  other.partial.cells.assign(other.partial.cells.size(), 0);
  other.partial.cells[other.partial.cells.size() / 2] = 1;
  p.propose(other, 4, 11);
  EXPECT_TRUE(same(proposer().propose(*view_, 4, 11), p.propose(*view_, 4, 11)));
  // Two threads at once: each takes its own set of models from the pool.
  std::vector<PlannedGrasp> t1, t2;
  std::thread x([&] { t1 = p.propose(*view_, 4, 11); });
  std::thread y([&] { t2 = p.propose(*view_, 4, 11); });
  x.join();
  y.join();
  EXPECT_TRUE(same(a, t1));
  EXPECT_TRUE(same(a, t2));
}

// Planning that throws (settings the planner refuses): the error reaches the caller and the set
// of models goes back to the pool.
TEST_F(PlannedProposalsTest, AFailedCallGivesItsModelsBack) {
  PlannerOptions po;
  po.start_draws = 0;
  const PlannedProposals p(hand_, (dir_ / "models").string(), PriorKind::kMdn,
                           load_heuristic_planner_options(kHandYaml, *hand_), po, 1);
  test::expect_error([&] { p.propose(*view_, 2, 1); }, "planner: start_draws is 0");
  EXPECT_EQ(p.pooled(), 1);
}

TEST_F(PlannedProposalsTest, AModelsFolderWithoutThePriorIsOneClearError) {
  const fs::path bare = dir_ / "bare";
  fs::create_directories(bare);
  fs::copy_file(dir_ / "models" / "classifier.h5", bare / "classifier.h5", fs::copy_options::overwrite_existing);
  test::expect_error(
      [&] {
        PlannedProposals(hand_, bare.string(), PriorKind::kMdn, load_heuristic_planner_options(kHandYaml, *hand_),
                         PlannerOptions{});
      },
      "mdn.h5 is missing");
}

}  // namespace
}  // namespace voxgrasp
