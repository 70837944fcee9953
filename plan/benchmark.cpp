// The simulated planning benchmark; see benchmark.h.
#include "plan/benchmark.h"

#include <omp.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/view_pipeline.h"
#include "data/sim/physics_judge.h"
#include "data/sim/physics_object.h"
#include "plan/objective.h"
#include "plan/plan_from_depth.h"
#include "plan/plan_picture.h"

namespace voxgrasp {

namespace {

namespace fs = std::filesystem;

// Per-thread models: the classifier (with its encoder) and each planner's prior.
struct ThreadModels {
  PlanModels by_prior[3];  // indexed by PriorKind (uniform, gmm, mdn); uniform always loaded
  GraspSuccessNet<float>& classifier() { return *by_prior[0].classifier; }
};

int prior_index(PriorKind k) { return static_cast<int>(k); }

PriorKind prior_of(BenchmarkPlanner p) {
  switch (p) {
    case BenchmarkPlanner::kUniform: return PriorKind::kUniform;
    case BenchmarkPlanner::kGmm: return PriorKind::kGmm;
    case BenchmarkPlanner::kMdn: return PriorKind::kMdn;
    case BenchmarkPlanner::kHeuristic: break;
  }
  VG_FAIL("benchmark: the heuristic planner has no prior");
}

// What a scene leaves for its trials.
struct SceneData {
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();    // true pose
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();  // perceived frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();                       // perceived extent, metres
  std::optional<EncodedObject> encoded;                                 // features [1, latent] and the perceived scene
  // For the montage only: the noisy depth image, the object's points and the perceived frame
  // (camera_from_palm and joints are set per plan).
  std::optional<PlanTile> tile;
  Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// The view of scene info->index as datagen grasps makes it (data/datagen/view_pipeline.h), then the
// encoder once and the perceived scene (as plan_from_depth).
void make_scene(const BenchmarkOptions& o, const SceneObject& obj, GraspSuccessNet<float>& classifier,
                BenchmarkScene* info, SceneData* out) {
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(info->index));
  const View view = make_view(obj, o.noise, o.perception, rng);
  if (!view) {
    info->perceived = false;
    info->skip_reason = view.skip_reason;
    return;
  }
  info->perception_seconds = view.perception_seconds;
  info->perceived = true;
  info->size = view.perception.size;
  out->world_from_mesh = view.scene.world_from_object;
  out->world_from_object = view.world_from_perceived();
  out->size = view.perception.size;
  out->encoded.emplace(encode_object(classifier, view.partial, view.perception, o.planner.scene, "benchmark"));
  if (!o.montage_path.empty()) {
    PlanTile& tile = out->tile.emplace();
    tile.depth = view.render.depth;
    tile.intrinsics = view.scene.camera.intrinsics;
    tile.object_points = view.perception.object_points;
    out->camera_from_object = view.perception.camera_from_object;
  }
  info->encoder_seconds = out->encoded->encoder_seconds;
}

struct TrialKey {
  int scene, type, planner;  // indices into scenes, options.types, options.planners
};

constexpr std::uint64_t kHeuristicStream = 0x6865757269737469ULL;  // "heuristi"
constexpr std::uint64_t kPlannerStream = 0x706c616e6e657273ULL;    // "planners"

// The MuJoCo judge and its scene of the trial's object; both null when MuJoCo does not run.
struct TrialPhysics {
  const PhysicsJudge* judge = nullptr;
  const PhysicsScene* scene = nullptr;
};

BenchmarkTrial run_trial(const BenchmarkOptions& o, const TrialKey& key, const HandModel& hand,
                         const HeuristicPlanner& heuristic, const GraspSimulator& sim, const SceneObject& obj,
                         const TrialPhysics& physics, const SceneData& sd, const BenchmarkScene& info,
                         ThreadModels& models, int plan_threads, HandWorkspace* ws) {
  BenchmarkTrial t;
  t.object = info.object;
  t.scene = info.index;
  t.pose = info.pose;
  t.type = o.types[static_cast<size_t>(key.type)];
  t.planner = o.planners[static_cast<size_t>(key.planner)];
  // Common random numbers: every planner of one scene and type gets the same seeds.
  const std::uint64_t group = static_cast<std::uint64_t>(info.index) * 2 + static_cast<std::uint64_t>(t.type);
  Tensor<float> sz(Shape{1, 3});
  for (int i = 0; i < 3; ++i) sz[i] = static_cast<float>(sd.size[i]);

  Eigen::VectorXd theta, theta0;  // the plan and its start (empty for the heuristic: same)
  if (t.planner == BenchmarkPlanner::kHeuristic) {
    const auto t0 = std::chrono::steady_clock::now();
    Rng rng = Rng::stream(o.seed ^ kHeuristicStream, group);
    const PlannedGrasp p = heuristic.sample(sd.size, rng, static_cast<int>(t.type));
    t.seconds = seconds_since(t0);
    theta = p.theta;
    // The classifier's opinion of the sample (for calibration), and the perceived collision test.
    PlanModels& m = models.by_prior[prior_index(PriorKind::kUniform)];
    m.prior->set_object(sd.encoded->features, sz, t.type);
    PlanningObjective<float> objective(*m.classifier, m.others(), *m.prior, o.planner.objective);
    objective.set_object(sd.encoded->features, sz, t.type);
    t.predicted = t.initial_predicted = objective.success_probability(theta);
    const HandCollision c = sd.encoded->scene.collision(hand, theta, t.type, o.planner.collision_tolerance, ws);
    t.status = c ? PlanStatus::kCollision : PlanStatus::kSuccess;
    t.starts_run = 1;
    t.colliding_starts = t.colliding_initial = c ? 1 : 0;
  } else {
    PlanModels& m = models.by_prior[prior_index(prior_of(t.planner))];
    PlannerOptions po = o.planner;
    po.type = t.type;
    po.seed = Rng::stream(o.seed ^ kPlannerStream, group).next();
    po.threads = plan_threads;
    const PlanSummary s =
        plan_grasp(hand, *m.classifier, *m.prior, sd.encoded->features, sd.size, &sd.encoded->scene, po, m.others());
    t.seconds = s.seconds;
    t.status = s.status;
    t.predicted = s.success_probability;
    t.initial_predicted = s.initial_probability;
    t.iterations = s.iterations;
    t.starts_run = s.starts_run;
    t.starts = s.starts;
    t.chosen_start = s.chosen;
    for (const PlanStart& st : s.starts) {
      if (st.collision) ++t.colliding_starts;
      if (st.probability > st.initial_probability) ++t.raised_starts;
      if (!st.inside_bounds) ++t.outside_bounds;
      if (st.theta0.size() > 0 && sd.encoded->scene.collision(hand, st.theta0, t.type, po.collision_tolerance, ws))
        ++t.colliding_initial;
    }
    if (s.status == PlanStatus::kFailed) {
      t.reason = "plan failed: " + s.message;
      return t;
    }
    theta = s.theta;
    theta0 = s.initial_theta;
  }
  t.theta = theta;
  const GraspConfig grasp = grasp_from_vector(hand, theta, t.type);
  const SimulationResult r = sim.simulate(obj.sim, sd.world_from_mesh, sd.world_from_object, grasp);
  t.simulated = true;
  t.outcome = r.outcome;
  t.reason = r.detail;
  if (physics.judge) {  // the same true pose, the same palm in the world as the simulator's
    const PhysicsResult p = physics.judge->judge(*physics.scene, sd.world_from_mesh,
                                                 sd.world_from_object * grasp.object_from_palm, grasp.joints);
    t.physics_judged = true;
    t.physics_outcome = p.outcome;
    t.physics_reason = p.detail;
  }
  t.initial_outcome = theta0.size() == 0 ? r.outcome
                                         : sim.simulate(obj.sim, sd.world_from_mesh, sd.world_from_object,
                                                        grasp_from_vector(hand, theta0, t.type))
                                               .outcome;
  return t;
}

// Every simulated plan of o.montage_planner and o.montage_type, in trial order, as one PNG: labelled
// with the quasi-static verdict, or with both judges' when MuJoCo ran (framed by MuJoCo's then).
void write_montage(const BenchmarkOptions& o, const HandModel& hand, const BenchmarkResult& res,
                   const std::vector<SceneData>& scene_data) {
  std::vector<PlanTile> tiles;
  for (const BenchmarkTrial& t : res.trials) {
    if (t.planner != o.montage_planner || t.type != o.montage_type || !t.simulated) continue;
    const SceneData& sd = scene_data[static_cast<size_t>(t.scene)];
    PlanTile tile = *sd.tile;
    const GraspConfig g = grasp_from_vector(hand, t.theta, t.type);
    tile.camera_from_palm = sd.camera_from_object * g.object_from_palm;
    tile.joints = g.joints;
    tile.label = res.objects[static_cast<size_t>(t.object)] + " pose " + std::to_string(t.pose) + ": ";
    if (t.physics_judged) {  // "mug pose 0: qs held / mujoco dropped"
      tile.held = t.held_by(JudgeChoice::kMujoco);
      tile.label +=
          std::string("qs ") + grasp_outcome_name(t.outcome) + " / mujoco " + physics_outcome_name(t.physics_outcome);
    } else {
      tile.held = t.held();
      tile.label += t.held() ? std::string("held") : std::string(grasp_outcome_name(t.outcome));
    }
    tiles.push_back(std::move(tile));
  }
  std::string title = std::string(benchmark_planner_name(o.montage_planner)) + " planner, " +
                      grasp_type_name(o.montage_type) + " grasps: " + std::to_string(tiles.size()) +
                      " plans on held-out objects, each simulated on the true mesh";
  if (uses_mujoco(o.judge)) title += " (frame: the MuJoCo verdict)";
  write_plan_montage_png(o.montage_path, hand, tiles, title);
}

}  // namespace

BenchmarkResult run_benchmark(const BenchmarkOptions& o) {
  o.validate();
  const auto t_start = std::chrono::steady_clock::now();
  auto hand = HandModel::load(o.hand_yaml);
  HeuristicPlanner heuristic(hand, o.heuristic);
  GraspSimulator sim(hand, o.simulator);
  std::optional<PhysicsJudge> physics;
  if (uses_mujoco(o.judge)) physics.emplace(hand, o.physics);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  const int copies = o.parallel == BenchmarkParallel::kTrials ? threads : 1;

  // Models: one copy per thread that plans (HDF5 reads stay on this thread).
  std::vector<ThreadModels> models(static_cast<size_t>(copies));
  for (ThreadModels& tm : models) {
    tm.by_prior[prior_index(PriorKind::kUniform)] =
        load_plan_models(o.models_dir, PriorKind::kUniform, hand, o.heuristic, o.uniform);
    for (BenchmarkPlanner p : o.planners)
      if (p == BenchmarkPlanner::kGmm || p == BenchmarkPlanner::kMdn)
        tm.by_prior[prior_index(prior_of(p))] =
            load_plan_models(o.models_dir, prior_of(p), hand, o.heuristic, o.uniform);
  }

  BenchmarkResult res;
  res.planners = o.planners;
  res.types = o.types;
  res.threads = threads;
  res.classifiers = 1 + static_cast<int>(models[0].by_prior[prior_index(PriorKind::kUniform)].ensemble.size());
  res.parallel = o.parallel;
  res.judge = o.judge;
  const int num_objects = static_cast<int>(o.mesh_paths.size());
  const std::vector<SceneObject> objects = load_scene_objects(o.mesh_paths, {o.mesh_scale}, o.render, o.scene,
                                                              /*with_sim=*/true, 0, threads, "benchmark");
  for (const std::string& path : o.mesh_paths) res.objects.push_back(fs::path(path).stem().string());
  // One compiled MuJoCo scene per object (parallel; MuJoCo's compile itself is serialised).
  std::vector<std::shared_ptr<const PhysicsScene>> physics_scenes;
  if (physics) {
    physics_scenes.resize(static_cast<size_t>(num_objects));
    ParallelErrors physics_errors(static_cast<size_t>(num_objects));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (int i = 0; i < num_objects; ++i)
      physics_errors.run(
          static_cast<size_t>(i),
          [&] {
            const PhysicsObject body =
                make_physics_object(objects[static_cast<size_t>(i)].mesh, o.decomposition, o.physics_cache);
            if (!body.warning.empty() && o.progress)
              std::fprintf(o.progress, "benchmark: warning: %s\n", body.warning.c_str());
            physics_scenes[static_cast<size_t>(i)] = physics->prepare(body);
          },
          [&] { return "physics judge, object " + res.objects[static_cast<size_t>(i)] + ": "; });
    physics_errors.throw_first("benchmark: ");
  }

  // Scenes (parallel; each thread encodes with its own classifier copy in kTrials mode).
  const int num_scenes = num_objects * o.poses_per_object;
  res.scenes.resize(static_cast<size_t>(num_scenes));
  std::vector<SceneData> scene_data(static_cast<size_t>(num_scenes));
  ParallelErrors scene_errors(static_cast<size_t>(num_scenes));
#pragma omp parallel for schedule(dynamic, 1) num_threads(copies)
  for (int g = 0; g < num_scenes; ++g) {
    scene_errors.run(static_cast<size_t>(g), [&] {
      BenchmarkScene& info = res.scenes[static_cast<size_t>(g)];
      info.index = g;
      info.object = g / o.poses_per_object;
      info.pose = g % o.poses_per_object;
      make_scene(o, objects[static_cast<size_t>(info.object)],
                 models[static_cast<size_t>(omp_get_thread_num())].classifier(), &info,
                 &scene_data[static_cast<size_t>(g)]);
    });
  }
  scene_errors.throw_first("benchmark: ");

  // Trials in (scene, type, planner) order.
  std::vector<TrialKey> keys;
  for (int g = 0; g < num_scenes; ++g) {
    if (!res.scenes[static_cast<size_t>(g)].perceived) continue;
    for (int ti = 0; ti < static_cast<int>(o.types.size()); ++ti)
      for (int pi = 0; pi < static_cast<int>(o.planners.size()); ++pi) keys.push_back({g, ti, pi});
  }
  const int num_trials = static_cast<int>(keys.size());
  res.trials.resize(static_cast<size_t>(num_trials));
  ParallelErrors trial_errors(static_cast<size_t>(num_trials));
  std::unique_ptr<Progress> progress;
  if (o.progress) progress = std::make_unique<Progress>("benchmark", num_trials, o.progress);
  const int outer = o.parallel == BenchmarkParallel::kTrials ? threads : 1;
  const int plan_threads = o.parallel == BenchmarkParallel::kTrials ? 1 : threads;
#pragma omp parallel num_threads(outer)
  {
    HandWorkspace ws;
    ThreadModels& tm = models[static_cast<size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 1)
    for (int k = 0; k < num_trials; ++k) {
      const TrialKey& key = keys[static_cast<size_t>(k)];
      const BenchmarkScene& info = res.scenes[static_cast<size_t>(key.scene)];
      const auto trial = [&] {
        TrialPhysics tp;
        if (physics) {
          tp.judge = &*physics;
          tp.scene = physics_scenes[static_cast<size_t>(info.object)].get();
        }
        res.trials[static_cast<size_t>(k)] =
            run_trial(o, key, *hand, heuristic, sim, objects[static_cast<size_t>(info.object)], tp,
                      scene_data[static_cast<size_t>(key.scene)], info, tm, plan_threads, &ws);
      };
      const auto context = [&] {  // "mdn planner, side grasp, object mug pose 0: "
        return std::string(benchmark_planner_name(o.planners[static_cast<size_t>(key.planner)])) + " planner, " +
               grasp_type_name(o.types[static_cast<size_t>(key.type)]) + " grasp, object " +
               res.objects[static_cast<size_t>(info.object)] + " pose " + std::to_string(info.pose) + ": ";
      };
      trial_errors.run(static_cast<size_t>(k), trial, context);
      if (progress) progress->advance();
    }
  }
  trial_errors.throw_first("benchmark: ");
  if (progress) progress->finish();
  if (!o.montage_path.empty()) write_montage(o, *hand, res, scene_data);
  res.seconds = seconds_since(t_start);
  return res;
}

}  // namespace voxgrasp
