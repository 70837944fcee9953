// Triangle meshes: OBJ export, volume, centre of mass, inertia and a watertightness report (files are
// read by data/render/mesh_file.h). A mesh lives in its own frame, in metres.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace voxgrasp {

// Indexed triangle mesh in its own frame, metres. Triangles are counter-clockwise seen from
// outside (outward normals by the right-hand rule) for the meshes this project generates; loaded
// scans keep their file's winding.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;   // [V] positions, metres
  std::vector<Eigen::Vector3i> triangles;  // [T] vertex indices
  std::string name;                        // source path or generated name

  int num_vertices() const { return static_cast<int>(vertices.size()); }
  int num_triangles() const { return static_cast<int>(triangles.size()); }
  // Axis-aligned bounds of the vertices (empty box for an empty mesh).
  Eigen::AlignedBox3d bounds() const;
};

// What inspect_mesh() found.
struct MeshReport {
  int triangles = 0;           // non-degenerate triangles
  int removed_degenerate = 0;  // degenerate triangles (repeated index or zero area) found
  bool watertight = false;     // every edge shared by exactly two triangles (after welding)
  int boundary_edges = 0;      // edges used by one triangle only
  int nonmanifold_edges = 0;   // edges used by more than two triangles
  double volume = 0.0;         // signed volume by the divergence theorem, m^3
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  // uniform density solid, metres
  Eigen::AlignedBox3d bounds;                                // vertex bounds, metres
  std::string str() const;                                   // one line for logs
};

// Writes a Wavefront OBJ (v / f lines, 1-based). Throws naming the path if it cannot be written.
void save_obj(const TriangleMesh& mesh, const std::string& path);

// Signed volume (m^3, positive for outward-facing triangles) by the divergence theorem.
double mesh_volume(const TriangleMesh& mesh);
// Centre of mass of the enclosed solid at uniform density (metres, mesh frame). Falls back to
// the area-weighted surface centroid when the volume is ~0 (open or flat meshes).
Eigen::Vector3d mesh_center_of_mass(const TriangleMesh& mesh);
// Inertia tensor of the enclosed solid at unit density about its centre of mass, mesh frame:
// kg·m² per kg/m³ (m^5); multiply by the density for kg·m². Signed tetrahedra (divergence
// theorem) taken in the absolute sense, so an inward-wound closed mesh gives the same positive
// definite tensor. Throws naming the mesh when it encloses no volume (open or flat).
Eigen::Matrix3d mesh_inertia(const TriangleMesh& mesh);
MeshReport inspect_mesh(const TriangleMesh& mesh);

// Merges vertices closer than `tolerance` (metres) and drops triangles that become degenerate.
// Returns the number of triangles removed.
int weld_vertices(TriangleMesh& mesh, double tolerance = 1e-9);
// Removes triangles with a repeated index or an area below `min_area` (m^2); returns how many.
int remove_degenerate_triangles(TriangleMesh& mesh, double min_area = 1e-14);
// The mesh with every vertex mapped by `transform` (new frame from mesh frame).
TriangleMesh transform_mesh(const TriangleMesh& mesh, const Eigen::Isometry3d& transform);
// Outward unit normal of triangle t (zero vector for a degenerate one).
Eigen::Vector3d triangle_normal(const TriangleMesh& mesh, int t);

}  // namespace voxgrasp
