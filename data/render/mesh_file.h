// Reading mesh files of any format assimp reads into a TriangleMesh (metres).
#pragma once

#include <string>

#include "data/geometry/mesh.h"

namespace voxgrasp {

// Loads any format assimp reads (PLY, OBJ, STL, ...). All sub-meshes are merged with their node
// transforms applied; polygons are triangulated, points and lines dropped, identical vertices
// joined, degenerate faces removed. Coordinates are multiplied by `scale` (e.g. 0.001 for
// millimetre files). Throws voxgrasp::Error naming the path when the file is missing or
// unreadable, or when it holds no triangles.
TriangleMesh load_mesh(const std::string& path, double scale = 1.0);

}  // namespace voxgrasp
