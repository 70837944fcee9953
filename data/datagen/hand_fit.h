// Objects wider than the hand can enclose. The heuristic planner closes on the object's box along
// the finger direction and takes only faces whose extent across fits its thumb-to-finger span
// (HeuristicPlanner::span(), data/hand/heuristic_planner.h). An object whose narrowest horizontal
// width exceeds the span in every stable resting pose has no such face in any view (a box's
// extents along any horizontal axes are at least that width), so the grasp job skips it whole and
// names it in its summary and file; a view of another object whose perceived box still fits
// neither way is skipped as a view.
#pragma once

#include <vector>

#include "data/geometry/mesh.h"
#include "data/render/scene.h"

namespace voxgrasp {

// The smallest, over `poses`, of the object's narrowest horizontal width in that pose (metres):
// the mesh's convex hull turned by the pose's table_from_object and projected on the table, the
// least distance between two parallel lines holding that outline (exact, over the outline's
// edges). Throws when poses is empty.
double narrowest_resting_width(const TriangleMesh& mesh, const std::vector<RestingPose>& poses);

}  // namespace voxgrasp
