// Meshes: OBJ export, mass properties (volume, centre of mass, inertia), welding and the
// watertightness report.
#include "data/geometry/mesh.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "core/error.h"

namespace voxgrasp {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

std::string MeshReport::str() const {
  std::ostringstream os;
  os << triangles << " triangles";
  if (removed_degenerate) os << " (" << removed_degenerate << " degenerate)";
  os << ", " << (watertight ? "watertight" : "not watertight") << " (" << boundary_edges << " boundary, "
     << nonmanifold_edges << " non-manifold edges)"
     << ", volume " << volume * 1e6 << " cm^3";
  if (!bounds.isEmpty()) {
    Eigen::Vector3d e = bounds.sizes();
    os << ", extent " << e.x() << " x " << e.y() << " x " << e.z() << " m";
  }
  os << ", COM (" << center_of_mass.x() << ", " << center_of_mass.y() << ", " << center_of_mass.z() << ")";
  return os.str();
}

namespace {

double triangle_area2(const TriangleMesh& m, const Eigen::Vector3i& t) {
  return (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
}

bool is_degenerate(const TriangleMesh& m, const Eigen::Vector3i& t, double min_area) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  return 0.5 * triangle_area2(m, t) < min_area;
}

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b);
}

}  // namespace

void save_obj(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream os(path);
  VG_CHECK(os.good(), "save_obj: cannot write '" << path << "'");
  os.precision(9);
  os << "# voxgrasp mesh " << mesh.name << "\n";
  for (const auto& v : mesh.vertices) os << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : mesh.triangles) os << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  VG_CHECK(os.good(), "save_obj: error while writing '" << path << "'");
}

double mesh_volume(const TriangleMesh& mesh) {
  double v6 = 0.0;
  for (const auto& t : mesh.triangles) v6 += mesh.vertices[t[0]].dot(mesh.vertices[t[1]].cross(mesh.vertices[t[2]]));
  return v6 / 6.0;
}

Eigen::Vector3d mesh_center_of_mass(const TriangleMesh& mesh) {
  VG_CHECK(!mesh.vertices.empty(), "mesh_center_of_mass: mesh '" << mesh.name << "' is empty");
  // Reference point near the mesh reduces cancellation for meshes far from the origin.
  const Eigen::Vector3d ref = mesh.bounds().center();
  double vol6 = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double area = 0.0;
  Eigen::Vector3d area_moment = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref, c = mesh.vertices[t[2]] - ref;
    const double d = a.dot(b.cross(c));  // 6 x signed tetra volume (ref, a, b, c)
    vol6 += d;
    moment += d * (a + b + c) / 4.0;
    const double ar = 0.5 * (b - a).cross(c - a).norm();
    area += ar;
    area_moment += ar * (a + b + c) / 3.0;
  }
  const Eigen::Vector3d ext = mesh.bounds().sizes();
  const double scale3 = std::max(ext.prod(), 1e-300);
  if (std::abs(vol6) > 1e-9 * 6.0 * scale3 && std::abs(vol6) > 0) return ref + moment / vol6;
  if (area > 0) return ref + area_moment / area;
  return ref;
}

Eigen::Matrix3d mesh_inertia(const TriangleMesh& mesh) {
  VG_CHECK(!mesh.triangles.empty(), "mesh_inertia: mesh '" << mesh.name << "' has no triangles");
  // Second moments about a reference point near the mesh (less cancellation far from the origin).
  // Tetrahedron (ref, a, b, c) with d = det[a b c]: volume d/6 and
  // ∫ x xᵀ dV = d/120 (a aᵀ + b bᵀ + c cᵀ + s sᵀ), s = a + b + c.
  const Eigen::Vector3d ref = mesh.bounds().center();
  double vol6 = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]] - ref, b = mesh.vertices[t[1]] - ref, c = mesh.vertices[t[2]] - ref;
    const double d = a.dot(b.cross(c));
    const Eigen::Vector3d s = a + b + c;
    vol6 += d;
    moment += d * s / 4.0;
    second += d * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  const Eigen::Vector3d ext = mesh.bounds().sizes();
  VG_CHECK(std::abs(vol6) > 1e-9 * 6.0 * std::max(ext.prod(), 1e-300),
           "mesh_inertia: mesh '" << mesh.name << "' encloses no volume (" << vol6 / 6.0 << " m^3, extent " << ext.x()
                                  << " x " << ext.y() << " x " << ext.z() << " m)");
  const double volume = vol6 / 6.0;
  const Eigen::Vector3d com = moment / vol6;  // relative to ref; the sign cancels
  // Covariance about the centre of mass, positive whatever the winding.
  Eigen::Matrix3d cov = second / 120.0 - volume * com * com.transpose();
  if (volume < 0) cov = -cov;
  Eigen::Matrix3d inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  return 0.5 * (inertia + inertia.transpose());
}

