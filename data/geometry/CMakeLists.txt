# geometry: triangle meshes and their mass properties, generated primitives, planes, voxel grids
# and voxelization (Eigen; OpenCV only to write grid pictures).
voxgrasp_library(geometry PUBLIC voxgrasp::core Eigen3::Eigen PRIVATE ${OpenCV_LIBS})
