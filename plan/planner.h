// Multi-start MAP grasp planning (DESIGN.md "Inference"): each start draws θ0 from the prior's
// side or overhead component (the uniform prior: from the heuristic planner, and its support
// ±0.05 m / ±0.05π rad around θ0 narrows the bounds), minimises
// −log σ(logit(θ, z)) − λ log p(θ | z) with L-BFGS-B inside the planning bounds (plan/bounds.h),
// and the best posterior (lowest cost) is kept. A result whose preshape penetrates the perceived
// object or the table (data/hand_collision against a PerceivedScene) is replaced by a fresh start,
// at most max_replacements times in all (with collision_barrier, below, starts are drawn
// collision-free and stay so, and replacements are rare). Starts run in parallel (OpenMP), one objective each;
// results do not depend on the thread count (start i uses Rng::stream(seed, i)).
//
//   PlannerOptions opt;  opt.type = GraspType::kOverhead;
//   PerceivedScene scene(voxels, size, table_in_object_frame);
//   PlanSummary s = plan_grasp(*hand, net, prior, features, size, &scene, opt);
//   if (s) use(s.theta);  else spdlog::warn("{}", s.str());
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "data/geometry/voxel_grid.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_collision.h"
#include "data/hand/hand_model.h"
#include "nn/grasp_net.h"
#include "plan/bounds.h"
#include "plan/lbfgsb.h"
#include "plan/objective.h"
#include "plan/priors.h"

namespace voxgrasp {

// What stands for the object in the planner's collision test (the true mesh is unknown).
//   kBox:    the solid perceived box [-size/2, size/2] (object frame). It covers the side of the
//            object the camera did not see; measured in `voxgrasp benchmark` (docs/
//            planning_benchmark.md), plans checked against the partial grid alone penetrated
//            the hidden side of the true object in most trials.
//   kVoxels: the exposed faces of the filled cells of the partial voxel grid (the visible side).
enum class PerceivedGeometry { kBox, kVoxels };
const char* perceived_geometry_name(PerceivedGeometry g);                // "box", "voxels"
PerceivedGeometry perceived_geometry_from_string(const std::string& s);  // throws listing the names

struct PerceivedSceneOptions {
  PerceivedGeometry geometry = PerceivedGeometry::kBox;
  // Metres every hand shape must stay above the perceived table. The simulator tolerates 1 mm of
  // penetration of the true table and the fitted plane is off by a few millimetres; without a
  // margin the optimiser settles the thumb on the perceived plane, below the true one
  // (docs/planning_benchmark.md).
  double table_clearance = 0.005;
  // kBox: metres the box grows on its four sides and its top (the bottom stays on the table). The
  // true object passes the perceived box's hidden face by a median 4.6 mm and its sides by up to
  // 2.6 cm (90th percentile, docs/perception.md); measured effect on planning in
  // docs/planning_benchmark.md ("Box margin"). 0 by default.
  double box_margin = 0.0;
  bool IsValid(std::string* why) const;
};

struct PlannerOptions {
  int starts = 4;            // parallel starts
  int max_replacements = 5;  // colliding results replaced by new starts, in all
  GraspType type = GraspType::kSide;
  ObjectiveOptions objective;  // λ
  BoundsOptions bounds;
  LbfgsbOptions lbfgsb = default_lbfgsb();
  bool check_collisions = true;  // needs a PerceivedScene
  // With collision checks: every start is drawn again (up to start_draws times) until its preshape
  // is collision-free, and the optimiser sees +inf cost wherever the preshape penetrates the
  // perceived geometry, so its line search backs off and every iterate stays collision-free
  // (a barrier). A start with no collision-free draw is optimised without the barrier. Off: only
  // the final result is checked (the paper's protocol of replacements).
  bool collision_barrier = true;
  int start_draws = 20;
  // A drawn start whose only collision is with the table is lifted along the perceived table's
  // normal, 1 mm at a time and at most start_lift metres (within the bounds), until the collision
  // test passes (scene.table_clearance above the table, less collision_tolerance); a lifted start
  // that is then free is kept. The heuristic's pinches of low objects (the uniform prior's starts)
  // sit 1.5 mm above the table, under what the planner keeps. 0: no lift (such a draw collides).
  double start_lift = 0.01;
  // L-BFGS-B works on θ divided entrywise by the classifier's θ standard deviations (its
  // config.input.std buffer: the training rows' spread; ones without standardised inputs), so a
  // step of 1 is a typical spread in every entry: palm position (cm) and angles (0.1 rad) alike.
  bool scale_variables = true;
  PerceivedSceneOptions scene;         // for callers that build the PerceivedScene
  double collision_tolerance = 0.002;  // metres of penetration tolerated
  std::uint64_t seed = 0;
  int threads = 0;  // 0: OpenMP's default

