// Hole filling of scanned meshes; see mesh_repair.h.
#include "data/geometry/mesh_repair.h"

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

namespace voxgrasp {

HoleRepair close_holes(TriangleMesh& mesh) {
  HoleRepair r;
  // Undirected edge → the number of triangles using it.
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  // A boundary edge a→b (as its one triangle runs it) is the hole's edge b→a.
  std::multimap<int, int> hole_next;  // vertex → next vertex along a hole
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (uses[std::minmax(a, b)] == 1) hole_next.emplace(b, a);
    }
  const int boundary = static_cast<int>(hole_next.size());
  int on_loops = 0;
  // One loop filled: a new vertex at its centroid and a fan of triangles to it.
  const auto fill = [&](const std::vector<int>& loop) {
    if (loop.size() < 3) return;
    on_loops += static_cast<int>(loop.size());
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int v : loop) centre += mesh.vertices[static_cast<size_t>(v)];
    centre /= static_cast<double>(loop.size());
    const int c = mesh.num_vertices();
    mesh.vertices.push_back(centre);
    for (size_t i = 0; i < loop.size(); ++i) mesh.triangles.emplace_back(loop[i], loop[(i + 1) % loop.size()], c);
    ++r.holes_closed;
    r.triangles_added += static_cast<int>(loop.size());
  };
  while (!hole_next.empty()) {
    // Follow hole edges from the first one left, using each once, until the walk returns to its
    // start. Where it meets a vertex of its own again (two holes touching at a vertex), the part
    // since that vertex is a loop of its own, filled on its own, so every fill stays manifold.
    const int start = hole_next.begin()->first;
    std::vector<int> loop{start};
    bool closed = false;
    for (auto it = hole_next.find(start); it != hole_next.end(); it = hole_next.find(loop.back())) {
      const int next = it->second;
      hole_next.erase(it);
      if (next == start) {
        closed = true;
        break;
      }
      const auto again = std::find(loop.begin() + 1, loop.end(), next);
      if (again != loop.end()) {
        fill(std::vector<int>(again, loop.end()));
        loop.erase(again + 1, loop.end());
        continue;
      }
      loop.push_back(next);
    }
    if (closed) fill(loop);
  }
  r.open_edges_left = boundary - on_loops;
  return r;
}

}  // namespace voxgrasp
