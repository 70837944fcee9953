// Loops, bands, fans, lofts and revolved profiles; orientation by flood fill over shared edges.
#include "data/geometry/mesh_builders.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <unordered_map>

#include "core/error.h"

namespace voxgrasp {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

// Whether triangle t runs from a to b along one of its edges.
bool runs(const Eigen::Vector3i& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == a && t[(k + 1) % 3] == b) return true;
  return false;
}

Eigen::Vector3d centroid(const Loop& loop) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : loop) c += p;
  return c / double(loop.size());
}

}  // namespace

std::vector<int> add_loop(TriangleMesh& mesh, const Loop& loop) {
  std::vector<int> idx;
  idx.reserve(loop.size());
  for (const auto& p : loop) {
    idx.push_back(mesh.num_vertices());
    mesh.vertices.push_back(p);
  }
  return idx;
}

void join_loops(TriangleMesh& mesh, const std::vector<int>& a, const std::vector<int>& b,
                const std::function<bool(int)>& skip) {
  VG_CHECK(a.size() == b.size() && a.size() >= 3,
           mesh.name << ": loops of " << a.size() << " and " << b.size() << " points cannot be joined");
  const int n = static_cast<int>(a.size());
  for (int i = 0; i < n; ++i) {
    if (skip && skip(i)) continue;
    const int j = (i + 1) % n;
    mesh.triangles.emplace_back(a[i], a[j], b[j]);
    mesh.triangles.emplace_back(a[i], b[j], b[i]);
  }
}

void fan(TriangleMesh& mesh, int centre, const std::vector<int>& loop) {
  const int n = static_cast<int>(loop.size());
  for (int i = 0; i < n; ++i) mesh.triangles.emplace_back(centre, loop[i], loop[(i + 1) % n]);
}

TriangleMesh make_loft(const std::vector<Loop>& rings, const std::string& name) {
  TriangleMesh m;
  m.name = name;
  VG_CHECK(rings.size() >= 2, name << ": a loft needs at least 2 rings (got " << rings.size() << ")");
  size_t n = 0;
  for (size_t i = 0; i < rings.size(); ++i) {
    const bool end = i == 0 || i + 1 == rings.size();
    if (end && rings[i].size() == 1) continue;
    if (n == 0) n = rings[i].size();
    VG_CHECK(rings[i].size() == n && n >= 3,
             name << ": loft ring " << i << " has " << rings[i].size() << " points, expected " << n << " (>= 3)");
  }
  VG_CHECK(n >= 3, name << ": a loft needs a ring of at least 3 points");
  std::vector<std::vector<int>> idx;
  for (const Loop& r : rings) idx.push_back(add_loop(m, r));
  for (size_t i = 0; i + 1 < rings.size(); ++i) {
    if (idx[i].size() == 1) fan(m, idx[i][0], idx[i + 1]);
    else if (idx[i + 1].size() == 1) fan(m, idx[i + 1][0], idx[i]);
    else join_loops(m, idx[i], idx[i + 1]);
  }
  for (size_t i : {size_t(0), rings.size() - 1})
    if (idx[i].size() > 1) {
      const int c = m.num_vertices();
      m.vertices.push_back(centroid(rings[i]));
      fan(m, c, idx[i]);
    }
  orient_outward(m);
  return m;
}

TriangleMesh make_revolved(const std::vector<Eigen::Vector2d>& profile, int segments, const std::string& name) {
  VG_CHECK(segments >= 3, name << ": segments " << segments << " must be >= 3");
  VG_CHECK(profile.size() >= 3 && profile.front().x() == 0 && profile.back().x() == 0,
           name << ": a revolved profile needs >= 3 points, the first and last on the axis (r = 0)");
  const std::vector<double> angles = uniform_angles(segments);
  std::vector<Loop> rings;
  for (size_t i = 0; i < profile.size(); ++i) {
    const Eigen::Vector2d& p = profile[i];
    const bool end = i == 0 || i + 1 == profile.size();
    VG_CHECK(end || p.x() > 0, name << ": profile point " << i << " has r = " << p.x() << " (must be > 0)");
    rings.push_back(end ? Loop{Eigen::Vector3d(0, 0, p.y())} : circle_loop(p.x(), p.y(), angles));
  }
  return make_loft(rings, name);
}

std::vector<Eigen::Vector2d> refine_polyline(const std::vector<Eigen::Vector2d>& points, double max_step) {
  VG_CHECK(max_step > 0, "refine_polyline: max_step " << max_step << " must be > 0");
  std::vector<Eigen::Vector2d> out;
  for (size_t i = 0; i < points.size(); ++i) {
    if (i > 0) {
      const int pieces = std::max(1, int(std::ceil((points[i] - points[i - 1]).norm() / max_step)));
      for (int k = 1; k < pieces; ++k) out.push_back(points[i - 1] + (points[i] - points[i - 1]) * double(k) / pieces);
    }
    out.push_back(points[i]);
  }
  return out;
}

