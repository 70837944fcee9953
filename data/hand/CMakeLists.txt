# hand: the hand model from its URDF and YAML, hand-object-table collision queries, the 14-D
# grasp vector, and the heuristic side/overhead planner.
voxgrasp_library(hand PUBLIC voxgrasp::geometry PRIVATE urdfdom::urdfdom_model yaml-cpp)
