# plan: L-BFGS-B, priors, the MAP objective, multi-start planning, depth-image pipeline, benchmark.
voxgrasp_library(plan PUBLIC voxgrasp::nn voxgrasp::perception voxgrasp::hand voxgrasp::sim
                 voxgrasp::datagen PRIVATE ${OpenCV_LIBS} ${LBFGSB_LIBRARY})