  static LbfgsbOptions default_lbfgsb() {
    LbfgsbOptions o;
    o.max_iterations = 100;
    o.max_evaluations = 250;
    o.pgtol = 1e-5;
    o.ftol = 1e-9;
    return o;
  }
  bool IsValid(std::string* why) const;
  void validate() const;
};

// The perceived geometry a preshape must not penetrate, in the object frame (metres): the object
// as `geometry` says, and the table plane.
class PerceivedScene {
 public:
  // voxels: the object's partial grid; size: its extent (the grid mapping); table: the table plane
  // in the object frame.
  PerceivedScene(const VoxelGrid& voxels, const Eigen::Vector3d& size, const TablePlane& table,
                 const PerceivedSceneOptions& options = {});
  // The table at z = −size.z / 2 (an object resting on it, DESIGN.md object frame).
  PerceivedScene(const VoxelGrid& voxels, const Eigen::Vector3d& size, const PerceivedSceneOptions& options = {});

  // The first colliding link of the hand at preshape θ of a grasp of `type` (palm pose in the
  // object frame).
  HandCollision collision(const HandModel& hand, const Eigen::VectorXd& theta, GraspType type, double tolerance,
                          HandWorkspace* ws) const;
  const TablePlane& table() const { return table_; }  // as given (without the clearance)
  int triangles() const { return mesh_ ? mesh_->num_triangles() : 0; }

 private:
  std::shared_ptr<const CollisionMesh> mesh_;  // null for an empty grid
  TablePlane table_;
  TablePlane keep_above_;  // the table raised by options.table_clearance: the collision test's plane
};

// One start.
struct PlanStart {
  int index = 0;                  // start number (Rng stream)
  Eigen::VectorXd theta0, theta;  // initial (projected into the bounds) and optimised, [D]
  double initial_probability = 0.0, probability = 0.0;
  double initial_cost = 0.0, cost = 0.0;
  double initial_prior_log_density = 0.0, prior_log_density = 0.0;  // log p(θ | z) at theta0, theta
  int iterations = 0, evaluations = 0;
  LbfgsbStatus status = LbfgsbStatus::kInvalidInput;
  HandCollision collision;  // of theta's preshape (none when not checked)
  bool inside_bounds = true;
};

enum class PlanStatus {
  kSuccess,    // a collision-free optimum
  kCollision,  // every start (replacements included) collided; the best is returned anyway
  kFailed,     // no start produced a finite cost
};
const char* to_string(PlanStatus status);

struct PlanSummary {
  PlanStatus status = PlanStatus::kFailed;
  GraspType type = GraspType::kSide;
  Eigen::VectorXd theta;             // the plan, [D], object frame
  Eigen::VectorXd initial_theta;     // its start
  double initial_probability = 0.0;  // p(y=1 | θ0, z) of the chosen start
  double success_probability = 0.0;  // p(y=1 | θ, z)
  double prior_log_density = 0.0;    // log p(θ | z)
  double initial_cost = 0.0, cost = 0.0;
  int iterations = 0;        // of the chosen start
  int total_iterations = 0;  // all starts
  int evaluations = 0;       // objective calls, all starts
  int starts_run = 0;
  int replacements = 0;
  double seconds = 0.0;
  GraspBounds bounds;             // the planning box (before the uniform prior's narrowing)
  std::vector<PlanStart> starts;  // every start, in start order
  int chosen = -1;                // index into starts of the kept start (-1: failed)
  std::string message;

  explicit operator bool() const { return status == PlanStatus::kSuccess; }
  std::string str() const;
};

// Plans for one object. `features` [1, latent] (encoder output) and `size` (metres) describe it;
// prior.set_object() is called here. `scene` may be null when options.check_collisions is false.
// The net is put in eval mode and frozen. `others`: further classifiers on the same encoder
// features, an ensemble with `net` whose logit is the members' mean (plan/objective.h).
PlanSummary plan_grasp(const HandModel& hand, GraspSuccessNet<float>& net, GraspPrior<float>& prior,
                       const Tensor<float>& features, const Eigen::Vector3d& size, const PerceivedScene* scene,
                       const PlannerOptions& options = {}, const std::vector<GraspSuccessNet<float>*>& others = {});

}  // namespace voxgrasp
