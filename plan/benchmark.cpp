// The simulated planning benchmark; see benchmark.h.
#include "plan/benchmark.h"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <memory>
#include <sstream>

#include "core/enum_names.h"
#include "core/error.h"
#include "core/json_text.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/mesh.h"
#include "data/scene_objects.h"
#include "plan/objective.h"
#include "plan/plan_from_depth.h"

namespace voxgrasp {

namespace {

constexpr EnumName<BenchmarkPlanner> kBenchmarkPlannerNames[] = {{BenchmarkPlanner::kHeuristic, "heuristic"},
                                                                 {BenchmarkPlanner::kUniform, "uniform"},
                                                                 {BenchmarkPlanner::kGmm, "gmm"},
                                                                 {BenchmarkPlanner::kMdn, "mdn"}};
static_assert(std::size(kBenchmarkPlannerNames) == kNumBenchmarkPlanners, "a name for every planner");
constexpr EnumName<BenchmarkParallel> kBenchmarkParallelNames[] = {{BenchmarkParallel::kTrials, "trials"},
                                                                   {BenchmarkParallel::kStarts, "starts"}};

}  // namespace

const char* benchmark_planner_name(BenchmarkPlanner p) { return enum_name(p, kBenchmarkPlannerNames); }

BenchmarkPlanner benchmark_planner_from_string(const std::string& name) {
  return enum_from_name(name, kBenchmarkPlannerNames, "benchmark: unknown planner");
}

const char* benchmark_parallel_name(BenchmarkParallel p) { return enum_name(p, kBenchmarkParallelNames); }

BenchmarkParallel benchmark_parallel_from_string(const std::string& name) {
  return enum_from_name(name, kBenchmarkParallelNames, "benchmark: unknown parallel level");
}

bool BenchmarkOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (mesh_paths.empty()) os << "no meshes";
  else if (models_dir.empty()) os << "no models folder";
  else if (!(mesh_scale > 0.0)) os << "mesh_scale must be > 0 (got " << mesh_scale << ")";
  else if (poses_per_object < 1) os << "poses_per_object must be >= 1 (got " << poses_per_object << ")";
  else if (types.empty()) os << "no grasp types";
  else if (planners.empty()) os << "no planners";
  else if (threads < 0) os << "threads must be >= 0 (got " << threads << ")";
  else if (!scene.IsValid(&sub)) os << "scene: " << sub;
  else if (!noise.IsValid(&sub)) os << "noise: " << sub;
  else if (!render.IsValid(&sub)) os << "render: " << sub;
  else if (!perception.IsValid(&sub)) os << "perception: " << sub;
  else if (!heuristic.IsValid(&sub)) os << sub;
  else if (!uniform.IsValid(&sub)) os << sub;
  else if (!simulator.IsValid(&sub)) os << sub;
  else if (!planner.IsValid(&sub)) os << sub;
  if (os.str().empty()) {
    for (size_t i = 0; i < planners.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (planners[i] == planners[j]) os << "planner '" << benchmark_planner_name(planners[i]) << "' is listed twice";
    for (size_t i = 0; i < types.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (types[i] == types[j]) os << "grasp type '" << grasp_type_name(types[i]) << "' is listed twice";
  }
  if (why) *why = os.str();
  return os.str().empty();
}

void BenchmarkOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "benchmark: " << why);
}

void BenchmarkCell::add(const BenchmarkTrial& t) {
  ++trials;
  if (t.held()) ++held;
  predicted_sum += t.predicted;
  ++status[static_cast<int>(t.status)];
  if (t.simulated) ++outcomes[static_cast<int>(t.outcome)];
  if (t.status == PlanStatus::kSuccess && t.held()) ++held_when_plan_free;
  if (t.simulated && t.initial_outcome == GraspOutcome::kHeld) ++held_at_start;
  starts += t.starts_run;
  raised_starts += t.raised_starts;
  outside_bounds += t.outside_bounds;
}

