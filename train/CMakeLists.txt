# train: training loops, metrics, feature caching, progress, curves.
# It reads the data sets only (voxgrasp::io): no renderer, perception or simulator.
voxgrasp_library(train PUBLIC voxgrasp::nn voxgrasp::io PRIVATE ${OpenCV_LIBS})
