# perception: from a depth image to the table plane, the object's points, its object frame and
# its partial voxel grid (PCL's RANSAC and our own clustering).
voxgrasp_library(perception PUBLIC voxgrasp::render voxgrasp::geometry PRIVATE ${PCL_LIBRARIES})
target_include_directories(voxgrasp_perception SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(voxgrasp_perception PRIVATE ${PCL_DEFINITIONS})
