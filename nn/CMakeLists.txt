# nn: modules, models (encoder/decoder, grasp success net, MDN), GMM with EM, optimizers, checkpoints.
voxgrasp_library(nn PUBLIC voxgrasp::core yaml-cpp)