void BenchmarkCell::rate_interval(double* lo, double* hi) const {
  *lo = *hi = 0.0;
  if (trials <= 0) return;
  const double z = 1.959963984540054, n = trials, p = rate();
  const double denom = 1.0 + z * z / n;
  const double centre = (p + z * z / (2.0 * n)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom;
  *lo = std::max(0.0, centre - half);
  *hi = std::min(1.0, centre + half);
}

int BenchmarkResult::skipped_scenes() const {
  int n = 0;
  for (const auto& s : scenes) n += s.perceived ? 0 : 1;
  return n;
}

BenchmarkCell BenchmarkResult::cell(int object, BenchmarkPlanner planner, GraspType type) const {
  BenchmarkCell c;
  const bool all = object >= static_cast<int>(objects.size());
  for (const auto& t : trials)
    if ((all || t.object == object) && t.planner == planner && t.type == type) c.add(t);
  return c;
}

BenchmarkCell BenchmarkResult::planner_cell(BenchmarkPlanner planner) const {
  BenchmarkCell c;
  for (const auto& t : trials)
    if (t.planner == planner) c.add(t);
  return c;
}

BenchmarkRatio BenchmarkResult::success_ratio(BenchmarkPlanner planner, BenchmarkPlanner baseline, GraspType type,
                                              int resamples, std::uint64_t seed) const {
  VG_CHECK(resamples >= 0, "benchmark: resamples is " << resamples << ", expected >= 0");
  // Per scene: held by planner, held by baseline (-1: no trial).
  std::vector<std::array<int, 2>> per_scene(scenes.size(), {-1, -1});
  for (const auto& t : trials) {
    if (t.type != type || t.scene < 0 || t.scene >= static_cast<int>(scenes.size())) continue;
    if (t.planner == planner) per_scene[static_cast<size_t>(t.scene)][0] = t.held() ? 1 : 0;
    if (t.planner == baseline) per_scene[static_cast<size_t>(t.scene)][1] = t.held() ? 1 : 0;
  }
  std::vector<std::array<int, 2>> paired;
  for (const auto& s : per_scene)
    if (s[0] >= 0 && s[1] >= 0) paired.push_back(s);
  BenchmarkRatio r;
  r.scenes = static_cast<int>(paired.size());
  int a = 0, b = 0;
  for (const auto& s : paired) {
    a += s[0];
    b += s[1];
  }
  if (b == 0) return r;
  r.defined = true;
  r.ratio = static_cast<double>(a) / b;
  Rng rng(seed);
  std::vector<double> ratios;
  ratios.reserve(static_cast<size_t>(resamples));
  const auto n = static_cast<std::int64_t>(paired.size());
  for (int k = 0; k < resamples; ++k) {
    int ra = 0, rb = 0;
    for (std::int64_t i = 0; i < n; ++i) {
      const auto& s = paired[static_cast<size_t>(rng.integer(0, n - 1))];
      ra += s[0];
      rb += s[1];
    }
    if (rb > 0) ratios.push_back(static_cast<double>(ra) / rb);
  }
  r.resamples = static_cast<int>(ratios.size());
  r.lo = r.hi = r.ratio;
  if (!ratios.empty()) {
    std::sort(ratios.begin(), ratios.end());
    auto at = [&](double q) { return ratios[static_cast<size_t>(std::floor(q * static_cast<double>(ratios.size() - 1)))]; };
    r.lo = at(0.025);
    r.hi = at(0.975);
  }
  return r;
}

BenchmarkTiming BenchmarkResult::timing(BenchmarkPlanner planner) const {
  std::vector<double> v;
  for (const auto& t : trials)
    if (t.planner == planner) v.push_back(t.seconds);
  BenchmarkTiming out;
  out.count = static_cast<int>(v.size());
  if (v.empty()) return out;
  std::sort(v.begin(), v.end());
  // Linear interpolation between order statistics.
  auto quantile = [&](double q) {
    const double pos = q * static_cast<double>(v.size() - 1);
    const size_t lo = static_cast<size_t>(std::floor(pos));
    const size_t hi = std::min(v.size() - 1, lo + 1);
    return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
  };
  out.median = quantile(0.5);
  out.p95 = quantile(0.95);
  double sum = 0.0;
  for (double x : v) sum += x;
  out.mean = sum / static_cast<double>(v.size());
  return out;
}

namespace {

namespace fs = std::filesystem;

std::string jnum(double v) { return json_number(v, 8); }
std::string jstr(const std::string& s) { return json_string(s); }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c == '\n' ? ' ' : c;
  }
  return o + "\"";
}

