# One GoogleTest executable per source folder (test_<folder>), built from tests/<folder>/*.cpp;
# gtest_discover_tests makes each case its own CTest entry. VOXGRASP_SOURCE_DIR and
# VOXGRASP_BIN_DIR let tests find configs and the built `voxgrasp` binary.
function(voxgrasp_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  set(target test_${folder})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE voxgrasp::${folder} ${ARGN} GTest::gtest GTest::gtest_main
                        voxgrasp_warnings)
  target_compile_definitions(${target} PRIVATE VOXGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VOXGRASP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

voxgrasp_test_suite(core voxgrasp_hdf5)  # test_hdf5_io checks files with the C API too
voxgrasp_test_suite(nn)
voxgrasp_test_suite(data ${OpenCV_LIBS} voxgrasp_hdf5)  # tests/core/hdf5_test_files.h damages chunks
voxgrasp_test_suite(train ${OpenCV_LIBS})
voxgrasp_test_suite(plan ${OpenCV_LIBS})  # test_benchmark reads the montage PNG
# CLI smoke tests run the real binary.
file(GLOB tools_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*.cpp)
if(tools_tests)
  add_executable(test_tools ${tools_tests})
  target_link_libraries(test_tools PRIVATE voxgrasp::cli GTest::gtest GTest::gtest_main)
  # test_cmd_train writes tiny HDF5 data sets with the data library's writers.
  target_link_libraries(test_tools PRIVATE voxgrasp::data)
  # test_kill_resume compares HDF5 files dataset by dataset (tests/tools/hdf5_contents.h).
  target_link_libraries(test_tools PRIVATE voxgrasp_hdf5)
  target_compile_definitions(test_tools PRIVATE VOXGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VOXGRASP_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  add_dependencies(test_tools voxgrasp)
  # test_datagen_shards runs `mpirun -np 2` when MPI is built in (skipped otherwise).
  if(MPI_CXX_FOUND)
    target_compile_definitions(test_tools PRIVATE VOXGRASP_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  endif()
  gtest_discover_tests(test_tools DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# The module arrows of docs/architecture.md, checked over every #include.
add_test(NAME ModuleLayers COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_layers.sh)

# Under AddressSanitizer (scripts/sanitize.sh) the module is loaded into an uninstrumented Python,
# which needs ASan's runtime preloaded, and libstdc++ with it (ASan finds the real __cxa_throw only
# in libraries loaded when it starts: without it the first C++ exception stops the interpreter in
# an ASan CHECK). Leak detection is off in that process, because CPython does not free its heap
# at exit; the address and undefined-behaviour checks still cover the module.
set(VOXGRASP_PYTHON_ASAN_PRELOAD "")
if(VOXGRASP_PYTHON AND CMAKE_CXX_FLAGS MATCHES "-fsanitize=[^ ]*address")
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE asan_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE cxx_runtime
                  OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(VOXGRASP_PYTHON_ASAN_PRELOAD "${asan_runtime} ${cxx_runtime}")
endif()

# The installed binary run from an empty folder (`cmake --install` into a temporary prefix; toy
# sizes). It leaves the toy models and a rendered scene that the Python tests use.
add_test(NAME InstalledPipeline COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/install_test.sh ${CMAKE_BINARY_DIR}
                                        ${CMAKE_BINARY_DIR}/test_install $<$<BOOL:${VOXGRASP_PYTHON}>:${Python_EXECUTABLE}>)
set_tests_properties(InstalledPipeline PROPERTIES FIXTURES_SETUP voxgrasp_models TIMEOUT 900
                                                  ENVIRONMENT "VOXGRASP_PYTHON_ASAN_PRELOAD=${VOXGRASP_PYTHON_ASAN_PRELOAD}")
# The Python module (tests/tools/python, pytest) on those models, imported from the build folder.
if(VOXGRASP_PYTHON)
  add_test(NAME PythonModule COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider
                                     ${PROJECT_SOURCE_DIR}/tests/tools/python)
  set_tests_properties(
    PythonModule
    PROPERTIES FIXTURES_REQUIRED voxgrasp_models TIMEOUT 600
               ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR};VOXGRASP_TEST_RUN=${CMAKE_BINARY_DIR}/test_install/run;VOXGRASP_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/voxgrasp")
  if(VOXGRASP_PYTHON_ASAN_PRELOAD)
    set_property(TEST PythonModule APPEND PROPERTY ENVIRONMENT "LD_PRELOAD=${VOXGRASP_PYTHON_ASAN_PRELOAD}"
                                                               "ASAN_OPTIONS=halt_on_error=1:detect_leaks=0")
  endif()
endif()
