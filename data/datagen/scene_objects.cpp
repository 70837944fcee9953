// Loading a job's objects once, in parallel; see scene_objects.h.
#include "data/datagen/scene_objects.h"

#include <algorithm>
#include <exception>

#include "core/error.h"
#include "data/geometry/mesh_repair.h"
#include "data/render/mesh_file.h"

namespace voxgrasp {

void check_metre_extent(const TriangleMesh& mesh, double scale) {
  const double extent = mesh.bounds().sizes().maxCoeff();
  VG_CHECK(extent <= kMaxObjectExtent, "mesh '" << mesh.name << "' is " << extent << " m across at scale " << scale
                                                << ": more than " << kMaxObjectExtent
                                                << " m suggests a file in millimetres; give its objects.sources entry "
                                                   "'units: mm' (or 'scale: 0.001')");
}

std::vector<SceneObject> load_scene_objects(const std::vector<std::string>& mesh_paths,
                                            const std::vector<double>& scales, const RenderOptions& render,
                                            const SceneSamplerOptions& scene, bool with_sim, std::int64_t first,
                                            int threads, const std::string& who, std::int64_t end) {
  const std::int64_t n = static_cast<std::int64_t>(mesh_paths.size());
  VG_CHECK(scales.size() == 1 || static_cast<std::int64_t>(scales.size()) == n,
           who << ": " << scales.size() << " mesh scales for " << n << " meshes");
  const std::int64_t stop = end < 0 ? n : std::min(end, n);
  std::vector<SceneObject> objects(static_cast<size_t>(n));
  std::vector<std::string> errors(objects.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t m = first; m < stop; ++m) {
    try {
      SceneObject& d = objects[static_cast<size_t>(m)];
      d.mesh = load_mesh(mesh_paths[static_cast<size_t>(m)], scales[scales.size() == 1 ? 0 : static_cast<size_t>(m)]);
      check_metre_extent(d.mesh, scales[scales.size() == 1 ? 0 : static_cast<size_t>(m)]);
      d.repair = close_holes(d.mesh);
      d.renderer = std::make_unique<DepthRenderer>(d.mesh, render);
      d.sampler = std::make_unique<SceneSampler>(d.mesh, scene);
      if (with_sim) d.sim = make_sim_object(d.mesh);
    } catch (const std::exception& e) {
      errors[static_cast<size_t>(m)] = e.what();
    }
  }
  for (const auto& e : errors) VG_CHECK(e.empty(), who << ": " << e);
  return objects;
}

}  // namespace voxgrasp
