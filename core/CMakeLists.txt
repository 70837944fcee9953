# core: tensors over Eigen, the autodiff tape, ops, gradcheck, random numbers, errors.
voxgrasp_library(core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX)
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS VOXGRASP_VERSION="${PROJECT_VERSION}")
