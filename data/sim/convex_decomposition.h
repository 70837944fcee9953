// Convex decomposition of an object mesh into convex parts for a physics engine's collision
// geometry (MuJoCo takes each part as a vertex cloud and builds its hull). A watertight mesh
// close to convex is its own hull; a concave one is split by HACD (Mamou's hierarchical
// approximate convex decomposition, from Bullet's extras; its headers stay in the .cpp); an open
// mesh falls back to its hull with a warning. Results can be cached on disk by a key.
// Mesh frame, metres throughout.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"

namespace voxgrasp {

struct DecompositionOptions {
  double convex_ratio = 0.9;  // mesh volume / hull volume at or above which the hull alone is used
  // Upper bound on the parts. HACD merges surface patches while the merged patch's concavity
  // stays below `concavity` (its own minimum cluster count is set to 1, so simple shapes get few
  // parts); when it stops above max_parts clusters, the two touching clusters whose joint hull
  // adds the least volume are merged, again and again, until it holds.
  int max_parts = 16;
  // Largest concavity a part may hide, metres: how far the mesh surface may lie inside the part's
  // hull. 5 mm keeps a mug's cavity and handle hole (cm-sized) open for 5–30 cm objects while a
  // gentle curve stays one part. Passed to HACD in its normalised units (diagonal 2000).
  double concavity = 0.005;
  int max_vertices_per_part = 64;  // a larger part hull keeps its best-spread extreme points
  // Meshes above this many triangles are first simplified by vertex clustering on a grid (HACD
  // is slow on big scans); the parts then take the original vertices of their clustered ones.
  int max_triangles = 3000;
  bool IsValid(std::string* why) const;
};

struct ConvexPart {
  std::vector<Eigen::Vector3d> vertices;  // [V] hull vertices, mesh frame, metres (4 <= V <= max_vertices_per_part)
};

struct ConvexDecomposition {
  std::vector<ConvexPart> parts;
  std::string method;        // "hull" (convex enough), "hacd", or "hull_fallback" (open mesh or HACD failed)
  std::string warning;       // non-empty for a fallback, says why
  double mesh_volume = 0.0;  // |enclosed volume|, m^3 (only indicative for an open mesh)
  double hull_volume = 0.0;  // volume of the mesh's convex hull, m^3
  bool from_cache = false;   // read from decompose_convex_cached's file (not part of the result)
  std::string str() const;   // one line for logs
};

// Rules: a mesh with no volume (no 4 vertices off one plane, or a hull volume ~0, e.g. one
// triangle or a flat square) throws "mesh '<name>' has no volume ...". An open mesh (boundary
// edges in inspect_mesh) gives its convex hull, method "hull_fallback", with a warning. A closed
// mesh with |volume| / hull volume >= convex_ratio gives one part, its hull (method "hull");
// otherwise HACD (method "hacd"; when HACD fails, the hull again as "hull_fallback"). A closed
// mesh with a few non-manifold edges (edges of 3+ triangles) counts as closed: many real scans
// have one or two (the YCB cups, clamps and the wrench), and their hull would fill a cup. Parts
// with less than 1e-4 of the hull volume are dropped. Deterministic. Throws for invalid options.
ConvexDecomposition decompose_convex(const TriangleMesh& mesh, const DecompositionOptions& options = {});

// decompose_convex, cached under cache_dir (created if missing) in a file named by the SHA-256 of
// `key`, the options and the file format version. `key` must identify the geometry (e.g. the mesh
// file's SHA-256, or a generated object's description). A corrupt or truncated cache file is
// recomputed and rewritten, never trusted; files are written to a temporary name and renamed, so
// concurrent threads and processes never read half a file. Throws naming the path when the
// folder cannot be created or the file cannot be written.
ConvexDecomposition decompose_convex_cached(const TriangleMesh& mesh, const std::string& key,
                                            const DecompositionOptions& options, const std::string& cache_dir);
// The cache file decompose_convex_cached uses for these arguments.
std::string decomposition_cache_path(const std::string& key, const DecompositionOptions& options,
                                     const std::string& cache_dir);

}  // namespace voxgrasp
