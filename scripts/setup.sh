#!/usr/bin/env bash
# Install the Debian packages voxgrasp needs (only those missing), then configure and build into
# build/. Idempotent: with nothing to install or rebuild it finishes in seconds.
#   scripts/setup.sh            # install + configure + build everything
#   BUILD_DIR=out scripts/setup.sh  # another build folder
#   VOXGRASP_NATIVE=OFF scripts/setup.sh  # portable binaries (no -march=native)
#   TARGETS=voxgrasp scripts/setup.sh     # build only these targets (quickstart: the CLI alone)
#   EXTRA_PACKAGES="clang-format" scripts/setup.sh  # install these Debian packages too
set -euo pipefail
cd "$(dirname "$0")/.."

PACKAGES=(
  build-essential cmake ninja-build pkg-config ccache
  libeigen3-dev libopencv-dev libpcl-dev libassimp-dev libembree-dev libceres-dev
  libyaml-cpp-dev libcli11-dev libhdf5-dev liburdfdom-dev libspdlog-dev libbullet-extras-dev libmujoco-dev
  liblbfgsb-dev libfcl-dev libopenmpi-dev openmpi-bin
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest
)
# Callers add their own (scripts/test.sh: clang-format for the format check).
read -r -a extra <<<"${EXTRA_PACKAGES:-}"
PACKAGES+=("${extra[@]}")

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

BUILD_DIR=${BUILD_DIR:-build}
NATIVE=${VOXGRASP_NATIVE:-ON}
JOBS=${JOBS:-$(nproc)}
export CCACHE_DIR=${CCACHE_DIR:-$HOME/.cache/ccache}
# Paths relative to the checkout, so a fresh clone elsewhere reuses the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_MAXSIZE=${CCACHE_MAXSIZE:-5G}
if [ ! -f "$BUILD_DIR/build.ninja" ]; then
  echo "setup: configuring $BUILD_DIR (Release, -march=native=$NATIVE)"
  cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=Release -DVOXGRASP_NATIVE="$NATIVE"
fi
TARGET_ARGS=()
if [ -n "${TARGETS:-}" ]; then
  for t in $TARGETS; do TARGET_ARGS+=(--target "$t"); done
fi
echo "setup: building $BUILD_DIR with $JOBS jobs${TARGETS:+ (targets: $TARGETS)}"
cmake --build "$BUILD_DIR" -j "$JOBS" "${TARGET_ARGS[@]}"
echo "setup: done; binaries in $BUILD_DIR/bin"
