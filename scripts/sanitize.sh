#!/usr/bin/env bash
# Builds voxgrasp and its tests with sanitizers in a folder of their own and runs the CTest suite
# there (the packages come from scripts/setup.sh; run it once first).
#   scripts/sanitize.sh                 # AddressSanitizer + UndefinedBehaviorSanitizer, build-asan/, every test
#   scripts/sanitize.sh -R Physics      # extra arguments go to ctest
# Any report fails the test that triggered it (halt_on_error); third-party code is not instrumented.
set -euo pipefail
cd "$(dirname "$0")/.."
DIR=${BUILD_DIR:-build-asan}
FLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache} CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
if [ ! -f "$DIR/build.ninja" ]; then
  cmake -S . -B "$DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DVOXGRASP_BUILD_BENCH=OFF \
    -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_EXE_LINKER_FLAGS="$FLAGS"
fi
cmake --build "$DIR" -j "${JOBS:-$(nproc)}"
export ASAN_OPTIONS=${ASAN_OPTIONS:-halt_on_error=1:detect_leaks=1:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
cd "$DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
