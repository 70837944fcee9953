# data: everything between a mesh file and a training set, as seven modules with one library each
# (docs/architecture.md draws them). Arrows point one way:
#   geometry <- render <- perception;  geometry <- hand <- sim;  geometry <- io;  datagen uses all.
# Third-party headers (assimp, Embree, PCL, urdfdom, Ceres) stay inside the .cpp files of
# the one module that uses each; public headers use Eigen and small types of ours.
add_subdirectory(geometry)
add_subdirectory(render)
add_subdirectory(perception)
add_subdirectory(hand)
add_subdirectory(sim)
add_subdirectory(io)
add_subdirectory(datagen)

# voxgrasp::data: all seven, for the command line and the data tests.
add_library(voxgrasp_data INTERFACE)
target_link_libraries(voxgrasp_data INTERFACE voxgrasp::geometry voxgrasp::render voxgrasp::perception
                      voxgrasp::hand voxgrasp::sim voxgrasp::io voxgrasp::datagen)
add_library(voxgrasp::data ALIAS voxgrasp_data)
