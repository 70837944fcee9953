// The 32^3 occupancy grid of an object (DESIGN.md) and its PLY / PNG export.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace voxgrasp {

// Occupancy 32x32x32 (uint8, 0/1), cell (i, j, k) along object-frame (x, y, z), stored at index
// (i * 32 + j) * 32 + k.
struct VoxelGrid {
  static constexpr int kSize = 32;
  static constexpr int kInner = 26;  // the object's largest extent spans the central 26 cells
  static constexpr int kOffset = 3;  // (32 - 26) / 2
  static constexpr int kCells = kSize * kSize * kSize;
  std::vector<std::uint8_t> cells = std::vector<std::uint8_t>(kCells, 0);

  static int index(int i, int j, int k) { return (i * kSize + j) * kSize + k; }
  static bool in_bounds(int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < kSize && j < kSize && k < kSize;
  }
  std::uint8_t at(int i, int j, int k) const { return cells[index(i, j, k)]; }
  std::uint8_t& at(int i, int j, int k) { return cells[index(i, j, k)]; }
  int count() const;  // filled cells
  bool operator==(const VoxelGrid& o) const { return cells == o.cells; }
};

// Object frame <-> grid for a size vector (extent along object x, y, z, metres): voxel size
// s = max(size) / 26; the object's box [-size/2, size/2] is centred in the grid, so cell (i,j,k)
// covers x in [(i - 16) s, (i - 15) s), likewise y, z.
struct VoxelMapping {
  double voxel_size = 0.0;                                         // metres
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();                // object-frame corner of cell (0,0,0)
  static VoxelMapping from_size(const Eigen::Vector3d& size);      // throws on a non-positive extent
  Eigen::Vector3i cell_of(const Eigen::Vector3d& p_object) const;  // may be out of bounds
  Eigen::Vector3d center_of(int i, int j, int k) const;            // object frame, metres
};

// Cells within `radius` (Chebyshev, i.e. a (2r+1)^3 cube) of a filled cell.
VoxelGrid dilate(const VoxelGrid& grid, int radius = 1);

// One axis-aligned cube (12 triangles) per filled cell, edge `voxel_size`, centred at the cell
// centre in grid coordinates x voxel_size with the grid centred at 0 (ASCII PLY).
void write_voxel_ply(const VoxelGrid& grid, const std::string& path, double voxel_size = 1.0);
// A picture: three orthographic max-projections (along x, y, z, shaded by depth) side by side
// and an isometric shaded view, 8-bit colour PNG.
void write_voxel_png(const VoxelGrid& grid, const std::string& path);

}  // namespace voxgrasp
