#!/usr/bin/env bash
# Set up (install what is missing, build) and run every test with CTest.
#   scripts/test.sh               # all tests
#   scripts/test.sh -R Gradcheck  # extra arguments go to ctest
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
BUILD_DIR=${BUILD_DIR:-build}
cd "$BUILD_DIR"
ctest --output-on-failure -j "${JOBS:-$(nproc)}" "$@"
