# voxgrasp: multi-fingered grasp planning by MAP inference in learned networks.
cmake_minimum_required(VERSION 3.18)
project(voxgrasp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")

option(VOXGRASP_NATIVE "Compile with -march=native" ON)
option(VOXGRASP_BUILD_TESTS "Build the GoogleTest suites" ON)
option(VOXGRASP_BUILD_BENCH "Build voxgrasp_bench (Google Benchmark)" ON)
option(VOXGRASP_PYTHON "Build the Python module (pybind11; tools/python)" ON)
option(VOXGRASP_FUZZ "Build the libFuzzer harnesses of tests/fuzz (clang; scripts/fuzz.sh)" OFF)
include(GNUInstallDirs)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Warnings and machine flags as INTERFACE targets every library links privately.
add_library(voxgrasp_warnings INTERFACE)
target_compile_options(voxgrasp_warnings INTERFACE -Wall -Wextra -Wno-unused-parameter)
add_library(voxgrasp_arch INTERFACE)
# Debian's PCL and Ceres are built for baseline x86-64, where Eigen aligns to 16 bytes. Our code
# must agree, or structs with Eigen members change layout across the library boundary and
# Eigen's inline aligned_malloc in our binaries is interposed into libpcl (heap corruption in
# RANSAC was seen). -march=native still vectorises; loads are just not assumed 64-byte aligned.
target_compile_definitions(voxgrasp_arch INTERFACE EIGEN_MAX_ALIGN_BYTES=16)
if(VOXGRASP_NATIVE)
  target_compile_options(voxgrasp_arch INTERFACE -march=native)
endif()
# The Python module is a shared object that links the static libraries: with VOXGRASP_PYTHON
# they are compiled as position-independent code (voxgrasp_library below), without semantic
# interposition so that -fPIC costs the executables no inlining. Executables keep their flags.
if(VOXGRASP_PYTHON)
  target_compile_options(voxgrasp_arch
                         INTERFACE $<$<STREQUAL:$<TARGET_PROPERTY:TYPE>,STATIC_LIBRARY>:-fno-semantic-interposition>)
endif()

# ---- dependencies (all from Debian's packages; scripts/setup.sh installs them) ----
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(spdlog CONFIG REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(urdfdom REQUIRED)
find_package(mujoco 2.2 REQUIRED)  # the physics judge (data/sim/physics_judge.cpp)
find_package(fcl 0.7 REQUIRED)  # the reference collision queries (data/hand/fcl_collision.cpp)
find_package(PCL REQUIRED COMPONENTS common sample_consensus segmentation filters search kdtree)
# MPI for `datagen --mpi` and `train --mpi` (tools/mpi_world.cpp), optional: without it the
# build goes on and the commands say MPI is not built in. -DVOXGRASP_MPI=OFF leaves it out even when installed.
option(VOXGRASP_MPI "Build in MPI (datagen --mpi, train --mpi) when find_package(MPI) finds it" ON)
if(VOXGRASP_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  message(STATUS "voxgrasp: MPI built in (${MPIEXEC_EXECUTABLE}, MPI ${MPI_CXX_VERSION})")
else()
  message(STATUS "voxgrasp: MPI not built in (datagen --mpi and train --mpi unavailable; --shard works)")
endif()
# The Python module (tools/python): Debian's python3 (/usr/bin/python3) unless -DPython_EXECUTABLE=
# names another; its numpy and pybind11 are the Debian packages scripts/setup.sh installs (a pyenv
# or virtualenv python3 earlier on PATH may lack numpy).
if(VOXGRASP_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG REQUIRED)
endif()
# HACD (convex decomposition, Debian's libbullet-extras-dev) has no CMake config: one imported
# target from its header and library.
find_path(HACD_INCLUDE_DIR HACD/hacdHACD.h PATH_SUFFIXES bullet REQUIRED)
find_library(HACD_LIBRARY NAMES HACD REQUIRED)
add_library(voxgrasp_hacd INTERFACE)
target_include_directories(voxgrasp_hacd SYSTEM INTERFACE ${HACD_INCLUDE_DIR})
target_link_libraries(voxgrasp_hacd INTERFACE ${HACD_LIBRARY})

# The reference L-BFGS-B 3.0 (Fortran, Debian's liblbfgsb-dev; plan/lbfgsb_reference.cpp): a
# library without headers or CMake config. The shared one brings its BLAS and libgfortran along.
find_library(LBFGSB_LIBRARY NAMES lbfgsb REQUIRED)

# HDF5 as one imported target.
add_library(voxgrasp_hdf5 INTERFACE)
target_include_directories(voxgrasp_hdf5 SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_link_libraries(voxgrasp_hdf5 INTERFACE ${HDF5_CXX_LIBRARIES} ${HDF5_LIBRARIES})
target_compile_definitions(voxgrasp_hdf5 INTERFACE ${HDF5_DEFINITIONS})

# voxgrasp_library(<folder> [PUBLIC deps...] [PRIVATE deps...]): one library per folder, built
# from the folder's *.cpp files, aliased voxgrasp::<folder>. Headers are included as "<folder>/x.h".
# `cmake --install` puts the archive in lib/ and the headers in include/voxgrasp/<folder path>/.
function(voxgrasp_library folder)
  cmake_parse_arguments(ARG "" "" "PUBLIC;PRIVATE" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
  set(target voxgrasp_${folder})
  if(sources)
    add_library(${target} STATIC ${sources})
    target_include_directories(${target} PUBLIC ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} PUBLIC ${ARG_PUBLIC} PRIVATE ${ARG_PRIVATE} voxgrasp_warnings)
    target_link_libraries(${target} PUBLIC voxgrasp_arch)
  else()
    add_library(${target} INTERFACE)
    target_include_directories(${target} INTERFACE ${PROJECT_SOURCE_DIR})
    target_link_libraries(${target} INTERFACE ${ARG_PUBLIC} voxgrasp_arch)
  endif()
  add_library(voxgrasp::${folder} ALIAS ${target})
  if(sources)
    if(VOXGRASP_PYTHON)
      set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    endif()
    install(TARGETS ${target} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  endif()
  file(RELATIVE_PATH header_dir ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/voxgrasp/${header_dir}
          FILES_MATCHING PATTERN "*.h" PATTERN "CMakeLists.txt" EXCLUDE)
endfunction()

# Library dependency order: core <- nn <- (train, plan) <- tools; data/* <- (train, plan), with
# data/ split into seven modules (data/CMakeLists.txt, docs/architecture.md "Module arrows").
add_subdirectory(core)
add_subdirectory(nn)
add_subdirectory(data)
add_subdirectory(train)
add_subdirectory(plan)
add_subdirectory(tools)

# The shipped configs and hands (configs/), found by the installed binary and the Python module
# under <prefix>/share/voxgrasp (tools/shipped_files.h).
install(DIRECTORY configs DESTINATION ${CMAKE_INSTALL_DATADIR}/voxgrasp)

if(VOXGRASP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

# The fuzz harnesses (tests/fuzz), in a build folder of their own (scripts/fuzz.sh).
if(VOXGRASP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
