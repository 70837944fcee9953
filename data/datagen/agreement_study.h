// The agreement study of the two judges (`voxgrasp agreement`): heuristic grasp attempts made the
// way `datagen grasps` makes them (a random scene, a noisy render, perception, preshapes in the
// perceived object frame), each judged on the true mesh by the quasi-static simulator and by the
// MuJoCo physics judge. Reports the confusion matrix, agreement and Cohen's κ per object source
// (e.g. primitives, scans) and grasp type, the table of outcome pairs (which kind of failure one
// judge sees where the other sees a hold: the causes of disagreement), a CSV of every attempt, and
// pictures of a few disagreements per cause.
//
// Item g (view g % views of object g / views) draws from Rng::stream(seed, g) as datagen grasps
// does: the same seed gives the same attempts whatever the thread count.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "data/hand/grasp_config.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/perception.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"
#include "data/sim/convex_decomposition.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_agreement.h"
#include "data/sim/physics_judge.h"

namespace voxgrasp {

struct AgreementStudyOptions {
  std::vector<std::string> mesh_paths;  // one object per mesh
  std::vector<std::string> sources;     // [objects] source name of each mesh ("primitives", "scans", ...)
  double mesh_scale = 1.0;
  std::string hand_yaml = "configs/hands/allegro.yaml";
  int views_per_object = 5;
  int grasps_per_view = 5;
  double overhead_fraction = -1.0;  // < 0: the planner's overhead_probability
  std::uint64_t seed = 1;
  SceneSamplerOptions scene;
  SensorNoiseOptions noise;
  RenderOptions render;
  PerceptionOptions perception;
  HeuristicPlannerOptions planner;
  SimulatorOptions simulator;
  PhysicsOptions physics;
  DecompositionOptions decomposition;  // the objects' collision geometry for MuJoCo
  std::string physics_cache;           // folder caching the decompositions ("" = none)
  std::string pictures_dir;            // disagreement pictures go here ("" = none)
  int pictures_per_cause = 2;          // per (quasi-static outcome, MuJoCo outcome) pair where they disagree
  int threads = 0;                     // 0: OpenMP's default
  std::FILE* progress = stderr;

  bool IsValid(std::string* why) const;
  void validate() const;  // throws "agreement: ..."
};

// One heuristic attempt and both verdicts.
struct AgreementAttempt {
  int object = 0, view = 0;
  GraspType type = GraspType::kSide;
  GraspOutcome quasi_static = GraspOutcome::kNoContact;
  std::string quasi_static_detail;
  double epsilon = 0.0;            // Ferrari–Canny ε of the quasi-static contacts
  double quasi_static_push = 0.0;  // m the quasi-static closing shoved the object (push_distance > 0)
  PhysicsOutcome mujoco = PhysicsOutcome::kNoContact;
  std::string mujoco_detail;
  double push = 0.0, push_horizontal = 0.0, drift = 0.0, lift = 0.0;  // m, from the physics judge
  Eigen::VectorXd theta;                                              // [14] perceived object frame
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d world_from_palm = Eigen::Isometry3d::Identity();
  Eigen::VectorXd mujoco_final_joints;  // [J] at the end of the physics closing
  bool quasi_static_held() const { return quasi_static == GraspOutcome::kHeld; }
  bool mujoco_held() const { return mujoco == PhysicsOutcome::kHeld; }
};

struct AgreementStudy {
  std::vector<std::string> objects;  // mesh file stems
  std::vector<std::string> sources;  // per object
  std::vector<AgreementAttempt> attempts;
  std::int64_t views = 0, skipped_views = 0;
  std::string first_skip_reason;
  double seconds = 0.0;                                     // wall time
  double quasi_static_seconds = 0.0, mujoco_seconds = 0.0;  // summed over threads
  int threads = 1;

  // Agreement over the attempts of one source ("" = all) and grasp type (-1 = both).
  JudgeAgreement agreement(const std::string& source = "", int type = -1) const;
  // The report: the overall confusion matrix, agreement and κ; one line per source × type; the
  // outcome-pair table (quasi-static outcome rows × MuJoCo outcome columns); the disagreement
  // causes sorted by count; time per grasp of each judge.
  std::string report() const;
  // One row per attempt: object, source, view, type, quasi_static, mujoco, agree, epsilon,
  // quasi_static_push, push, push_horizontal, drift, lift, quasi_static_detail, mujoco_detail,
  // theta_0..theta_13.
  void write_csv(const std::string& path) const;
};

AgreementStudy run_agreement_study(const AgreementStudyOptions& options);

}  // namespace voxgrasp
