# train: training loops, metrics, feature caching, progress, curves.
voxgrasp_library(train PUBLIC voxgrasp::nn voxgrasp::data PRIVATE voxgrasp_hdf5)