double median_of(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median perception and encoder seconds over the perceived scenes.
void scene_medians(const std::vector<BenchmarkScene>& scenes, double* perception, double* encoder) {
  std::vector<double> p, e;
  for (const auto& s : scenes)
    if (s.perceived) {
      p.push_back(s.perception_seconds);
      e.push_back(s.encoder_seconds);
    }
  *perception = median_of(p);
  *encoder = median_of(e);
}

std::string cell_json(const BenchmarkCell& c) {
  std::ostringstream os;
  double lo = 0.0, hi = 0.0;
  c.rate_interval(&lo, &hi);
  os << "{\"trials\": " << c.trials << ", \"held\": " << c.held << ", \"rate\": " << jnum(c.rate())
     << ", \"rate_ci95\": [" << jnum(lo) << ", " << jnum(hi) << "]"
     << ", \"mean_predicted\": " << jnum(c.mean_predicted()) << ", \"status\": {\"success\": " << c.status[0]
     << ", \"collision\": " << c.status[1] << ", \"failed\": " << c.status[2] << "}, \"outcomes\": {";
  for (int k = 0; k < 4; ++k)
    os << (k ? ", " : "") << jstr(grasp_outcome_name(static_cast<GraspOutcome>(k))) << ": " << c.outcomes[k];
  os << "}, \"held_when_plan_collision_free\": " << c.held_when_plan_free
     << ", \"held_at_start\": " << c.held_at_start << ", \"starts\": " << c.starts
     << ", \"raised_starts\": " << c.raised_starts << ", \"outside_bounds\": " << c.outside_bounds << "}";
  return os.str();
}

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
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();       // true pose
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();     // perceived frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  TensorF features;                                                        // [1, latent]
  std::unique_ptr<PerceivedScene> perceived;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Sampling, rendering, noise and perception exactly as datagen grasps (data/datagen_grasps.cpp),
// then the encoder once.
void make_scene(const BenchmarkOptions& o, const SceneObject& obj, GraspSuccessNet<float>& classifier,
                BenchmarkScene* info, SceneData* out) {
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(info->index));
  const Scene scene = obj.sampler->sample(rng);
  RenderOutput render = obj.renderer->render_full(scene.camera, scene.world_from_object);
  apply_sensor_noise(render.depth, scene.camera.intrinsics, o.noise, rng, &render.normals);
  const auto t0 = std::chrono::steady_clock::now();
  PerceptionResult perceived;
  VoxelGrid grid;
  try {
    grid = perceive_and_voxelize(render.depth, scene.camera, o.perception, &perceived);
  } catch (const Error& e) {
    info->perceived = false;
    info->skip_reason = e.what();
    return;
  }
  info->perception_seconds = seconds_since(t0);
  info->perceived = true;
  info->size = perceived.size;
  out->world_from_mesh = scene.world_from_object;
  out->world_from_object = perceived.world_from_object(scene.camera);
  out->size = perceived.size;

  const auto t1 = std::chrono::steady_clock::now();
  const int g = classifier.config().encoder.grid;
  VG_CHECK(g == VoxelGrid::kSize, "benchmark: the classifier's encoder takes " << g << "³ grids, perception makes "
                                                                               << VoxelGrid::kSize << "³");
  TensorF vox(Shape{1, 1, g, g, g});
  for (int i = 0; i < VoxelGrid::kCells; ++i) vox[i] = static_cast<float>(grid.cells[static_cast<size_t>(i)]);
  {
    TapeF tape;
    out->features = classifier.encode(tape.constant(vox)).value();
  }
  info->encoder_seconds = seconds_since(t1);

  // The perceived geometry and table in the object frame (as plan_from_depth), for collisions.
  out->perceived = std::make_unique<PerceivedScene>(grid, perceived.size, perceived.table_in_object_frame(),
                                                    o.planner.scene);
}

