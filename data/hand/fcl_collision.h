// The hand shapes' proximity queries on FCL (the Flexible Collision Library, Debian's libfcl-dev
// 0.7): the reference the own CollisionMesh is compared with (tests/data/test_fcl_collision.cpp,
// tools/bench/bench_collision.cpp, docs/hand_and_simulator.md "Collision queries against FCL").
// FCL's headers stay in fcl_collision.cpp.
//
// FclCollisionMesh holds FCL's BVHModel<OBBRSS> over the same triangles as CollisionMesh (zero-area
// ones dropped), in the mesh's own frame, metres. Immutable after construction; the queries are
// const and keep FCL's per-call state on the stack (the comparison test gives each thread its own
// mesh, so calls from several threads on one mesh are untested).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>

#include "data/geometry/mesh.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

// FCL's narrow-phase solver for box–triangle pairs (spheres use FCL's closed-form routines with
// either): libccd's GJK (FCL's default) or FCL's own ("independent") GJK.
enum class FclSolver { kLibccd, kIndependent };

struct FclDistance {
  bool separate = false;  // false: FCL reports the shape and the surface in contact (distance < 0)
  double distance = 0.0;  // metres, the exact minimum over the mesh (no max distance)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // on the mesh, mesh frame
  Eigen::Vector3d on_shape = Eigen::Vector3d::Zero();  // on the shape, mesh frame
  int triangle = -1;                                   // index into the mesh's non-degenerate triangles
};

class FclCollisionMesh {
 public:
  // Throws for a mesh without non-degenerate triangles. `distance_tolerance` (metres) is GJK's
  // stopping tolerance for box distances (FCL's default 1e-6).
  explicit FclCollisionMesh(const TriangleMesh& mesh, FclSolver solver = FclSolver::kLibccd,
                            double distance_tolerance = 1e-6);
  ~FclCollisionMesh();
  FclCollisionMesh(const FclCollisionMesh&) = delete;
  FclCollisionMesh& operator=(const FclCollisionMesh&) = delete;

  int num_triangles() const;
  // Distance from the shape at pose mesh_from_shape to the mesh surface (fcl::distance with
  // nearest points).
  FclDistance shape_distance(const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape) const;
  // True when the solid shape intersects a triangle of the mesh (fcl::collide).
  bool shape_intersects_surface(const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace voxgrasp
