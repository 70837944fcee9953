# libFuzzer harnesses, one per loader of outside input (scripts/fuzz.sh; docs/reliability.md
# "Fuzzing"). Built only with -DVOXGRASP_FUZZ=ON and clang; the project itself is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (scripts/fuzz.sh sets the flags), the harnesses are
# linked with -fsanitize=fuzzer, which brings libFuzzer's main.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VOXGRASP_FUZZ needs clang (libFuzzer): CXX=clang++ (scripts/fuzz.sh)")
endif()

# voxgrasp_fuzzer(<name> <libraries or extra sources...>): fuzz_<name> from fuzz_<name>.cpp.
function(voxgrasp_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} voxgrasp_warnings voxgrasp_arch)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

# The config reader alone (tools/config.cpp and the shipped-file lookup it uses), not the whole
# command-line library, which would pull in PCL, MuJoCo and the planner.
set_source_files_properties(${PROJECT_SOURCE_DIR}/tools/shipped_files.cpp PROPERTIES COMPILE_DEFINITIONS
                            VOXGRASP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
voxgrasp_fuzzer(config SOURCES ${PROJECT_SOURCE_DIR}/tools/config.cpp ${PROJECT_SOURCE_DIR}/tools/shipped_files.cpp
                LIBS voxgrasp::core yaml-cpp CLI11::CLI11)
voxgrasp_fuzzer(camera LIBS voxgrasp::render)
voxgrasp_fuzzer(depth LIBS voxgrasp::render)
voxgrasp_fuzzer(mesh LIBS voxgrasp::render)
voxgrasp_fuzzer(grasps LIBS voxgrasp::io)
voxgrasp_fuzzer(reconstruction LIBS voxgrasp::io)
voxgrasp_fuzzer(checkpoint LIBS voxgrasp::nn)
# The hand model (URDF through urdfdom, the hand YAML); console_bridge to silence urdfdom's messages.
find_package(console_bridge REQUIRED)
voxgrasp_fuzzer(hand LIBS voxgrasp::hand console_bridge::console_bridge)
# The PCD reader alone (it needs Eigen and the render types, not PCL).
voxgrasp_fuzzer(pcd SOURCES ${PROJECT_SOURCE_DIR}/data/perception/pcd_input.cpp LIBS voxgrasp::render)

# The seed corpora's writer (a normal program on the project's writers; write_corpus.cpp).
add_executable(fuzz_write_corpus write_corpus.cpp)
target_link_libraries(fuzz_write_corpus PRIVATE voxgrasp::render voxgrasp::io voxgrasp::nn voxgrasp_warnings)
target_sources(fuzz_write_corpus PRIVATE ${PROJECT_SOURCE_DIR}/data/perception/pcd_input.cpp)
