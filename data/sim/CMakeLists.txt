# sim: the grasp simulator (closing, contacts, the quasi-static lift test), grasp quality,
# pictures of simulated grasps and convex decomposition for a physics engine (HACD).
voxgrasp_library(sim PUBLIC voxgrasp::hand voxgrasp::geometry PRIVATE Ceres::ceres ${OpenCV_LIBS} voxgrasp_hacd)
