// PhysicsObject from a mesh.
#include "data/sim/physics_object.h"

#include <cmath>

#include "core/error.h"

namespace voxgrasp {

namespace {

// Inertia of the enclosed solid at unit density about `c` (m^5), by signed tetrahedra from c.
Eigen::Matrix3d solid_inertia(const TriangleMesh& mesh, const Eigen::Vector3d& c) {
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();  // covariance ∫ r rᵀ dV
  const Eigen::Matrix3d canonical = (Eigen::Matrix3d() << 2, 1, 1, 1, 2, 1, 1, 1, 2).finished() / 120.0;
  for (const auto& t : mesh.triangles) {
    Eigen::Matrix3d A;
    A.col(0) = mesh.vertices[t[0]] - c;
    A.col(1) = mesh.vertices[t[1]] - c;
    A.col(2) = mesh.vertices[t[2]] - c;
    C += A.determinant() * A * canonical * A.transpose();
  }
  if (C.trace() < 0) C = -C;
  return Eigen::Matrix3d::Identity() * C.trace() - C;
}

}  // namespace

PhysicsObject make_physics_object(const TriangleMesh& mesh) {
  PhysicsObject o;
  o.name = mesh.name;
  o.volume = std::abs(mesh_volume(mesh));
  VG_CHECK(o.volume > 1e-9, "mesh '" << mesh.name << "' has no volume (" << o.volume << " m^3)");
  o.center_of_mass = mesh_center_of_mass(mesh);
  o.inertia_per_density = solid_inertia(mesh, o.center_of_mass);
  o.parts.push_back(mesh.vertices);
  o.decomposition = "hull";
  return o;
}

}  // namespace voxgrasp
