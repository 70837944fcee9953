#!/usr/bin/env bash
# Builds voxgrasp and its tests with sanitizers in a folder of their own and runs the CTest suite
# there (the packages come from scripts/setup.sh; run it once first).
#   scripts/sanitize.sh                 # AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/, every test
#   scripts/sanitize.sh -R Physics      # extra arguments go to ctest
#   SANITIZE=thread scripts/sanitize.sh # ThreadSanitizer, build-tsan/, the parallel tests (TSAN_TESTS)
# Any report fails the test that triggered it (halt_on_error); third-party code is not instrumented.
# ThreadSanitizer is built with clang and LLVM's OpenMP runtime, whose Archer tool
# (OMP_TOOL_LIBRARIES) tells TSan about OpenMP's barriers and tasks; GCC's libgomp is invisible to
# TSan and would make every parallel loop a false report. Suppressions: scripts/tsan.supp (TSan) and
# scripts/lsan.supp (LeakSanitizer), third-party code only, each entry explained there.
set -euo pipefail
cd "$(dirname "$0")/.."
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
if [ "${SANITIZE:-address}" = thread ]; then
  DIR=${BUILD_DIR:-build-tsan}
  ARCHER=${ARCHER:-/usr/lib/llvm-14/lib/libarcher.so}
  for p in clang-14 libomp-14-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || {
      echo "sanitize: ThreadSanitizer needs $p (apt-get install $p)" >&2
      exit 2
    }
  done
  FLAGS="-fsanitize=thread -fno-omit-frame-pointer -g"
  if [ ! -f "$DIR/build.ninja" ]; then
    CC=clang CXX=clang++ cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXGRASP_BUILD_BENCH=OFF \
      -DVOXGRASP_PYTHON=OFF -DCMAKE_C_FLAGS="$FLAGS" -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS"
  fi
  cmake --build "$DIR" -j "${JOBS:-$(nproc)}"
  export OMP_TOOL_LIBRARIES=$ARCHER
  export TSAN_OPTIONS=${TSAN_OPTIONS:-halt_on_error=1 second_deadlock_stack=1 ignore_noninstrumented_modules=1 suppressions=$PWD/scripts/tsan.supp}
  # The tests whose code runs in parallel: OpenMP loops of datagen, the benchmark, the planner's
  # starts, perception and rendering, training's data loading and feature cache, the tape's
  # concurrent readers, the thread replicas of data-parallel training, the reference solver.
  TSAN_TESTS=${TSAN_TESTS:-'^(Tape|Determinism|DatagenGrasps|DatagenReconstruction|Benchmark|PlanPlanner|Solvers/PlanPlannerSolvers|PlanFromDepth|Solvers/PlanFromDepthSolvers|LbfgsbReference|Renderer|Perception|Trainers|FeatureCache|DataParallel|BatchNormReplicas|Resume|Gmm|Learning)\.'}
  cd "$DIR"
  ctest --output-on-failure -j "${JOBS:-$(nproc)}" -R "$TSAN_TESTS" "$@"
  exit
fi
DIR=${BUILD_DIR:-build-asan}
FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
if [ ! -f "$DIR/build.ninja" ]; then
  cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXGRASP_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS"
fi
cmake --build "$DIR" -j "${JOBS:-$(nproc)}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# LeakSanitizer: third-party code's own leaks only (scripts/lsan.supp, each rule explained there).
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/scripts/lsan.supp:print_suppressions=0}
# The ranks that mpirun starts (the MPI tests) run without leak detection: Open MPI 4.1 leaks
# inside MPI_Init, in components it dlcloses before exit, so the leaked blocks' frames have no
# module name a suppression could match. Address and undefined-behaviour checks stay on there,
# and the same datagen and training code runs with leak detection in the single-process tests.
# (mca_base_env_list sets variables in every rank; Open MPI splits it at ';', ASan accepts ',').
export OMPI_MCA_mca_base_env_list=${OMPI_MCA_mca_base_env_list:-"ASAN_OPTIONS=halt_on_error=1,detect_leaks=0"}
cd "$DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
