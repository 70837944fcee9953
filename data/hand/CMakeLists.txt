# hand: the hand model from its URDF and YAML, hand-object-table collision queries (and the same
# queries on FCL, the reference they are compared with), the 14-D grasp vector, and the heuristic
# side/overhead planner.
voxgrasp_library(hand PUBLIC voxgrasp::geometry PRIVATE urdfdom::urdfdom_model yaml-cpp fcl)