struct TrialKey {
  int scene, type, planner;  // indices into scenes, options.types, options.planners
};

constexpr std::uint64_t kHeuristicStream = 0x6865757269737469ULL;  // "heuristi"
constexpr std::uint64_t kPlannerStream = 0x706c616e6e657273ULL;    // "planners"

BenchmarkTrial run_trial(const BenchmarkOptions& o, const TrialKey& key, const HandModel& hand,
                         const HeuristicPlanner& heuristic, const GraspSimulator& sim, const SceneObject& obj,
                         const SceneData& sd, const BenchmarkScene& info, ThreadModels& models, int plan_threads,
                         HandWorkspace* ws) {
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
    m.prior->set_object(sd.features, sz);
    PlanningObjective<float> objective(*m.classifier, *m.prior, o.planner.objective);
    objective.set_object(sd.features, sz);
    t.predicted = t.initial_predicted = objective.success_probability(theta);
    const HandCollision c = sd.perceived->collision(hand, theta, o.planner.collision_tolerance, ws);
    t.status = c ? PlanStatus::kCollision : PlanStatus::kSuccess;
    t.starts_run = 1;
    t.colliding_starts = t.colliding_initial = c ? 1 : 0;
  } else {
    PlanModels& m = models.by_prior[prior_index(prior_of(t.planner))];
    PlannerOptions po = o.planner;
    po.type = t.type;
    po.seed = Rng::stream(o.seed ^ kPlannerStream, group).next();
    po.threads = plan_threads;
    const PlanSummary s = plan_grasp(hand, *m.classifier, *m.prior, sd.features, sd.size, sd.perceived.get(), po);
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
      if (st.theta0.size() > 0 && sd.perceived->collision(hand, st.theta0, po.collision_tolerance, ws))
        ++t.colliding_initial;
    }
    if (s.status == PlanStatus::kFailed) {
      t.reason = "plan failed: " + s.message;
      return t;
    }
    theta = s.theta;
    theta0 = s.initial_theta;
  }
  const SimulationResult r =
      sim.simulate(obj.sim, sd.world_from_mesh, sd.world_from_object, grasp_from_vector(hand, theta, t.type));
  t.simulated = true;
  t.outcome = r.outcome;
  t.reason = r.detail;
  t.initial_outcome =
      theta0.size() == 0
          ? r.outcome
          : sim.simulate(obj.sim, sd.world_from_mesh, sd.world_from_object, grasp_from_vector(hand, theta0, t.type))
                .outcome;
  return t;
}

}  // namespace

