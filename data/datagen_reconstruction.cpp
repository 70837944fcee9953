// The reconstruction-data job; see datagen_reconstruction.h.
#include "data/datagen_reconstruction.h"

#include <omp.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/datagen_batches.h"
#include "data/mesh.h"
#include "data/reconstruction_dataset.h"
#include "data/scene_objects.h"
#include "data/voxelize.h"

namespace voxgrasp {

bool ReconstructionJobOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (out_path.empty()) os << "out_path is empty";
  else if (mesh_paths.empty()) os << "no meshes";
  else if (!(mesh_scale > 0.0)) os << "mesh_scale must be > 0 (got " << mesh_scale << ")";
  else if (views_per_object < 1) os << "views_per_object must be >= 1 (got " << views_per_object << ")";
  else if (max_items < -1) os << "max_items must be -1 (all) or >= 0 (got " << max_items << ")";
  else if (batch_size < 0) os << "batch_size must be >= 0 (got " << batch_size << ")";
  else if (threads < 0) os << "threads must be >= 0 (got " << threads << ")";
  else if (!scene.IsValid(&sub)) os << "scene: " << sub;
  else if (!noise.IsValid(&sub)) os << "noise: " << sub;
  else if (!render.IsValid(&sub)) os << "render: " << sub;
  else if (!perception.IsValid(&sub)) os << "perception: " << sub;
  if (why) *why = os.str();
  return os.str().empty();
}

void ReconstructionJobOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "datagen reconstruction: " << why);
}

std::string ReconstructionJobSummary::str() const {
  std::ostringstream os;
  os.precision(3);
  os << "datagen reconstruction: " << written << " rows written, " << skipped << " views skipped of " << attempted
     << " attempted in " << format_duration(seconds) << " (" << (seconds > 0 ? attempted / seconds : 0.0)
     << " views/s, " << threads_used << " threads); file has " << rows << " rows, items " << start_item + attempted << "/" << total_items
     << (complete ? " (complete)" : " (incomplete: run again to resume)");
  return os.str();
}

std::vector<std::string> list_mesh_files(const std::string& folder) {
  namespace fs = std::filesystem;
  VG_CHECK(fs::is_directory(folder), "meshes: " << folder << " is not a folder");
  static const std::vector<std::string> exts{".obj", ".ply", ".stl", ".off", ".dae", ".glb", ".gltf", ".fbx"};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (std::find(exts.begin(), exts.end(), ext) != exts.end()) out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  VG_CHECK(!out.empty(), "meshes: no mesh files (obj, ply, stl, off, dae, glb, gltf, fbx) in " << folder);
  return out;
}

namespace {

// Everything needed to make the items of one object; immutable after construction, shared by threads.
// Item g, or nothing when perception failed (reason in *skip_reason).
std::optional<ReconstructionItem> make_item(const ReconstructionJobOptions& o, const SceneObject& obj,
                                            std::int64_t g, std::string* skip_reason) {
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(g));
  const Scene scene = obj.sampler->sample(rng);
  RenderOutput render = obj.renderer->render_full(scene.camera, scene.world_from_object);
  apply_sensor_noise(render.depth, scene.camera.intrinsics, o.noise, rng, &render.normals);
  PerceptionResult perceived;
  ReconstructionItem item;
  try {
    item.partial = perceive_and_voxelize(render.depth, scene.camera, o.perception, &perceived);
  } catch (const Error& e) {
    *skip_reason = e.what();
    return std::nullopt;
  }
  // True mesh in the estimated object frame: object <- camera <- world <- mesh.
  const Eigen::Isometry3d object_from_mesh =
      perceived.camera_from_object.inverse() * scene.camera.world_from_camera.inverse() * scene.world_from_object;
  item.full = voxelize_mesh_solid(obj.mesh, object_from_mesh, perceived.size);
  item.size = perceived.size.cast<float>();
  item.object = static_cast<std::int32_t>(g / o.views_per_object);
  item.view = g;
  return item;
}

}  // namespace

ReconstructionJobSummary run_reconstruction_job(const ReconstructionJobOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ReconstructionJobSummary summary;
  const std::int64_t num_objects = static_cast<std::int64_t>(o.mesh_paths.size());
  summary.total_items = num_objects * o.views_per_object;

  ReconstructionMeta meta;
  meta.object_names = o.mesh_paths;
  meta.seed = o.seed;
  meta.views_per_object = o.views_per_object;
  meta.config_yaml = o.config_yaml;
  std::optional<ReconstructionWriter> writer;
  if (o.resume && std::filesystem::exists(o.out_path)) {
    writer.emplace(ReconstructionWriter::open_for_append(o.out_path, meta));
  } else {
    writer.emplace(ReconstructionWriter::create(o.out_path, meta));
  }
  summary.start_item = writer->last_view() + 1;
  summary.rows = writer->rows();

  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();
  const int batch = o.batch_size > 0 ? o.batch_size : 8 * threads;
  std::unique_ptr<Progress> progress;
  if (o.progress) {
    progress = std::make_unique<Progress>("datagen reconstruction", summary.total_items, o.progress);
    progress->resume_from(summary.start_item);
  }

  // Meshes, renderers and samplers of the objects still to do (loaded in parallel, once).
  const std::int64_t first_object = summary.total_items > 0 ? summary.start_item / o.views_per_object : 0;
  const std::vector<SceneObject> objects = load_scene_objects(o.mesh_paths, o.mesh_scale, o.render, o.scene,
                                                              /*with_sim=*/false, first_object, threads,
                                                              "datagen reconstruction");

  auto status = [&] {
    std::ostringstream os;
    os << summary.skipped << " skipped";
    return os.str();
  };
  // A view whose perception fails is skipped (no item, its reason kept); any other error is fatal
  // (run_item_batches).
  struct Made {
    std::optional<ReconstructionItem> item;
    std::string skip_reason;
  };
  const auto make = [&](std::int64_t g) {
    Made m;
    m.item = make_item(o, objects[static_cast<size_t>(g / o.views_per_object)], g, &m.skip_reason);
    return m;
  };
  const auto limit = [&](std::int64_t begin) {
    return end_within_max_items(begin, o.max_items, summary.written, summary.total_items);
  };
  const auto take = [&](std::int64_t, const Made& m) {
    ++summary.attempted;
    if (m.item) {
      writer->append(*m.item);
      ++summary.written;
    } else {
      ++summary.skipped;
      if (summary.first_skip_reason.empty()) summary.first_skip_reason = m.skip_reason;
    }
    return o.max_items < 0 || summary.written < o.max_items;
  };
  const auto after_batch = [&](std::int64_t end) {
    if (progress && end < summary.total_items) progress->update(end, status());  // finish() draws the last line
  };
  const ItemBatches batches{"datagen reconstruction", summary.start_item, summary.total_items, batch, threads};
  summary.threads_used = run_item_batches<Made>(batches, make, limit, take, after_batch);
  summary.rows = writer->rows();
  summary.complete = summary.start_item + summary.attempted == summary.total_items;
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) {
    progress->update(summary.start_item + summary.attempted, status());
    progress->finish();
  }
  return summary;
}

}  // namespace voxgrasp
