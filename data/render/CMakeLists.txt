# render: mesh files (assimp), cameras, depth images, the Embree depth renderer, sensor noise and
# scene sampling: everything from a mesh file to a noisy depth image.
voxgrasp_library(render PUBLIC voxgrasp::geometry
                 PRIVATE assimp::assimp embree yaml-cpp ${OpenCV_LIBS})
