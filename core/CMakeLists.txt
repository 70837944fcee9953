# core: tensors over Eigen, the autodiff tape, ops, gradcheck, random numbers, errors, the HDF5
# layer (HDF5 headers stay in hdf5_io.cpp, hdf5_format.cpp and hdf5_upgrade.cpp) and the config key
# check.
voxgrasp_library(core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE voxgrasp_hdf5)
set_source_files_properties(version.cpp PROPERTIES COMPILE_DEFINITIONS VOXGRASP_VERSION="${PROJECT_VERSION}")
