#!/usr/bin/env bash
# Set up (install what is missing, build), check the C++ layout (scripts/format.sh --check) and
# run every test with CTest.
#   scripts/test.sh               # all tests
#   scripts/test.sh -R Gradcheck  # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
EXTRA_PACKAGES="clang-format ${EXTRA_PACKAGES:-}" scripts/setup.sh
format=0
scripts/format.sh --check || format=$?
BUILD_DIR=${BUILD_DIR:-build}
cd "$BUILD_DIR"
# ctest runs tests side by side; sleeping (not spinning) OpenMP waits keep them from stalling
# each other on 2 cores.
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
# The tests ran even when the layout check failed; it still fails the run.
exit $format
