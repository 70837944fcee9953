// The reconstruction-data job; see datagen_reconstruction.h.
#include "data/datagen/datagen_reconstruction.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/datagen/datagen_batches.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/view_pipeline.h"
#include "data/geometry/mesh.h"
#include "data/geometry/voxelize.h"
#include "data/io/object_identity.h"
#include "data/io/reconstruction_dataset.h"

namespace voxgrasp {

bool ReconstructionJobOptions::IsValid(std::string* why) const {
  const std::string problem = view_job_options_problem(*this);
  if (why) *why = problem;
  return problem.empty();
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
     << " views/s, " << threads_used << " threads); file has " << rows << " rows, items " << start_item + attempted
     << "/" << (shard.sharded() ? end_item : total_items)
     << (complete ? " (complete)" : " (incomplete: run again to resume)");
  if (shard.sharded()) os << "; shard " << shard.str() << " of items [" << first_item << ", " << end_item << ")";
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

// Item g, or nothing when perception failed (reason in *skip_reason).
std::optional<ReconstructionItem> make_item(const ReconstructionJobOptions& o, const SceneObject& obj,
                                            std::int64_t object, std::int64_t g, std::string* skip_reason) {
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(g));
  View view = make_view(obj, o.noise, o.perception, rng);
  if (!view) {
    *skip_reason = view.skip_reason;
    return std::nullopt;
  }
  const PerceptionResult& perceived = view.perception;
  const Scene& scene = view.scene;
  ReconstructionItem item;
  item.partial = std::move(view.partial);
  // True mesh in the estimated object frame: object <- camera <- world <- mesh.
  const Eigen::Isometry3d object_from_mesh =
      perceived.camera_from_object.inverse() * scene.camera.world_from_camera.inverse() * scene.world_from_object;
  item.full = voxelize_mesh_solid(obj.mesh, object_from_mesh, perceived.size);
  item.size = perceived.size.cast<float>();
  item.object = static_cast<std::int32_t>(object);
  item.view = g;
  return item;
}

}  // namespace

ReconstructionJobSummary run_reconstruction_job(const ReconstructionJobOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  ReconstructionJobSummary summary;
  const ViewLayout layout(object_view_counts(o));
  summary.total_items = layout.total();
  const ItemRange range = shard_items(summary.total_items, o.shard);
  summary.first_item = range.first;
  summary.end_item = range.end;
  summary.shard = o.shard;

  ReconstructionMeta meta;
  meta.shard_index = o.shard.index;
  meta.shard_count = o.shard.count;
  meta.object_names = o.mesh_paths;
  const std::vector<ObjectIdentity> identities = identify_objects(o.mesh_paths, object_scales(o), object_sources(o));
  split_identities(identities, &meta.object_sha256, &meta.object_scale, &meta.object_source);
  meta.seed = o.seed;
  meta.views_per_object = o.views_per_object;
  meta.object_views = o.object_views;
  meta.config_yaml = o.config_yaml;
  std::optional<ReconstructionWriter> writer;
  if (o.resume && std::filesystem::exists(o.out_path)) {
    writer.emplace(ReconstructionWriter::open_for_append(o.out_path, meta));
    if (writer->remade_rows() > 0 && o.progress)
      std::fprintf(
          o.progress,
          "datagen reconstruction: %lld rows of %s did not read back whole (the last run was killed while writing "
          "them); they are made again\n",
          static_cast<long long>(writer->remade_rows()), o.out_path.c_str());
  } else {
    writer.emplace(ReconstructionWriter::create(o.out_path, meta));
  }
  summary.start_item = std::max(range.first, writer->last_view() + 1);
  write_object_identities(object_identities_path(o.out_path), identities);
  summary.rows = writer->rows();

  // A view whose perception fails is skipped (no item, its reason kept); any other error is fatal
  // (run_item_batches).
  struct Made {
    std::optional<ReconstructionItem> item;
    bool skipped = false;
    std::string reason;
  };
  const auto make = [&](const SceneObject& object, std::int64_t index, std::int64_t g) {
    Made m;
    m.item = make_item(o, object, index, g, &m.reason);
    m.skipped = !m.item;
    return m;
  };
  const auto write = [&](const Made& m) { writer->append(*m.item); };
  auto status = [&] {
    std::ostringstream os;
    os << summary.skipped << " skipped";
    return os.str();
  };
  // The objects without collision meshes, 8 views per thread in a batch.
  run_view_job<Made>(ViewJob{"datagen reconstruction", 8, /*with_sim=*/false}, o, layout, &summary, make, write,
                     status);
  summary.rows = writer->rows();
  summary.complete = summary.start_item + summary.attempted == summary.end_item;
  if (summary.complete && o.shard.sharded()) writer->mark_shard_complete();
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxgrasp
