#!/usr/bin/env bash
# Set up (install what is missing, build) and run every test with CTest.
#   scripts/test.sh               # all tests
#   scripts/test.sh -R Gradcheck  # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
cd "$BUILD_DIR"
# ctest runs tests side by side; sleeping (not spinning) OpenMP waits keep them from stalling
# each other on 2 cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