std::vector<double> uniform_angles(int n) {
  std::vector<double> a(n);
  for (int j = 0; j < n; ++j) a[j] = 2 * kPi * j / n;
  return a;
}

std::vector<double> add_rectangle_corners(std::vector<double> angles, double hx, double hy) {
  const double c = std::atan2(hy, hx);
  for (double a : {c, kPi - c, kPi + c, 2 * kPi - c}) angles.push_back(a);
  for (double& a : angles) a = std::fmod(std::fmod(a, 2 * kPi) + 2 * kPi, 2 * kPi);
  std::sort(angles.begin(), angles.end());
  std::vector<double> out;
  for (double a : angles)
    if (out.empty() || a - out.back() > 1e-9) out.push_back(a);
  if (out.size() > 1 && out.front() + 2 * kPi - out.back() <= 1e-9) out.pop_back();
  return out;
}

Loop circle_loop(double radius, double z, const std::vector<double>& angles) {
  Loop l;
  for (double a : angles) l.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  return l;
}

Loop rectangle_loop(double hx, double hy, double z, const std::vector<double>& angles) {
  Loop l;
  for (double a : angles) {
    const double c = std::cos(a), s = std::sin(a);
    // Distance along the ray to the first side it meets.
    const double t =
        std::min(std::abs(c) > 1e-15 ? hx / std::abs(c) : INFINITY, std::abs(s) > 1e-15 ? hy / std::abs(s) : INFINITY);
    l.emplace_back(t * c, t * s, z);
  }
  return l;
}

Loop lerp_loop(const Loop& a, const Loop& b, double t) {
  VG_CHECK(a.size() == b.size(), "lerp_loop: loops of " << a.size() << " and " << b.size() << " points");
  Loop l(a.size());
  for (size_t i = 0; i < a.size(); ++i) l[i] = (1 - t) * a[i] + t * b[i];
  return l;
}

void orient_outward(TriangleMesh& m) {
  std::unordered_map<std::uint64_t, std::vector<int>> edge_tris;
  for (int t = 0; t < m.num_triangles(); ++t)
    for (int k = 0; k < 3; ++k) edge_tris[edge_key(m.triangles[t][k], m.triangles[t][(k + 1) % 3])].push_back(t);
  for (const auto& [key, tris] : edge_tris)
    VG_CHECK(tris.size() <= 2, m.name << ": an edge is shared by " << tris.size() << " triangles (non-manifold)");
  std::vector<char> seen(m.triangles.size(), 0);
  for (int start = 0; start < m.num_triangles(); ++start) {
    if (seen[start]) continue;
    seen[start] = 1;
    std::deque<int> queue{start};
    while (!queue.empty()) {
      const int t = queue.front();
      queue.pop_front();
      for (int k = 0; k < 3; ++k) {
        const int a = m.triangles[t][k], b = m.triangles[t][(k + 1) % 3];
        for (int u : edge_tris[edge_key(a, b)]) {
          if (u == t) continue;
          // A consistent neighbour runs the shared edge the other way (b to a).
          const bool same_way = runs(m.triangles[u], a, b);
          if (!seen[u]) {
            if (same_way) std::swap(m.triangles[u][1], m.triangles[u][2]);
            seen[u] = 1;
            queue.push_back(u);
          } else {
            VG_CHECK(!same_way, m.name << ": the surface cannot be oriented consistently (non-orientable piece)");
          }
        }
      }
    }
  }
  if (mesh_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

int remove_unused_vertices(TriangleMesh& m) {
  std::vector<int> map(m.vertices.size(), -1);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) map[t[k]] = 0;
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < map.size(); ++i)
    if (map[i] == 0) {
      map[i] = static_cast<int>(kept.size());
      kept.push_back(m.vertices[i]);
    }
  const int removed = m.num_vertices() - static_cast<int>(kept.size());
  m.vertices = std::move(kept);
  for (auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) t[k] = map[t[k]];
  return removed;
}

void center_and_scale(TriangleMesh& m, double largest) {
  VG_CHECK(largest > 0, m.name << ": largest extent " << largest << " must be > 0");
  const Eigen::AlignedBox3d box = m.bounds();
  VG_CHECK(!box.isEmpty() && box.sizes().maxCoeff() > 0, m.name << ": an empty or flat mesh cannot be scaled");
  const Eigen::Vector3d c = box.center();
  const double s = largest / box.sizes().maxCoeff();
  for (auto& v : m.vertices) v = (v - c) * s;
}

}  // namespace voxgrasp