BenchmarkResult run_benchmark(const BenchmarkOptions& o) {
  o.validate();
  const auto t_start = std::chrono::steady_clock::now();
  auto hand = HandModel::load(o.hand_yaml);
  HeuristicPlanner heuristic(hand, o.heuristic);
  GraspSimulator sim(hand, o.simulator);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  const int copies = o.parallel == BenchmarkParallel::kTrials ? threads : 1;

  // Models: one copy per thread that plans (HDF5 reads stay on this thread).
  std::vector<ThreadModels> models(static_cast<size_t>(copies));
  for (ThreadModels& tm : models) {
    tm.by_prior[prior_index(PriorKind::kUniform)] =
        load_plan_models(o.models_dir, PriorKind::kUniform, hand, o.heuristic, o.uniform);
    for (BenchmarkPlanner p : o.planners)
      if (p == BenchmarkPlanner::kGmm || p == BenchmarkPlanner::kMdn)
        tm.by_prior[prior_index(prior_of(p))] = load_plan_models(o.models_dir, prior_of(p), hand, o.heuristic, o.uniform);
  }

  BenchmarkResult res;
  res.planners = o.planners;
  res.types = o.types;
  res.threads = threads;
  res.parallel = o.parallel;
  const int num_objects = static_cast<int>(o.mesh_paths.size());
  const std::vector<SceneObject> objects = load_scene_objects(o.mesh_paths, o.mesh_scale, o.render, o.scene,
                                                              /*with_sim=*/true, 0, threads, "benchmark");
  for (const std::string& path : o.mesh_paths) res.objects.push_back(fs::path(path).stem().string());
  std::vector<std::string> errors;

  // Scenes (parallel; each thread encodes with its own classifier copy in kTrials mode).
  const int num_scenes = num_objects * o.poses_per_object;
  res.scenes.resize(static_cast<size_t>(num_scenes));
  std::vector<SceneData> scene_data(static_cast<size_t>(num_scenes));
  errors.assign(static_cast<size_t>(num_scenes), "");
#pragma omp parallel for schedule(dynamic, 1) num_threads(copies)
  for (int g = 0; g < num_scenes; ++g) {
    try {
      BenchmarkScene& info = res.scenes[static_cast<size_t>(g)];
      info.index = g;
      info.object = g / o.poses_per_object;
      info.pose = g % o.poses_per_object;
      make_scene(o, objects[static_cast<size_t>(info.object)],
                 models[static_cast<size_t>(omp_get_thread_num())].classifier(), &info,
                 &scene_data[static_cast<size_t>(g)]);
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(g)] = e.what();
    }
  }
  for (const auto& e : errors) VG_CHECK(e.empty(), "benchmark: " << e);

  // Trials in (scene, type, planner) order.
  std::vector<TrialKey> keys;
  for (int g = 0; g < num_scenes; ++g) {
    if (!res.scenes[static_cast<size_t>(g)].perceived) continue;
    for (int ti = 0; ti < static_cast<int>(o.types.size()); ++ti)
      for (int pi = 0; pi < static_cast<int>(o.planners.size()); ++pi) keys.push_back({g, ti, pi});
  }
  const int num_trials = static_cast<int>(keys.size());
  res.trials.resize(static_cast<size_t>(num_trials));
  errors.assign(static_cast<size_t>(num_trials), "");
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
      try {
        const BenchmarkScene& info = res.scenes[static_cast<size_t>(key.scene)];
        res.trials[static_cast<size_t>(k)] =
            run_trial(o, key, *hand, heuristic, sim, objects[static_cast<size_t>(info.object)],
                      scene_data[static_cast<size_t>(key.scene)], info, tm, plan_threads, &ws);
      } catch (const std::exception& e) {
        const BenchmarkScene& info = res.scenes[static_cast<size_t>(key.scene)];
        errors[static_cast<size_t>(k)] =
            std::string(benchmark_planner_name(o.planners[static_cast<size_t>(key.planner)])) + " planner, " +
            grasp_type_name(o.types[static_cast<size_t>(key.type)]) + " grasp, object " +
            res.objects[static_cast<size_t>(info.object)] + " pose " + std::to_string(info.pose) + ": " + e.what();
      }
      if (progress) progress->advance();
    }
  }
  for (const auto& e : errors) VG_CHECK(e.empty(), "benchmark: " << e);
  if (progress) progress->finish();
  res.seconds = seconds_since(t_start);
  return res;
}

// ---- output ----

