# sim: the two judges of a grasp (the quasi-static simulator: closing, contacts, the lift test;
# the MuJoCo physics judge with convex decomposition by HACD), grasp quality and pictures of
# simulated grasps.
voxgrasp_library(sim PUBLIC voxgrasp::hand voxgrasp::geometry PRIVATE Ceres::ceres mujoco::mujoco voxgrasp_hacd
                 ${OpenCV_LIBS})
