// The planner of the Python module: models loaded once, then plans from numpy depth images
// (plan/plan_from_depth.h, the code of `voxgrasp plan`), with the GIL released while it runs.
// One Planner is used by one thread at a time (a second caller waits); give each thread its own
// Planner to plan in parallel.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "data/geometry/voxel_grid.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/perception.h"
#include "data/render/camera.h"
#include "plan/plan_from_depth.h"

namespace voxgrasp::python {

namespace py = pybind11;

// A perceived object: what voxgrasp.perceive returns and plan(object=...) takes.
struct Perception {
  PerceptionResult result;  // camera frame, metres
  VoxelGrid voxels;         // the partial 32³ grid in the object frame
  Camera camera;            // the camera of the image
};

// Perceives the object in `depth` (uint16 mm or float32 m, [height, width]) with the perception
// settings `settings` ("KEY=VALUE" as --set takes them, keys under perception.). Releases the GIL.
Perception perceive_depth(const py::array& depth, const Camera& camera, const std::vector<std::string>& settings);

struct PlanResult {
  std::shared_ptr<const HandModel> hand;
  DepthPlan plan;  // object frame θ, the poses, the joints, the perception it used
  // θ as plan.json holds it: the plan's grasp written back as a vector (Euler angles in their
  // canonical range; the same grasp as plan.summary.theta, the optimiser's vector).
  Eigen::VectorXd theta;
  Camera camera;
  PriorKind prior = PriorKind::kMdn;
  double call_seconds = 0.0;                       // the C++ planning call alone (no conversions)
  double call_started = 0.0, call_finished = 0.0;  // its start and end, seconds of time.monotonic()
};

class Planner {
 public:
  // models_dir as `voxgrasp plan --models`; hand_yaml a hand YAML; settings "KEY=VALUE" with the
  // keys of `voxgrasp plan --set` (plan.*, plan.seed, perception.*). Throws voxgrasp::Error with
  // the command line's messages (missing folder or file, unknown key).
  Planner(const std::string& models_dir, const std::string& hand_yaml, const std::vector<std::string>& settings);

  // Plans on `depth` or, when `object` is given, on that perceived object (depth may be None).
  // prior: mdn, gmm or uniform; grasp_type: side or overhead. Releases the GIL while planning.
  PlanResult plan(const py::object& depth, const Camera& camera, const std::string& prior,
                  const std::string& grasp_type, const Perception* object);

  const std::string& models_dir() const { return models_dir_; }
  const std::string& hand_yaml() const { return hand_yaml_; }
  std::shared_ptr<const HandModel> hand() const { return hand_; }

 private:
  struct LoadedPrior {
    std::unique_ptr<Mdn<float>> mdn;  // what an MDN prior refers to
    std::unique_ptr<GraspPrior<float>> prior;
  };
  GraspPrior<float>& prior(PriorKind kind);  // loaded on first use (throws if its file is missing)

  std::string models_dir_, hand_yaml_;
  std::shared_ptr<const HandModel> hand_;
  HeuristicPlannerOptions heuristic_;
  PlanFromDepthOptions options_;
  std::unique_ptr<GraspSuccessNet<float>> classifier_;
  std::vector<std::unique_ptr<GraspSuccessNet<float>>> ensemble_;  // classifier_2.h5, ... (plan_from_depth.h)
  std::map<PriorKind, LoadedPrior> priors_;
  std::mutex mutex_;  // one plan at a time
};

}  // namespace voxgrasp::python
