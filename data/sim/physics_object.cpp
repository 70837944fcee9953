// PhysicsObject from a mesh; see physics_object.h.
#include "data/sim/physics_object.h"

#include <cmath>

#include "core/error.h"
#include "core/sha256.h"
#include "data/geometry/convex_hull.h"

namespace voxgrasp {

namespace {

// SHA-256 of the geometry itself (vertex coordinates and triangle indices as stored).
std::string geometry_key(const TriangleMesh& mesh) {
  std::string bytes;
  bytes.reserve(mesh.vertices.size() * 3 * sizeof(double) + mesh.triangles.size() * 3 * sizeof(int));
  for (const auto& v : mesh.vertices) bytes.append(reinterpret_cast<const char*>(v.data()), 3 * sizeof(double));
  for (const auto& t : mesh.triangles) bytes.append(reinterpret_cast<const char*>(t.data()), 3 * sizeof(int));
  return sha256_hex(bytes);
}

}  // namespace

PhysicsObject make_physics_object(const TriangleMesh& mesh, const DecompositionOptions& options,
                                  const std::string& cache_dir) {
  const ConvexDecomposition parts = cache_dir.empty()
                                        ? decompose_convex(mesh, options)
                                        : decompose_convex_cached(mesh, geometry_key(mesh), options, cache_dir);
  PhysicsObject o;
  o.name = mesh.name;
  o.decomposition = parts.method;
  o.warning = parts.warning;
  for (const auto& p : parts.parts) o.parts.push_back(p.vertices);
  // The solid the mass comes from: the mesh when it is closed, else its hull.
  const TriangleMesh solid = parts.method == "hull_fallback" ? convex_hull(mesh.vertices) : mesh;
  o.volume = std::abs(mesh_volume(solid));
  VG_CHECK(o.volume > 1e-9, "mesh '" << mesh.name << "' has no volume (" << o.volume << " m^3)");
  o.center_of_mass = mesh_center_of_mass(solid);
  o.inertia_per_density = mesh_inertia(solid);
  return o;
}

}  // namespace voxgrasp
