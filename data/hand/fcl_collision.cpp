// FCL's BVHModel<OBBRSS> and its distance / collision queries for the hand's boxes and spheres.
#include "data/hand/fcl_collision.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <vector>

#include "core/error.h"

namespace voxgrasp {

struct FclCollisionMesh::Impl {
  fcl::BVHModel<fcl::OBBRSSd> model;
  fcl::GJKSolverType solver = fcl::GST_LIBCCD;
  double distance_tolerance = 1e-6;
  int triangles = 0;
};

namespace {

fcl::Transform3d to_fcl(const Eigen::Isometry3d& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.linear();
  t.translation() = pose.translation();
  return t;
}

}  // namespace

FclCollisionMesh::FclCollisionMesh(const TriangleMesh& mesh, FclSolver solver, double distance_tolerance)
    : impl_(std::make_unique<Impl>()) {
  VG_CHECK(distance_tolerance > 0.0,
           "FclCollisionMesh: distance_tolerance is " << distance_tolerance << ", expected > 0");
  impl_->solver = solver == FclSolver::kLibccd ? fcl::GST_LIBCCD : fcl::GST_INDEP;
  impl_->distance_tolerance = distance_tolerance;
  // The triangles CollisionMesh keeps: those with a normal.
  std::vector<fcl::Triangle> tris;
  tris.reserve(mesh.triangles.size());
  for (int t = 0; t < mesh.num_triangles(); ++t) {
    const Eigen::Vector3i& f = mesh.triangles[t];
    for (int k = 0; k < 3; ++k)
      VG_CHECK(f[k] >= 0 && f[k] < mesh.num_vertices(), "FclCollisionMesh: mesh '"
                                                            << mesh.name << "' triangle " << t << " has vertex index "
                                                            << f[k] << " outside [0, " << mesh.num_vertices() << ")");
    const Eigen::Vector3d n =
        (mesh.vertices[f[1]] - mesh.vertices[f[0]]).cross(mesh.vertices[f[2]] - mesh.vertices[f[0]]);
    if (!(n.norm() > 0.0)) continue;
    tris.emplace_back(f[0], f[1], f[2]);
  }
  VG_CHECK(!tris.empty(), "FclCollisionMesh: mesh '" << mesh.name << "' has no non-degenerate triangles");
  std::vector<fcl::Vector3d> vertices(mesh.vertices.begin(), mesh.vertices.end());
  impl_->model.beginModel(static_cast<int>(tris.size()), static_cast<int>(vertices.size()));
  impl_->model.addSubModel(vertices, tris);
  impl_->model.endModel();
  impl_->triangles = static_cast<int>(tris.size());
}

FclCollisionMesh::~FclCollisionMesh() = default;

int FclCollisionMesh::num_triangles() const { return impl_->triangles; }

FclDistance FclCollisionMesh::shape_distance(const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape) const {
  fcl::DistanceRequestd request(true, false, 0.0, 0.0, impl_->distance_tolerance, impl_->solver);
  fcl::DistanceResultd result;
  const fcl::Transform3d mesh_tf = fcl::Transform3d::Identity();
  const fcl::Transform3d shape_tf = to_fcl(mesh_from_shape);
  if (shape.kind == HandShape::Kind::kSphere) {
    // FCL 0.7's sphere–triangle distance returns without writing the distance when the two
    // intersect (detail::sphereTriangleDistance), and the mesh traversal then keeps that unset
    // value: a sphere in contact must be found by fcl::collide first.
    if (shape_intersects_surface(shape, mesh_from_shape)) return FclDistance{};
    const fcl::Sphered sphere(shape.radius);
    fcl::distance(&impl_->model, mesh_tf, &sphere, shape_tf, request, result);
  } else {
    const fcl::Boxd box(2.0 * shape.half_extents);
    fcl::distance(&impl_->model, mesh_tf, &box, shape_tf, request, result);
  }
  FclDistance d;
  d.separate = result.min_distance > 0.0;
  d.distance = d.separate ? result.min_distance : 0.0;
  d.point = result.nearest_points[0];
  d.on_shape = result.nearest_points[1];
  d.triangle = static_cast<int>(result.b1);
  return d;
}

bool FclCollisionMesh::shape_intersects_surface(const HandShape& shape,
                                                const Eigen::Isometry3d& mesh_from_shape) const {
  fcl::CollisionRequestd request;
  request.gjk_solver_type = impl_->solver;
  fcl::CollisionResultd result;
  const fcl::Transform3d mesh_tf = fcl::Transform3d::Identity();
  const fcl::Transform3d shape_tf = to_fcl(mesh_from_shape);
  if (shape.kind == HandShape::Kind::kSphere) {
    const fcl::Sphered sphere(shape.radius);
    return fcl::collide(&impl_->model, mesh_tf, &sphere, shape_tf, request, result) > 0;
  }
  const fcl::Boxd box(2.0 * shape.half_extents);
  return fcl::collide(&impl_->model, mesh_tf, &box, shape_tf, request, result) > 0;
}

}  // namespace voxgrasp
