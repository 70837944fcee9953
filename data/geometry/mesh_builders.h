// Building blocks for closed triangle meshes made of loops of vertices (metres, any frame).
//
// A loop is a closed polygon of points in order. Two loops of equal size joined point to point
// make a band of quads; a loop joined to one vertex makes a fan (a pole or a flat cap). A surface
// built only from bands and fans along one chain of loops (a loft) is a single closed manifold,
// so shapes made of several parts (a T of two boxes, a box with a cylinder on top) are built as
// one loft instead of overlapping closed parts, which ray-parity inside tests would get wrong.
// Builders need not track winding: orient_outward() fixes it at the end.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "data/geometry/mesh.h"

namespace voxgrasp {

using Loop = std::vector<Eigen::Vector3d>;  // points of a closed polygon, in order, metres

// Appends the loop's points as vertices; returns their indices in order.
std::vector<int> add_loop(TriangleMesh& mesh, const Loop& loop);
// Quads (two triangles each) between index loops a and b of equal size, a[i] joined to b[i];
// quad i (a[i], a[i+1], b[i+1], b[i]) is left out where skip(i) is true (a hole in the band).
void join_loops(TriangleMesh& mesh, const std::vector<int>& a, const std::vector<int>& b,
                const std::function<bool(int)>& skip = nullptr);
// Triangles from vertex `centre` to consecutive vertices of the loop.
void fan(TriangleMesh& mesh, int centre, const std::vector<int>& loop);

// Closed surface through `rings` in order. The first and last ring may be single points (poles);
// every other ring has the same size n >= 3 with corresponding points at equal indices. An end
// ring of n points is capped by a fan to its centroid (it should be flat and star-shaped about
// it). Oriented outward. Throws naming the mesh for mismatched ring sizes.
TriangleMesh make_loft(const std::vector<Loop>& rings, const std::string& name);

// Surface of revolution about z: profile points (r, z), metres, the first and the last on the
// axis (r = 0), the others at r > 0, tracing the boundary of the solid's cross-section in the
// (r, z) half-plane; each point off the axis becomes a ring of `segments` points.
TriangleMesh make_revolved(const std::vector<Eigen::Vector2d>& profile, int segments, const std::string& name);
// The polyline with every segment split into equal pieces no longer than max_step (metres).
std::vector<Eigen::Vector2d> refine_polyline(const std::vector<Eigen::Vector2d>& points, double max_step);

// n angles 2 pi j / n, radians.
std::vector<double> uniform_angles(int n);
// `angles` with the corner directions of the rectangle [-hx, hx] x [-hy, hy] added, sorted in
// [0, 2 pi), duplicates within 1e-9 removed (a rectangle loop then keeps its corners).
std::vector<double> add_rectangle_corners(std::vector<double> angles, double hx, double hy);
// Points at the angles (about z, from +x towards +y) on the circle of `radius` at height z.
Loop circle_loop(double radius, double z, const std::vector<double>& angles);
// Points at the angles on the rectangle [-hx, hx] x [-hy, hy] at height z (rays from the axis).
Loop rectangle_loop(double hx, double hy, double z, const std::vector<double>& angles);
// (1 - t) a + t b point by point (equal sizes).
Loop lerp_loop(const Loop& a, const Loop& b, double t);

// Makes the winding of every connected piece consistent across shared edges (flood fill), then
// flips the whole mesh when its signed volume is negative. Throws naming the mesh for an edge of
// more than two triangles or a piece that cannot be oriented consistently.
void orient_outward(TriangleMesh& mesh);
// Drops vertices that no triangle uses (renumbering the triangles); returns how many.
int remove_unused_vertices(TriangleMesh& mesh);
// Moves the mesh so that its bounding box is centred at the origin, then scales it uniformly so
// that its largest extent is `largest` metres.
void center_and_scale(TriangleMesh& mesh, double largest);

}  // namespace voxgrasp
