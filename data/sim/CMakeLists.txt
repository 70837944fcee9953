# sim: the grasp simulator (closing, contacts, the quasi-static lift test), grasp quality and
# pictures of simulated grasps.
voxgrasp_library(sim PUBLIC voxgrasp::hand voxgrasp::geometry PRIVATE Ceres::ceres ${OpenCV_LIBS})
