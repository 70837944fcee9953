# datagen: the two data-generation jobs (grasp data, reconstruction data) and what they share:
# the job's objects, parallel batches, the grasp-set summary.
voxgrasp_library(datagen PUBLIC voxgrasp::render voxgrasp::perception voxgrasp::hand voxgrasp::sim
                 voxgrasp::io)
