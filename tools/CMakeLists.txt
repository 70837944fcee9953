# tools: the `voxgrasp` command line. One file per subcommand (cmd_<name>.cpp, each exposing
# setup_<name>(CLI::App&)), wired in main.cpp; shared helpers of the command line (config.cpp, ...)
# form the voxgrasp_cli library so tests can use them.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER cli_sources EXCLUDE REGEX "/(main|cmd_[^/]*)\\.cpp$")
add_library(voxgrasp_cli STATIC ${cli_sources})
target_include_directories(voxgrasp_cli PUBLIC ${PROJECT_SOURCE_DIR})
# The Options structs it fills come from render, perception, sim and plan; training_objects reads
# train's split.yaml.
target_link_libraries(voxgrasp_cli PUBLIC voxgrasp::core yaml-cpp CLI11::CLI11 voxgrasp::render
                      voxgrasp::perception voxgrasp::sim voxgrasp::plan PRIVATE voxgrasp::train voxgrasp_warnings)
add_library(voxgrasp::cli ALIAS voxgrasp_cli)
if(VOXGRASP_PYTHON)  # linked into the Python module too
  set_target_properties(voxgrasp_cli PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()
# MPI when found (CMakeLists.txt): its headers and VOXGRASP_WITH_MPI for mpi_world.cpp alone.
if(MPI_CXX_FOUND)
  target_link_libraries(voxgrasp_cli PRIVATE MPI::MPI_CXX)
  set_property(SOURCE mpi_world.cpp APPEND PROPERTY COMPILE_DEFINITIONS VOXGRASP_WITH_MPI=1)
endif()
# The source tree is the last place shipped files are looked for (tools/shipped_files.h).
set_source_files_properties(shipped_files.cpp PROPERTIES COMPILE_DEFINITIONS VOXGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

file(GLOB command_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/cmd_*.cpp)
add_executable(voxgrasp ${command_sources})
target_link_libraries(voxgrasp PRIVATE voxgrasp::cli voxgrasp::core voxgrasp::nn voxgrasp::data
                                       voxgrasp::train voxgrasp::plan spdlog::spdlog voxgrasp_warnings)
install(TARGETS voxgrasp RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(VOXGRASP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  add_executable(voxgrasp_bench ${bench_sources})
  target_link_libraries(voxgrasp_bench PRIVATE voxgrasp::core voxgrasp::nn voxgrasp::data
                        voxgrasp::train voxgrasp::plan benchmark::benchmark_main voxgrasp_warnings)
  target_compile_definitions(voxgrasp_bench PRIVATE VOXGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()

if(VOXGRASP_PYTHON)
  add_subdirectory(python)
endif()