std::string BenchmarkResult::table_text() const {
  std::ostringstream os;
  size_t name_w = 6;
  for (const auto& n : objects) name_w = std::max(name_w, n.size());
  const int col_w = 14;
  const int all = static_cast<int>(objects.size());
  int perceived = 0;
  for (const auto& s : scenes) perceived += s.perceived ? 1 : 0;
  os << "benchmark: " << objects.size() << " objects, " << scenes.size() << " scenes (" << skipped_scenes()
     << " skipped: perception failed), " << trials.size() << " trials in " << format_duration(seconds) << " ("
     << threads << " threads over " << benchmark_parallel_name(parallel) << ")\n";
  for (GraspType type : types) {
    os << "\n" << grasp_type_name(type) << " grasps: simulated success rate [mean predicted p], "
       << perceived << " scenes\n";
    os << std::left << std::setw(static_cast<int>(name_w) + 2) << "object";
    for (BenchmarkPlanner p : planners) os << std::left << std::setw(col_w) << benchmark_planner_name(p);
    os << "\n";
    for (int o = 0; o <= all; ++o) {
      os << std::left << std::setw(static_cast<int>(name_w) + 2) << (o == all ? std::string("all") : objects[static_cast<size_t>(o)]);
      for (BenchmarkPlanner p : planners) {
        const BenchmarkCell c = cell(o, p, type);
        char buf[64];
        if (c.trials == 0) std::snprintf(buf, sizeof buf, "-");
        else std::snprintf(buf, sizeof buf, "%.2f [%.2f]", c.rate(), c.mean_predicted());
        os << std::left << std::setw(col_w) << buf;
      }
      os << "\n";
    }
    os << std::left << std::setw(static_cast<int>(name_w) + 2) << "  95% (Wilson)";
    for (BenchmarkPlanner p : planners) {
      double lo = 0.0, hi = 0.0;
      cell(all, p, type).rate_interval(&lo, &hi);
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.2f-%.2f", lo, hi);
      os << std::left << std::setw(col_w) << buf;
    }
    os << "\n";
    if (std::find(planners.begin(), planners.end(), BenchmarkPlanner::kHeuristic) != planners.end()) {
      os << "success ratio to the heuristic (paired bootstrap over scenes, 95%):";
      for (BenchmarkPlanner p : planners) {
        if (p == BenchmarkPlanner::kHeuristic) continue;
        const BenchmarkRatio r = success_ratio(p, BenchmarkPlanner::kHeuristic, type);
        char buf[96];
        if (r.defined) std::snprintf(buf, sizeof buf, " %s %.2f (%.2f-%.2f)", benchmark_planner_name(p), r.ratio, r.lo, r.hi);
        else std::snprintf(buf, sizeof buf, " %s - (the heuristic never held)", benchmark_planner_name(p));
        os << buf;
      }
      os << "\n";
    }
  }
  os << "\nper planner (both types): planning time (perception and encoder excluded), plan status, "
        "simulated outcome\n";
  os << std::left << std::setw(11) << "planner" << std::right << std::setw(7) << "trials" << std::setw(11)
     << "median ms" << std::setw(9) << "p95 ms" << std::setw(9) << "success" << std::setw(10) << "collision"
     << std::setw(7) << "failed" << std::setw(7) << "held" << std::setw(10) << "collided" << std::setw(11)
     << "no_contact" << std::setw(8) << "slipped" << std::setw(16) << "held|plan free"
     << std::setw(15) << "held at start" << std::setw(14) << "p raised" << "\n";
  int outside = 0, planned = 0;  // issue 7: planning never returns a θ outside its bounds
  for (BenchmarkPlanner p : planners) {
    const BenchmarkCell c = planner_cell(p);
    if (p != BenchmarkPlanner::kHeuristic) {
      outside += c.outside_bounds;
      planned += c.starts;
    }
    const BenchmarkTiming tm = timing(p);
    char med[32], p95[32], free_rate[32], raised[32];
    std::snprintf(med, sizeof med, "%.2f", tm.median * 1e3);
    std::snprintf(p95, sizeof p95, "%.2f", tm.p95 * 1e3);
    if (c.status[0] > 0) std::snprintf(free_rate, sizeof free_rate, "%d/%d", c.held_when_plan_free, c.status[0]);
    else std::snprintf(free_rate, sizeof free_rate, "-");
    // Starts whose optimised p(y=1 | θ, z) is above their θ0's (issue 7: at least 90%).
    if (p != BenchmarkPlanner::kHeuristic) std::snprintf(raised, sizeof raised, "%d/%d", c.raised_starts, c.starts);
    else std::snprintf(raised, sizeof raised, "-");
    os << std::left << std::setw(11) << benchmark_planner_name(p) << std::right << std::setw(7) << c.trials
       << std::setw(11) << med << std::setw(9) << p95 << std::setw(9) << c.status[0] << std::setw(10) << c.status[1]
       << std::setw(7) << c.status[2] << std::setw(7) << c.outcomes[0] << std::setw(10) << c.outcomes[1]
       << std::setw(11) << c.outcomes[2] << std::setw(8) << c.outcomes[3] << std::setw(16) << free_rate
       << std::setw(15) << c.held_at_start << std::setw(14) << raised << "\n";
  }
  if (planned > 0) os << "optimised starts outside their bounds: " << outside << " of " << planned << "\n";
  double perception_s = 0.0, encoder_s = 0.0;
  scene_medians(scenes, &perception_s, &encoder_s);
  char once[128];
  std::snprintf(once, sizeof once, "per scene (median): perception %.2f ms, encoder %.2f ms\n", perception_s * 1e3,
                encoder_s * 1e3);
  os << once;
  for (const auto& s : scenes)
    if (!s.perceived) {
      os << "first skipped scene (" << objects[static_cast<size_t>(s.object)] << " pose " << s.pose
         << "): " << s.skip_reason << "\n";
      break;
    }
  return os.str();
}

