#!/usr/bin/env bash
# The SIGKILL-and-resume tests at full strength: every job of tests/tools/test_kill_resume.cpp
# (datagen grasps, datagen reconstruction, train for each model) killed 20 times at seeded random
# moments and resumed, each final file compared dataset by dataset with an uninterrupted run's; and
# the full-disk case. ctest runs the same tests with 3 kills per job. Results: docs/reliability.md.
#   scripts/kill_resume.sh          # 20 kills per job
#   KILLS=50 scripts/kill_resume.sh
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
[ -x "$BUILD_DIR/bin/test_tools" ] || scripts/setup.sh
VOXGRASP_KILLS=${KILLS:-20} "$BUILD_DIR/bin/test_tools" --gtest_filter='KillResume*'
