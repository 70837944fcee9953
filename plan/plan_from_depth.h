// Planning from one depth image: perception (data/perception/perception.h, the very code of training-data
// generation) → partial 32³ voxels in the object frame → the frozen encoder (once) → multi-start
// MAP planning (plan/planner.h) → the plan in the object, camera and world frames.
//
// Models folder (as the trainer writes it; checkpoints per nn/checkpoint.h):
//   DIR/classifier.h5    kind "classifier": the grasp success net with its frozen encoder
//   DIR/classifier_2.h5, classifier_3.h5, ...  optional: an ensemble's further members, read while
//                        the numbers run on; each must carry the same encoder
//   DIR/mdn.h5           kind "mdn" (needed for --prior mdn)
//   DIR/gmm.h5           kind "gmm" (needed for --prior gmm)
//   DIR/autoencoder.h5   kind "autoencoder" (not read here: the classifier carries the encoder)
//
//   PlanModels models = load_plan_models(dir, PriorKind::kMdn, hand);
//   DepthPlan plan = plan_from_depth(depth, camera, hand, models, options);
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "data/hand/heuristic_planner.h"
#include "data/perception/perception.h"
#include "data/perception/scene_perception.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "plan/planner.h"
#include "plan/priors.h"

namespace voxgrasp {

struct PlanModels {
  std::unique_ptr<GraspSuccessNet<float>> classifier;
  // An ensemble's further members (DIR/classifier_2.h5, classifier_3.h5, ...: the same encoder,
  // other training seeds); the planner's logit is the members' mean.
  std::vector<std::unique_ptr<GraspSuccessNet<float>>> ensemble;
  std::unique_ptr<Mdn<float>> mdn;                      // with PriorKind::kMdn
  std::unique_ptr<GraspPrior<float>> prior;             // the chosen prior (refers to mdn for kMdn)
  std::vector<GraspSuccessNet<float>*> others() const;  // the ensemble's members as plan_grasp takes them
};

// Loads classifier.h5 and the chosen prior's file from `dir`. Throws one line naming the missing
// or mismatched file ("models: DIR/mdn.h5 is missing (needed for --prior mdn)", "models:
// DIR/classifier.h5 takes grasp vector version 1, hand 'allegro_right' uses version 2 ..."). The uniform
// prior starts from the heuristic planner with `heuristic` options.
PlanModels load_plan_models(const std::string& dir, PriorKind prior, std::shared_ptr<const HandModel> hand,
                            const HeuristicPlannerOptions& heuristic = {}, const UniformPriorOptions& uniform = {});
// The ensemble's further members load_plan_models reads from `dir`: DIR/classifier_2.h5,
// classifier_3.h5, ... up to the first one missing (paths; empty without an ensemble).
std::vector<std::string> ensemble_member_files(const std::string& dir);
// An ensemble's further classifier `path` beside `first` (read from `first_path`), in eval mode
// and frozen. Throws "<who>: ensemble member PATH ..." unless it is a classifier checkpoint with
// first's inputs and, bit for bit, first's encoder.
std::unique_ptr<GraspSuccessNet<float>> load_ensemble_member(const std::string& path, GraspSuccessNet<float>& first,
                                                             const std::string& first_path, const std::string& who);
// Throws unless a model of grasp vector `version` (file `model`) can plan for `hand`.
void check_model_grasp_vector(const std::string& model, int version, const HandModel& hand);
// The prior of load_plan_models alone (the classifier is not read): `mdn` receives the MDN that an
// MDN prior refers to (null otherwise); it must outlive the prior.
std::unique_ptr<GraspPrior<float>> load_plan_prior(const std::string& dir, PriorKind prior,
                                                   std::shared_ptr<const HandModel> hand,
                                                   const HeuristicPlannerOptions& heuristic,
                                                   const UniformPriorOptions& uniform,
                                                   std::unique_ptr<Mdn<float>>* mdn);

// The perceived object as the planner takes it, made once per depth image (or benchmark scene):
// the frozen encoder's latent of the partial grid, and the perceived scene (the partial voxels
// and the table, object frame) for the planner's collision barrier.
struct EncodedObject {
  TensorF features;              // [1, latent]: the classifier's encoder on the [1, 1, 32, 32, 32] grid
  PerceivedScene scene;          // object frame, metres
  double encoder_seconds = 0.0;  // wall time of the encoder alone
};

// Encodes `voxels` (the partial grid of `perception`, perceived object frame) with the
// classifier's encoder, then builds the perceived scene with the table of `perception`. Throws
// "<who>: the classifier's encoder takes G³ grids, perception makes 32³".
EncodedObject encode_object(GraspSuccessNet<float>& classifier, const VoxelGrid& voxels,
                            const PerceptionResult& perception, const PerceivedSceneOptions& scene,
                            const std::string& who);

struct PlanFromDepthOptions {
  PerceptionOptions perception;  // also objects.perception: this one is used
  SceneOptions objects;          // the scene perception that finds the object (scene_perception.h)
  ObjectQuery object;            // which object; default: the graspable one nearest the image centre
  PlannerOptions planner;
  bool IsValid(std::string* why) const;
};

// The object `plan` perceives in a depth image: perceive_scene (options.objects with
// options.perception), the object of options.object, its points through perceive()'s steps 5-7
// (object_perception) and its partial 32³ grid. `result` (optional) receives the perception.
// Throws the errors of perceive_scene and choose_object ("no graspable object: ...").
VoxelGrid perceive_object(const DepthView& depth, const Camera& camera, const PlanFromDepthOptions& options,
                          PerceptionResult* result = nullptr);

struct DepthPlan {
  PerceptionResult perception;
  VoxelGrid voxels;
  PlanSummary summary;
  Eigen::Isometry3d object_from_palm = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d camera_from_palm = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_from_palm = Eigen::Isometry3d::Identity();  // valid with camera.has_pose
  Eigen::VectorXd joints;                                             // [J] all joints, radians
  double perception_seconds = 0.0, encoder_seconds = 0.0, total_seconds = 0.0;
};

// The whole pipeline: perceive_object, then plan_perceived. Throws voxgrasp::Error for bad input
// (from perception: image/camera size mismatch, no supporting plane, no graspable object).
DepthPlan plan_from_depth(const DepthView& depth, const Camera& camera, const HandModel& hand, PlanModels& models,
                          const PlanFromDepthOptions& options = {});
// The same with the classifier and the prior given apart (the Python module keeps one classifier
// for several priors).
DepthPlan plan_from_depth(const DepthView& depth, const Camera& camera, const HandModel& hand,
                          GraspSuccessNet<float>& classifier, GraspPrior<float>& prior,
                          const PlanFromDepthOptions& options = {},
                          const std::vector<GraspSuccessNet<float>*>& others = {});
// The same for an object already perceived in `camera`'s image (`perception` and its partial grid
// `voxels`, as perceive_and_voxelize makes them), with the classifier and prior given apart.
// perception_seconds is perception.seconds; total_seconds adds the rest.
DepthPlan plan_perceived(PerceptionResult perception, VoxelGrid voxels, const Camera& camera, const HandModel& hand,
                         GraspSuccessNet<float>& classifier, GraspPrior<float>& prior,
                         const PlanFromDepthOptions& options = {},
                         const std::vector<GraspSuccessNet<float>*>& others = {});

}  // namespace voxgrasp
