# io: the two data sets (grasps.h5, reconstruction.h5) on the HDF5 layer of core (core/hdf5_io.h).
voxgrasp_library(io PUBLIC voxgrasp::geometry)
