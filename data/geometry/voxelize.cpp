// Voxelization: points (partial view) and solid meshes by ray parity along three axes.
#include "data/geometry/voxelize.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace voxgrasp {

VoxelGrid voxelize_points(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& size) {
  const VoxelMapping map = VoxelMapping::from_size(size);
  VoxelGrid g;
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3i c = map.cell_of(p);
    if (VoxelGrid::in_bounds(c.x(), c.y(), c.z())) g.at(c.x(), c.y(), c.z()) = 1;
  }
  return g;
}

VoxelGrid voxelize_mesh_solid(const TriangleMesh& mesh, const Eigen::Isometry3d& object_from_mesh,
                              const Eigen::Vector3d& size) {
  VG_CHECK(!mesh.triangles.empty(), "voxelize_mesh_solid: mesh '" << mesh.name << "' has no triangles");
  const VoxelMapping map = VoxelMapping::from_size(size);
  constexpr int N = VoxelGrid::kSize;
  const double s = map.voxel_size;
  std::vector<Eigen::Vector3d> v(mesh.vertices.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = object_from_mesh * mesh.vertices[i];

  std::vector<std::uint8_t> inside_votes(VoxelGrid::kCells, 0), valid_votes(VoxelGrid::kCells, 0);
  // Tiny irrational offsets of the column lines keep them off shared edges and vertices.
  const double jitter_b = 1.3183e-4 * s, jitter_c = 2.7391e-4 * s;
  std::vector<std::vector<double>> crossings(N * N);
  for (int axis = 0; axis < 3; ++axis) {
    const int ba = (axis + 1) % 3, ca = (axis + 2) % 3;
    for (auto& c : crossings) c.clear();
    auto col_coord = [&](int idx, int ax, double jitter) { return map.origin[ax] + (idx + 0.5) * s + jitter; };
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3d& p0 = v[t[0]];
      const Eigen::Vector3d& p1 = v[t[1]];
      const Eigen::Vector3d& p2 = v[t[2]];
      const double b0 = p0[ba], b1 = p1[ba], b2 = p2[ba], c0 = p0[ca], c1 = p1[ca], c2 = p2[ca];
      const double det = (b1 - b0) * (c2 - c0) - (b2 - b0) * (c1 - c0);
      if (std::abs(det) < 1e-30) continue;  // parallel to the columns
      const int bi0 = std::max(0, int(std::floor((std::min({b0, b1, b2}) - map.origin[ba]) / s - 0.5)));
      const int bi1 = std::min(N - 1, int(std::ceil((std::max({b0, b1, b2}) - map.origin[ba]) / s - 0.5)));
      const int ci0 = std::max(0, int(std::floor((std::min({c0, c1, c2}) - map.origin[ca]) / s - 0.5)));
      const int ci1 = std::min(N - 1, int(std::ceil((std::max({c0, c1, c2}) - map.origin[ca]) / s - 0.5)));
      for (int bi = bi0; bi <= bi1; ++bi) {
        const double pb = col_coord(bi, ba, jitter_b);
        for (int ci = ci0; ci <= ci1; ++ci) {
          const double pc = col_coord(ci, ca, jitter_c);
          // Barycentric coordinates of the column in the triangle's projection.
          const double l1 = ((pb - b0) * (c2 - c0) - (b2 - b0) * (pc - c0)) / det;
          const double l2 = ((b1 - b0) * (pc - c0) - (pb - b0) * (c1 - c0)) / det;
          const double l0 = 1.0 - l1 - l2;
          if (l0 < 0 || l1 < 0 || l2 < 0) continue;
          crossings[bi * N + ci].push_back(l0 * p0[axis] + l1 * p1[axis] + l2 * p2[axis]);
        }
      }
    }
    for (int bi = 0; bi < N; ++bi)
      for (int ci = 0; ci < N; ++ci) {
        auto& xs = crossings[bi * N + ci];
        if (xs.size() % 2 != 0) continue;  // a hole on this column: this axis abstains
        std::sort(xs.begin(), xs.end());
        size_t next = 0;
        for (int a = 0; a < N; ++a) {
          const double x = map.origin[axis] + (a + 0.5) * s;
          while (next < xs.size() && xs[next] < x) ++next;
          int l[3];
          l[axis] = a, l[ba] = bi, l[ca] = ci;
          const int idx = VoxelGrid::index(l[0], l[1], l[2]);
          ++valid_votes[idx];
          if (next % 2 == 1) ++inside_votes[idx];
        }
      }
  }
  VoxelGrid g;
  for (int i = 0; i < VoxelGrid::kCells; ++i) g.cells[i] = valid_votes[i] > 0 && 2 * inside_votes[i] > valid_votes[i];
  return g;
}

}  // namespace voxgrasp
