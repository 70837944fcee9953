# data: meshes, primitives, Embree renderer and noise, PCL perception, voxels, hand, simulator, datasets.
# PCL and Embree headers stay inside data/*.cpp; public headers use Eigen and small types of ours.
voxgrasp_library(data
  PUBLIC voxgrasp::core Eigen3::Eigen yaml-cpp ${OpenCV_LIBS}
  PRIVATE assimp::assimp embree Ceres::ceres urdfdom::urdfdom_model ${PCL_LIBRARIES} voxgrasp_hdf5)
if(TARGET voxgrasp_data AND NOT "${PCL_INCLUDE_DIRS}" STREQUAL "")
  get_target_property(_type voxgrasp_data TYPE)
  if(NOT _type STREQUAL "INTERFACE_LIBRARY")
    target_include_directories(voxgrasp_data SYSTEM PRIVATE ${PCL_INCLUDE_DIRS} ${OpenCV_INCLUDE_DIRS})
    target_compile_definitions(voxgrasp_data PRIVATE ${PCL_DEFINITIONS})
  endif()
endif()
