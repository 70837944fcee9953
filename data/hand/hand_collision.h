// Proximity queries between the hand's primitive collision shapes (boxes, spheres) and an object
// mesh or the table plane.
//
// CollisionMesh is an immutable bounding-volume hierarchy (axis-aligned boxes, median splits) over
// the triangles of one mesh, built once and shared by threads. All queries are in the mesh's own
// frame: callers map hand poses into it (mesh_from_palm = mesh_from_world · world_from_palm).
//
// Exactness: box–triangle overlap is the exact separating-axis test (13 axes); box–triangle
// distance is exact (the least of the vertex–triangle, vertex–box and edge–edge distances); sphere–
// mesh distance is exact (closest point on the triangles). FCL computes the same queries
// (data/hand/fcl_collision.h); docs/hand_and_simulator.md compares the two. "Inside the object" uses ray parity along
// three skew directions (majority vote), so it tolerates small holes in scanned meshes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/geometry/plane.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

// Closest point found on the mesh.
struct SurfacePoint {
  bool found = false;                                  // false: nothing within the query's max distance
  double distance = 0.0;                               // metres, >= 0 (0 when the shapes overlap)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();     // on the mesh, mesh frame
  Eigen::Vector3d on_shape = Eigen::Vector3d::Zero();  // closest point on the query shape
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();    // outward unit normal of the triangle
  int triangle = -1;
};

class CollisionMesh {
 public:
  // Builds the hierarchy over `mesh` (mesh frame, metres). Throws for a mesh without triangles.
  explicit CollisionMesh(const TriangleMesh& mesh);

  int num_triangles() const { return static_cast<int>(tris_.size()); }
  const Eigen::AlignedBox3d& bounds() const { return nodes_.front().box; }

  // Closest point on the surface to p, if within max_distance.
  SurfacePoint closest_point(const Eigen::Vector3d& p, double max_distance) const;
  // Distance between a solid box (pose mesh_from_box, half extents, metres) and the surface,
  // if within max_distance.
  SurfacePoint box_distance(const Eigen::Isometry3d& mesh_from_box, const Eigen::Vector3d& half,
                            double max_distance) const;
  // True when the solid box intersects a triangle of the mesh (exact separating axis test).
  bool box_intersects_surface(const Eigen::Isometry3d& mesh_from_box, const Eigen::Vector3d& half) const;
  // Whether p lies inside the closed surface (ray parity, three rays, majority).
  bool contains(const Eigen::Vector3d& p) const;
  // A vertex of the mesh (to test whether the whole mesh lies inside a shape).
  const Eigen::Vector3d& any_vertex() const { return tris_.front().v[0]; }

 private:
  struct Tri {
    Eigen::Vector3d v[3];
    Eigen::Vector3d normal;
  };
  struct Node {
    Eigen::AlignedBox3d box;
    int left = -1, right = -1;  // children (internal nodes)
    int start = 0, count = 0;   // triangle range in order_ (leaves: count > 0)
  };
  int build(int start, int count, std::vector<Eigen::Vector3d>& centroids);
  int ray_crossings(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

  std::vector<Tri> tris_;    // reordered so that leaves hold contiguous ranges
  std::vector<Node> nodes_;  // nodes_[0] = root
};

// Closest point on triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c);
// Exact overlap test of the box [-half, half] (its own frame) with triangle (a, b, c) given in the
// box frame (separating axis theorem, 13 axes).
bool box_triangle_overlap(const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c);
// Distance between the box [-half, half] and a triangle (a, b, c) that does not overlap it (see
// box_triangle_overlap), both in the box frame, metres: the least distance of the triangle's
// vertices to the box, the box's corners to the triangle and the box's edges to the triangle's
// edges, which is exact for two disjoint convex polytopes. Fills the closest points.
double box_triangle_distance(const Eigen::Vector3d& half, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c, Eigen::Vector3d* on_tri, Eigen::Vector3d* on_box);

// ---- the hand's shapes ----

// Distance from one hand shape at pose mesh_from_shape to the mesh (found = false beyond
// max_distance). Spheres: centre distance minus radius, clamped at 0.
SurfacePoint shape_distance(const CollisionMesh& mesh, const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape,
                            double max_distance);
// True when the solid shape at pose mesh_from_shape intersects (or touches) a triangle of the mesh.
bool shape_intersects_surface(const CollisionMesh& mesh, const HandShape& shape,
                              const Eigen::Isometry3d& mesh_from_shape);
// True when the shape, shrunk by `tolerance` metres, intersects the object: overlaps a triangle,
// has its centre inside the surface, or holds the whole mesh.
bool shape_penetrates(const CollisionMesh& mesh, const HandShape& shape, const Eigen::Isometry3d& mesh_from_shape,
                      double tolerance);
// Height of the shape's lowest point above the table plane (metres; negative = below the table).
double shape_table_height(const HandShape& shape, const Eigen::Isometry3d& frame_from_shape, const TablePlane& table);

// Which link, if any, of a placed hand penetrates the object or the table.
struct HandCollision {
  int link = -1;            // first colliding link, -1 for none
  bool with_table = false;  // the collision is with the table (else with the object)
  explicit operator bool() const { return link >= 0; }
};
// `ws` holds the shape poses in the mesh frame (forward_kinematics with mesh_from_palm); the table
// plane is in the mesh frame. Object penetrations deeper than `tolerance`, and table ones below
// -tolerance, count.
HandCollision find_hand_collision(const HandModel& hand, const HandWorkspace& ws, const CollisionMesh& mesh,
                                  const TablePlane& table, double tolerance);

}  // namespace voxgrasp
