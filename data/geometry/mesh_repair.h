// Closing the holes of a scanned mesh, so that its volume, centre of mass and solid voxelization
// are those of the object rather than of a shell with a gap.
#pragma once

#include "data/geometry/mesh.h"

namespace voxgrasp {

struct HoleRepair {
  int holes_closed = 0;     // boundary loops filled
  int triangles_added = 0;  // fill triangles
  int open_edges_left = 0;  // boundary edges on no closed loop (left open)
};

// Fills every hole of `mesh`: the boundary edges (used by one triangle) are chained into loops
// (split where two holes touch at a vertex), each loop of 3 or more vertices gets one new vertex at its centroid and a
// fan of triangles to it, wound like the triangles around the hole (so an outward mesh stays outward). Edges used by
// more than two triangles (non-manifold) are left as they are, and so are boundary edges that do
// not close into a loop. Edges are taken by vertex index: weld the vertices first (load_mesh does).
// A mesh without boundary edges is left unchanged.
HoleRepair close_holes(TriangleMesh& mesh);

}  // namespace voxgrasp
