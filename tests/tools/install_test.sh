#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the installed binary from an empty folder: the
# shipped configs by path and by default for `datagen`, `train`, `plan` and `benchmark` at toy
# sizes, and the installed Python module finding the shipped hand. Leaves the toy models and a
# rendered scene in WORK/run for the Python tests (the ctest fixture voxgrasp_models).
#   tests/tools/install_test.sh BUILD_DIR WORK_DIR [PYTHON]
set -euo pipefail
BUILD=$(cd "$1" && pwd)
WORK=$2
PYTHON=${3:-}
rm -rf "$WORK"
mkdir -p "$WORK/run"
WORK=$(cd "$WORK" && pwd -P)
P=$WORK/prefix
cmake --install "$BUILD" --prefix "$P" > "$WORK/install.log"
V=$P/bin/voxgrasp
S=$P/share/voxgrasp/configs
for f in "$V" "$S/datagen/grasps.yaml" "$S/hands/allegro.yaml" "$S/hands/allegro_right.urdf"; do
  [ -e "$f" ] || { echo "install_test: $f was not installed"; exit 1; }
done
ls "$P"/lib/libvoxgrasp_*.a > /dev/null
[ -e "$P/include/voxgrasp/plan/planner.h" ] || { echo "install_test: headers were not installed"; exit 1; }

cd "$WORK/run"  # empty: no configs/ here
# Installed files only: the binary must not fall back to the checkout's configs.
export VOXGRASP_NO_SOURCE_TREE=1
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
set -x
# The default config is the installed one, and the paths inside it resolve against its folder.
effective=$("$V" datagen grasps --print-config)
grep -qx "hand: $S/hands/allegro.yaml" <<<"$effective"
grep -qx "simulator_config: $S/sim/simulator.yaml" <<<"$effective"
# datagen: by default and by path
"$V" datagen reconstruction --set objects.primitives=6 --set views_per_object=2 --out data/reconstruction.h5
"$V" datagen grasps --config "$S/datagen/grasps.yaml" --set objects.primitives=6 --set views_per_object=2 \
  --set grasps_per_view=10 --out data/grasps.h5
# train: the shipped small configs by path, data and outputs in the current folder
TRAIN=(--set epochs=2 --out models)
"$V" train -q --config "$S/train/small/autoencoder.yaml" --set data=data/reconstruction.h5 "${TRAIN[@]}"
for m in classifier mdn; do
  "$V" train -q --config "$S/train/small/$m.yaml" --set data=data/grasps.h5 --set encoder=models/autoencoder.h5 \
    "${TRAIN[@]}"
done
"$V" train -q --config "$S/train/small/gmm.yaml" --set data=data/grasps.h5 --out models
# plan with the default hand, on a rendered scene
"$V" render --primitive box --seed 7 --out scene
"$V" plan --depth scene/depth.png --camera scene/camera.yaml --models models --out plan
[ -s plan/plan.json ]
# benchmark: the default config, then the shipped small one by path
"$V" benchmark --models models --set objects.primitives=1 --set poses_per_object=1 --set plan.starts=2 \
  --set 'planners=[heuristic, mdn]' --out bench
"$V" benchmark --config "$S/benchmark_small.yaml" --models models --set objects.primitives=1 \
  --set 'planners=[mdn]' --out bench_small
[ -s bench/benchmark.json ] && [ -s bench_small/benchmark.json ]
set +x

if [ -n "$PYTHON" ]; then
  # Under AddressSanitizer the interpreter needs ASan's runtime preloaded, without leak detection
  # (CPython does not free its heap at exit): tests/CMakeLists.txt sets the path.
  PY=("$PYTHON")
  if [ -n "${VOXGRASP_PYTHON_ASAN_PRELOAD:-}" ]; then
    PY=(env LD_PRELOAD="$VOXGRASP_PYTHON_ASAN_PRELOAD" ASAN_OPTIONS="${ASAN_OPTIONS:-}:detect_leaks=0" "$PYTHON")
  fi
  # The installed package finds the installed share folder (not the source tree).
  PYTHONPATH=$(echo "$P"/lib/python3*/dist-packages) "${PY[@]}" -c "
import voxgrasp, sys
hand = voxgrasp._voxgrasp.shipped_hand('allegro_right')
assert hand.startswith('$P/share/voxgrasp/'), hand
planner = voxgrasp.Planner('models', starts=2)
camera = voxgrasp.Camera.from_yaml('scene/camera.yaml')
print('installed module:', voxgrasp.__file__, hand, camera)
"
fi
echo "install_test: passed"
