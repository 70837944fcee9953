# tools: the `voxgrasp` command line, one file per subcommand (cmd_<name>.cpp), wired in main.cpp.
file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(voxgrasp ${tool_sources})
target_link_libraries(voxgrasp PRIVATE voxgrasp::core voxgrasp::nn voxgrasp::data voxgrasp::train
                                       voxgrasp::plan CLI11::CLI11 spdlog::spdlog voxgrasp_warnings)

if(VOXGRASP_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_*.cpp)
  add_executable(voxgrasp_bench ${bench_sources})
  target_link_libraries(voxgrasp_bench PRIVATE voxgrasp::core voxgrasp::nn voxgrasp::data
                        voxgrasp::train voxgrasp::plan benchmark::benchmark_main voxgrasp_warnings)
endif()
