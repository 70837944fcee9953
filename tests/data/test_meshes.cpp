// Test meshes; see test_meshes.h.
#include "tests/data/test_meshes.h"

#include <cmath>

#include "data/geometry/primitives.h"

namespace voxgrasp::test {

void make_outward(TriangleMesh& m) {
  if (mesh_volume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
}

void append(TriangleMesh& to, const TriangleMesh& from) {
  const int offset = to.num_vertices();
  to.vertices.insert(to.vertices.end(), from.vertices.begin(), from.vertices.end());
  for (const auto& t : from.triangles) to.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
}

// Surface of revolution about z of a profile polyline (r, z) whose two ends lie on the axis.
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int segments) {
  TriangleMesh m;
  std::vector<int> first;  // first vertex of each profile point's ring (one vertex on the axis)
  for (const auto& p : profile) {
    first.push_back(m.num_vertices());
    const int n = p.x() == 0.0 ? 1 : segments;
    for (int j = 0; j < n; ++j) {
      const double a = 2 * kPi * j / segments;
      m.vertices.emplace_back(p.x() * std::cos(a), p.x() * std::sin(a), p.y());
    }
  }
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    const bool axis0 = profile[i].x() == 0.0, axis1 = profile[i + 1].x() == 0.0;
    for (int j = 0; j < segments; ++j) {
      const int k = (j + 1) % segments;
      const int a = axis0 ? first[i] : first[i] + j, b = axis0 ? first[i] : first[i] + k;
      const int c = axis1 ? first[i + 1] : first[i + 1] + j, d = axis1 ? first[i + 1] : first[i + 1] + k;
      if (!axis0) m.triangles.emplace_back(a, b, d);
      if (!axis1) m.triangles.emplace_back(a, d, c);
    }
  }
  make_outward(m);
  return m;
}

// A watertight mug: a cup (wall kWall, bottom kBottom) and a handle, a closed tube along a circular
// arc whose capped ends sit inside the cup wall (two closed surfaces, every edge shared twice).
TriangleMesh make_test_mug(int segments) {
  std::vector<Eigen::Vector2d> profile = {{0.0, 0.0}, {kCupRadius * 0.5, 0.0}};
  for (int i = 0; i <= 6; ++i) profile.emplace_back(kCupRadius, kCupHeight * i / 6);
  for (int i = 6; i >= 0; --i) profile.emplace_back(kCupRadius - kWall, kBottom + (kCupHeight - kBottom) * i / 6);
  profile.emplace_back((kCupRadius - kWall) * 0.5, kBottom);
  profile.emplace_back(0.0, kBottom);
  TriangleMesh mug = revolve(profile, segments);
  mug.name = "test_mug";
  // Handle: tube of radius 6 mm along an arc of radius 28 mm in the xz plane, its ends at
  // x = R - 2 mm (inside the wall), capped with fans.
  const double tube = 0.006, arc = 0.028;
  const Eigen::Vector3d centre(kCupRadius + 0.005, 0.0, kCupHeight / 2);
  const double end = std::acos((kCupRadius - 0.002 - centre.x()) / arc);
  const int rings = 16, around = 12;
  TriangleMesh handle;
  for (int i = 0; i <= rings; ++i) {
    const double phi = -end + 2 * end * i / rings;
    const Eigen::Vector3d radial(std::cos(phi), 0.0, std::sin(phi));
    for (int j = 0; j < around; ++j) {
      const double th = 2 * kPi * j / around;
      handle.vertices.push_back(centre + arc * radial +
                                tube * (std::cos(th) * radial + std::sin(th) * Eigen::Vector3d::UnitY()));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < around; ++j) {
      const int k = (j + 1) % around;
      const int a = i * around + j, b = i * around + k, c = a + around, d = b + around;
      handle.triangles.emplace_back(a, b, d);
      handle.triangles.emplace_back(a, d, c);
    }
  for (int cap = 0; cap < 2; ++cap) {
    const int ring = cap == 0 ? 0 : rings * around;
    Eigen::Vector3d mid = Eigen::Vector3d::Zero();
    for (int j = 0; j < around; ++j) mid += handle.vertices[ring + j] / around;
    handle.vertices.push_back(mid);
    const int c = handle.num_vertices() - 1;
    for (int j = 0; j < around; ++j) {
      const int a = ring + j, b = ring + (j + 1) % around;
      if (cap == 0) handle.triangles.emplace_back(c, b, a);
      else handle.triangles.emplace_back(c, a, b);
    }
  }
  make_outward(handle);
  append(mug, handle);
  return mug;
}

BoxPinch make_box_pinch(const HandModel& hand) {
  BoxPinch p;
  p.box = make_box(Eigen::Vector3d(0.05, 0.08, 0.16));
  p.world_from_mesh = Eigen::Isometry3d::Identity();
  p.world_from_mesh.translation() = Eigen::Vector3d(0, 0, 0.08);  // resting on the table
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, 0, -1);  // palm normal
  R.col(1) = Eigen::Vector3d(0, 1, 0);   // thumb side
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // fingers
  p.world_from_palm = Eigen::Isometry3d::Identity();
  p.world_from_palm.linear() = R;
  p.world_from_palm.translation() = Eigen::Vector3d(0.0, 0, 0.16 + 0.0111 + 0.004);  // palm surface 4 mm above
  p.joints = Eigen::VectorXd::Zero(hand.num_joints());
  p.joints[hand.joint_index("joint_12.0")] = 1.3;
  p.joints[hand.joint_index("joint_13.0")] = 0.5;
  return p;
}

}  // namespace voxgrasp::test