int remove_degenerate_triangles(TriangleMesh& mesh, double min_area) {
  const size_t before = mesh.triangles.size();
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(before);
  for (const auto& t : mesh.triangles)
    if (!is_degenerate(mesh, t, min_area)) kept.push_back(t);
  mesh.triangles.swap(kept);
  return static_cast<int>(before - mesh.triangles.size());
}

int weld_vertices(TriangleMesh& mesh, double tolerance) {
  // Hash positions quantised to the tolerance (exact equality when tolerance == 0).
  struct Key {
    std::int64_t x, y, z;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z; }
  };
  struct Hash {
    // Unsigned arithmetic: the products wrap (signed ones overflowed, undefined behaviour that
    // UndefinedBehaviorSanitizer reported for the bit patterns of exact keys).
    size_t operator()(const Key& k) const {
      return static_cast<size_t>(static_cast<std::uint64_t>(k.x) * 73856093u ^
                                 static_cast<std::uint64_t>(k.y) * 19349663u ^
                                 static_cast<std::uint64_t>(k.z) * 83492791u);
    }
  };
  std::unordered_map<Key, int, Hash> index;
  index.reserve(mesh.vertices.size() * 2);
  std::vector<int> remap(mesh.vertices.size());
  std::vector<Eigen::Vector3d> unique;
  unique.reserve(mesh.vertices.size());
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& v = mesh.vertices[i];
    Key key;
    if (tolerance > 0) {
      key = {std::llround(v.x() / tolerance), std::llround(v.y() / tolerance), std::llround(v.z() / tolerance)};
    } else {
      std::int64_t bits[3];
      for (int d = 0; d < 3; ++d) {
        double c = v[d] == 0.0 ? 0.0 : v[d];  // -0 == +0
        std::memcpy(&bits[d], &c, sizeof(double));
      }
      key = {bits[0], bits[1], bits[2]};
    }
    auto [it, inserted] = index.emplace(key, static_cast<int>(unique.size()));
    if (inserted) unique.push_back(v);
    remap[i] = it->second;
  }
  mesh.vertices.swap(unique);
  for (auto& t : mesh.triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
  return remove_degenerate_triangles(mesh, 0.0);
}

MeshReport inspect_mesh(const TriangleMesh& mesh) {
  MeshReport r;
  TriangleMesh m = mesh;
  weld_vertices(m, 0.0);  // topology by position
  const int before = static_cast<int>(mesh.triangles.size());
  remove_degenerate_triangles(m);
  r.triangles = m.num_triangles();
  r.removed_degenerate = before - r.triangles;
  std::unordered_map<std::uint64_t, int> edges;
  edges.reserve(m.triangles.size() * 2);
  for (const auto& t : m.triangles)
    for (int e = 0; e < 3; ++e) ++edges[edge_key(t[e], t[(e + 1) % 3])];
  bool manifold = true;
  for (const auto& [k, n] : edges) {
    if (n == 1) ++r.boundary_edges;
    if (n > 2) ++r.nonmanifold_edges;
    if (n != 2) manifold = false;
  }
  r.watertight = manifold && !m.triangles.empty();
  r.volume = mesh_volume(m);
  r.bounds = m.bounds();
  if (!m.vertices.empty()) r.center_of_mass = mesh_center_of_mass(m);
  return r;
}

TriangleMesh transform_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& transform) {
  TriangleMesh out = mesh;
  for (auto& v : out.vertices) v = transform * v;
  return out;
}

Eigen::Vector3d triangle_normal(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3i& tri = mesh.triangles[t];
  Eigen::Vector3d n =
      (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]).cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
  const double len = n.norm();
  return len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
}

}  // namespace voxgrasp