std::string BenchmarkResult::to_json() const {
  std::ostringstream os;
  const int all = static_cast<int>(objects.size());
  os << "{\"objects\": [";
  for (size_t i = 0; i < objects.size(); ++i) os << (i ? ", " : "") << jstr(objects[i]);
  os << "], \"scenes\": " << scenes.size() << ", \"skipped_scenes\": " << skipped_scenes()
     << ", \"trials\": " << trials.size() << ", \"seconds\": " << jnum(seconds) << ", \"threads\": " << threads
     << ", \"parallel\": " << jstr(benchmark_parallel_name(parallel));
  double perception_s = 0.0, encoder_s = 0.0;
  scene_medians(scenes, &perception_s, &encoder_s);
  os << ", \"scene_time_s\": {\"perception_median\": " << jnum(perception_s) << ", \"encoder_median\": "
     << jnum(encoder_s) << "}, \"table\": {";
  for (size_t ti = 0; ti < types.size(); ++ti) {
    os << (ti ? ", " : "") << jstr(grasp_type_name(types[ti])) << ": {";
    for (int o = 0; o <= all; ++o) {
      os << (o ? ", " : "") << jstr(o == all ? std::string("all") : objects[static_cast<size_t>(o)]) << ": {";
      for (size_t pi = 0; pi < planners.size(); ++pi)
        os << (pi ? ", " : "") << jstr(benchmark_planner_name(planners[pi])) << ": "
           << cell_json(cell(o, planners[pi], types[ti]));
      os << "}";
    }
    os << "}";
  }
  os << "}";
  // Success ratios to the heuristic (paired bootstrap), when it ran.
  if (std::find(planners.begin(), planners.end(), BenchmarkPlanner::kHeuristic) != planners.end()) {
    os << ", \"ratio_to_heuristic\": {";
    for (size_t ti = 0; ti < types.size(); ++ti) {
      os << (ti ? ", " : "") << jstr(grasp_type_name(types[ti])) << ": {";
      bool first = true;
      for (BenchmarkPlanner p : planners) {
        if (p == BenchmarkPlanner::kHeuristic) continue;
        const BenchmarkRatio r = success_ratio(p, BenchmarkPlanner::kHeuristic, types[ti]);
        os << (first ? "" : ", ") << jstr(benchmark_planner_name(p)) << ": ";
        first = false;
        if (r.defined)
          os << "{\"ratio\": " << jnum(r.ratio) << ", \"ci95\": [" << jnum(r.lo) << ", " << jnum(r.hi)
             << "], \"scenes\": " << r.scenes << ", \"resamples\": " << r.resamples << "}";
        else
          os << "null";
      }
      os << "}";
    }
    os << "}";
  }
  os << ", \"planners\": {";
  for (size_t pi = 0; pi < planners.size(); ++pi) {
    const BenchmarkTiming tm = timing(planners[pi]);
    os << (pi ? ", " : "") << jstr(benchmark_planner_name(planners[pi])) << ": {\"time_s\": {\"median\": "
       << jnum(tm.median) << ", \"p95\": " << jnum(tm.p95) << ", \"mean\": " << jnum(tm.mean)
       << "}, \"all\": " << cell_json(planner_cell(planners[pi])) << "}";
  }
  os << "}}";
  return os.str();
}

