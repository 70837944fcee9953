// The grasp-data job; see datagen_grasps.h.
#include "data/datagen_grasps.h"

#include <omp.h>

#include <chrono>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/grasp_dataset.h"
#include "data/mesh.h"

namespace voxgrasp {

bool GraspJobOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (out_path.empty()) os << "out_path is empty";
  else if (mesh_paths.empty()) os << "no meshes";
  else if (!(mesh_scale > 0.0)) os << "mesh_scale must be > 0 (got " << mesh_scale << ")";
  else if (views_per_object < 1) os << "views_per_object must be >= 1 (got " << views_per_object << ")";
  else if (grasps_per_view < 1) os << "grasps_per_view must be >= 1 (got " << grasps_per_view << ")";
  else if (overhead_fraction > 1.0) os << "overhead_fraction must be <= 1 (got " << overhead_fraction << ")";
  else if (threads < 0) os << "threads must be >= 0 (got " << threads << ")";
  else if (!scene.IsValid(&sub)) os << "scene: " << sub;
  else if (!noise.IsValid(&sub)) os << "noise: " << sub;
  else if (!render.IsValid(&sub)) os << "render: " << sub;
  else if (!perception.IsValid(&sub)) os << "perception: " << sub;
  else if (!planner.IsValid(&sub)) os << sub;
  else if (!simulator.IsValid(&sub)) os << sub;
  if (why) *why = os.str();
  return os.str().empty();
}

void GraspJobOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "datagen grasps: " << why);
}

std::string GraspJobSummary::str() const {
  std::ostringstream os;
  os.precision(3);
  os << "datagen grasps: " << rows << " grasps (" << held << " held = "
     << (rows > 0 ? 100.0 * held / rows : 0.0) << "%; collision " << outcomes[1] << ", no_contact "
     << outcomes[2] << ", slipped " << outcomes[3] << ") from " << views - skipped_views << " views ("
     << skipped_views << " skipped) in " << format_duration(seconds);
  return os.str();
}

namespace {

struct ObjectData {
  TriangleMesh mesh;
  std::unique_ptr<DepthRenderer> renderer;
  std::unique_ptr<SceneSampler> sampler;
  SimObject sim;
};

struct ItemRows {
  GraspSet set;
  bool skipped = false;
  std::string reason;
  std::int64_t outcomes[4] = {0, 0, 0, 0};
};

ItemRows make_item(const GraspJobOptions& o, const ObjectData& obj, const HeuristicPlanner& planner,
                   const GraspSimulator& sim, std::int64_t g) {
  ItemRows out;
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(g));
  const Scene scene = obj.sampler->sample(rng);
  RenderOutput render = obj.renderer->render_full(scene.camera, scene.world_from_object);
  apply_sensor_noise(render.depth, scene.camera.intrinsics, o.noise, rng, &render.normals);
  PerceptionResult perceived;
  VoxelGrid grid;
  try {
    grid = perceive_and_voxelize(render.depth, scene.camera, o.perception, &perceived);
  } catch (const Error& e) {
    out.skipped = true;
    out.reason = e.what();
    return out;
  }
  const Eigen::Isometry3d world_from_object = perceived.world_from_object(scene.camera);
  const int n = o.grasps_per_view;
  GraspSet& s = out.set;
  s.rows = n;
  s.voxels.reserve(static_cast<size_t>(n) * VoxelGrid::kCells);
  for (int k = 0; k < n; ++k) {
    int type = o.overhead_fraction < 0 ? -1 : (rng.bernoulli(o.overhead_fraction) ? 1 : 0);
    PlannedGrasp p = planner.sample(perceived.size, rng, type);
    SimulationResult r = sim.simulate(obj.sim, scene.world_from_object, world_from_object, planner.to_config(p));
    s.voxels.insert(s.voxels.end(), grid.cells.begin(), grid.cells.end());
    for (int c = 0; c < 3; ++c) s.size.push_back(static_cast<float>(perceived.size[c]));
    for (int c = 0; c < p.theta.size(); ++c) s.config.push_back(static_cast<float>(p.theta[c]));
    s.label.push_back(r ? 1 : 0);
    s.type.push_back(static_cast<std::int32_t>(p.type));
    s.quality.push_back(r ? static_cast<float>(r.epsilon) : 0.0f);
    s.object.push_back(static_cast<std::int32_t>(g / o.views_per_object));
    s.scene.push_back(g);
    ++out.outcomes[static_cast<int>(r.outcome)];
  }
  return out;
}

}  // namespace

GraspJobSummary run_grasp_job(const GraspJobOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  auto hand = HandModel::load(o.hand_yaml);
  VG_CHECK(hand->grasp_dims() == kGraspConfigDim, "datagen grasps: hand '" << hand->name() << "' has "
                                                      << hand->grasp_dims() << "-D grasps, grasps.h5 stores "
                                                      << kGraspConfigDim);
  HeuristicPlanner planner(hand, o.planner);
  GraspSimulator sim(hand, o.simulator);
  GraspJobSummary summary;
  const std::int64_t num_objects = static_cast<std::int64_t>(o.mesh_paths.size());
  summary.views = num_objects * o.views_per_object;
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();

  std::vector<ObjectData> objects(static_cast<size_t>(num_objects));
  std::vector<std::string> errors(objects.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t m = 0; m < num_objects; ++m) {
    try {
      ObjectData& d = objects[static_cast<size_t>(m)];
      d.mesh = load_mesh(o.mesh_paths[static_cast<size_t>(m)], o.mesh_scale);
      d.renderer = std::make_unique<DepthRenderer>(d.mesh, o.render);
      d.sampler = std::make_unique<SceneSampler>(d.mesh, o.scene);
      d.sim = make_sim_object(d.mesh);
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(m)] = e.what();
    }
  }
  for (const auto& e : errors) VG_CHECK(e.empty(), "datagen grasps: " << e);

  GraspSetWriter writer(o.out_path);
  std::unique_ptr<Progress> progress;
  if (o.progress) progress = std::make_unique<Progress>("datagen grasps", summary.views, o.progress);
  const std::int64_t batch = 4 * threads;
  for (std::int64_t start = 0; start < summary.views; start += batch) {
    const std::int64_t end = std::min(summary.views, start + batch);
    std::vector<ItemRows> items(static_cast<size_t>(end - start));
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
    for (std::int64_t g = start; g < end; ++g)
      items[static_cast<size_t>(g - start)] =
          make_item(o, objects[static_cast<size_t>(g / o.views_per_object)], planner, sim, g);
    for (const ItemRows& it : items) {
      if (it.skipped) {
        ++summary.skipped_views;
        if (summary.first_skip_reason.empty()) summary.first_skip_reason = it.reason;
        continue;
      }
      writer.append(it.set);
      summary.rows += it.set.rows;
      for (auto l : it.set.label) summary.held += l;
      for (int k = 0; k < 4; ++k) summary.outcomes[k] += it.outcomes[k];
    }
    if (progress) progress->update(end);
  }
  writer.close();
  if (progress) progress->finish();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxgrasp
