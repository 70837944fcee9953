// Voxelization of partial views (points) and full solids (meshes) into the 32^3 grid.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "data/geometry/mesh.h"
#include "data/geometry/voxel_grid.h"

namespace voxgrasp {

// Partial view: every point (object frame, metres) marks its cell; points outside the 32^3 grid
// are ignored. size = object extent (metres) giving the mapping (VoxelMapping::from_size).
VoxelGrid voxelize_points(const std::vector<Eigen::Vector3d>& points_in_object_frame, const Eigen::Vector3d& size);

// Full solid: the mesh mapped by object_from_mesh, a cell is filled when its centre is inside.
// Inside test: ray parity along cell-centre columns in x, y and z (exact triangle crossings),
// majority of the axes whose column has an even number of crossings - robust to small holes in
// scanned meshes. Volume of the filled cells ~ mesh volume (no surface shell is added).
VoxelGrid voxelize_mesh_solid(const TriangleMesh& mesh, const Eigen::Isometry3d& object_from_mesh,
                              const Eigen::Vector3d& size);

}  // namespace voxgrasp