void BenchmarkResult::write_csv(const std::string& path) const {
  std::ofstream f(path);
  VG_CHECK(f.good(), "benchmark: cannot write " << path);
  f << "object,scene,pose,type,planner,predicted,initial_predicted,outcome,held,reason,status,iterations,"
       "starts,colliding_starts,colliding_initial,seconds,initial_outcome,raised_starts,outside_bounds\n";
  for (const auto& t : trials) {
    f << csv_field(objects[static_cast<size_t>(t.object)]) << ',' << t.scene << ',' << t.pose << ','
      << grasp_type_name(t.type) << ',' << benchmark_planner_name(t.planner) << ',' << jnum(t.predicted) << ','
      << jnum(t.initial_predicted) << ',' << (t.simulated ? grasp_outcome_name(t.outcome) : "not_simulated")
      << ',' << (t.held() && t.simulated ? 1 : 0) << ',' << csv_field(t.reason) << ',' << to_string(t.status)
      << ',' << t.iterations << ',' << t.starts_run << ',' << t.colliding_starts << ',' << t.colliding_initial
      << ',' << jnum(t.seconds) << ',' << (t.simulated ? grasp_outcome_name(t.initial_outcome) : "not_simulated")
      << ',' << t.raised_starts << ',' << t.outside_bounds << '\n';
  }
  VG_CHECK(f.good(), "benchmark: error writing " << path);
}

void BenchmarkResult::write_starts_csv(const std::string& path) const {
  std::ofstream f(path);
  VG_CHECK(f.good(), "benchmark: cannot write " << path);
  long dims = 0;
  for (const auto& t : trials)
    for (const PlanStart& st : t.starts) dims = std::max(dims, static_cast<long>(st.theta.size()));
  f << "object,scene,pose,type,planner,start,initial_predicted,predicted,raised,initial_log_prior,log_prior,"
       "initial_cost,cost,iterations,lbfgsb_status,collides,chosen";
  for (const char* name : {"theta0_", "theta_"})
    for (long d = 0; d < dims; ++d) f << ',' << name << d;
  f << '\n';
  auto put_vector = [&](const Eigen::VectorXd& v) {
    for (long d = 0; d < dims; ++d) f << ',' << (d < v.size() ? jnum(v[d]) : std::string());
  };
  for (const auto& t : trials)
    for (size_t i = 0; i < t.starts.size(); ++i) {
      const PlanStart& st = t.starts[i];
      f << csv_field(objects[static_cast<size_t>(t.object)]) << ',' << t.scene << ',' << t.pose << ','
        << grasp_type_name(t.type) << ',' << benchmark_planner_name(t.planner) << ',' << st.index << ','
        << jnum(st.initial_probability) << ',' << jnum(st.probability) << ','
        << (st.probability > st.initial_probability ? 1 : 0) << ',' << jnum(st.initial_prior_log_density) << ','
        << jnum(st.prior_log_density) << ',' << jnum(st.initial_cost) << ',' << jnum(st.cost) << ','
        << st.iterations << ',' << to_string(st.status) << ',' << (st.collision ? 1 : 0) << ','
        << (static_cast<int>(i) == t.chosen_start ? 1 : 0);
      put_vector(st.theta0);
      put_vector(st.theta);
      f << '\n';
    }
  VG_CHECK(f.good(), "benchmark: error writing " << path);
}

}  // namespace voxgrasp
