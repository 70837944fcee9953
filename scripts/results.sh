#!/usr/bin/env bash
# The measured results of docs/training.md ("Table 2") and docs/planning_benchmark.md, end to end:
# reconstruction grids of 300 primitives (8 views each), the small autoencoder, 288,000 grasp
# attempts over 1,800 other primitives (8 views x 20), the classifier, MDN and GMM (small configs),
# their evaluation on held-out objects, the planning benchmark on 30 further primitives never
# used in training, and the two judges' agreement on the heuristic's attempts. With the YCB scans
# present (YCB, default ../shared/meshes/ycb) both data sets add them as a second object source
# (8 reconstruction views, 40 grasp views per scan), training splits each source by object
# (split.yaml: 20% test, 10% validation), evaluation prints the tables per source, and the
# benchmark also runs on the scans of the test split. Without the scans: primitives alone.
# Steps whose output exists are skipped (rerun to resume).
#
#   scripts/results.sh              # run folder runs/results
#   RUN=DIR scripts/results.sh      # another run folder
#   KINDS=all scripts/results.sh    # the training primitives' kinds (docs/geometry.md "Household
#                                   # kinds"; default the five basic ones); the benchmark's held-out
#                                   # primitives stay the basic kinds
#   YCB= scripts/results.sh         # primitives only, even with the scans present
#   SCAN_VIEWS=120 scripts/results.sh  # grasp-data views per scan (default 40)
#   PRIM_MIN_EXTENT=0.025 scripts/results.sh  # smallest extent of the grasp data's primitives, m
#                                   # (default 0.05; the benchmark's held-out primitives keep 5-14 cm)
#   SCAN_SCALES="0.7 0.85 1.2" scripts/results.sh  # the grasp data adds each scan at these scales
#                                   # too, as the source ycb_scaled (one mesh stays in one split part)
#   SCAN_REPEATS=3 scripts/results.sh  # the classifier, MDN and GMM list each training row of a
#                                   # scan 3 times (train's source_repeats; default 1)
#   PROPOSALS=runs/results14/models scripts/results.sh  # a second round of grasp data: on each
#                                   # view of a training object of that folder's classifier,
#                                   # PROPOSALS_PER_VIEW (default 8) of the 20 grasps are planned on
#                                   # its models (MDN prior; docs/training.md "Planner proposals")
#   VOXGRASP=/tmp/vg scripts/results.sh  # this executable instead of building build/bin/voxgrasp
#                                   # (a copy keeps a long run apart from rebuilds of build/)
set -euo pipefail
cd "$(dirname "$0")/.."
if [ -n "${VOXGRASP:-}" ]; then
  V=$VOXGRASP
  [ -x "$V" ] || { echo "results: VOXGRASP=$V is not an executable" >&2; exit 2; }
else
  TARGETS=${TARGETS:-voxgrasp} scripts/setup.sh
  V=build/bin/voxgrasp
fi
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
R=${RUN:-runs/results}
M=$R/models
mkdir -p "$R" "$M"
step() { echo "== $(date +%H:%M:%S) $*"; }
YCB=${YCB-../shared/meshes/ycb}
if [ -n "$YCB" ] && [ -d "$YCB" ] && ls "$YCB" | grep -qiE '\.(ply|obj|stl)$'; then
  echo "results: the scans of $YCB as a second object source"
else
  [ -n "$YCB" ] && echo "results: no scans in '$YCB': primitives only"
  YCB=""
fi
KIND_KEY=${KINDS:+, kinds: $KINDS}
# objects.sources of a data job: N primitives (of KINDS), then the scans with V views each, then the
# scans again at each further scale of the third argument (a space-separated list; grasp data) as
# the source ycb_scaled (train splits each mesh into one part whatever its scale and source).
sources() {
  local extra="" sc
  for sc in ${3:-}; do extra+=", {meshes: $YCB, name: ycb_scaled, scale: $sc, views_per_object: $2}"; done
  echo "objects.sources=[{primitives: $1$KIND_KEY}${YCB:+, {meshes: $YCB, name: ycb, views_per_object: $2\}$extra}]"
}

# Hand-sized primitives (5-14 cm) in stable resting poses, as the grasp data's objects; another
# seed, so the autoencoder never sees a grasp-data object.
step "reconstruction data"
[ -f "$R/recon/done" ] || {
  $V datagen reconstruction --config configs/datagen/reconstruction.yaml --out "$R/recon/reconstruction.h5" \
    --set seed=12 --set "$(sources 300 8)" --set views_per_object=8 \
    --set objects.primitive.min_extent=0.05 --set objects.primitive.max_extent=0.14 \
    --set scene.random_orientation=false
  touch "$R/recon/done"; }

step "autoencoder"
[ -f "$M/autoencoder.h5" ] || $V train -q --config configs/train/small/autoencoder.yaml \
  --set data="$R/recon/reconstruction.h5" --out "$M" --set epochs=12 --set 'optimizer.milestones=[8, 11]'

step "grasp data"
[ -f "$R/grasps/done" ] || {
  $V datagen grasps --config configs/datagen/grasps.yaml --out "$R/grasps/grasps.h5" \
    --set seed=11 --set "$(sources 1800 "${SCAN_VIEWS:-40}" "${SCAN_SCALES:-}")" --set views_per_object=8 --set grasps_per_view=20 \
    --set objects.primitive.min_extent="${PRIM_MIN_EXTENT:-0.05}" \
    ${PROPOSALS:+--set "proposals.models=$PROPOSALS" --set "proposals.per_view=${PROPOSALS_PER_VIEW:-8}"}
  touch "$R/grasps/done"; }

D=$R/grasps/grasps.h5
# The scans' training rows weigh SCAN_REPEATS times (train's source_repeats, docs/training.md).
REPEATS=()
[ -n "$YCB" ] && [ "${SCAN_REPEATS:-1}" != 1 ] && REPEATS=(--set "source_repeats.ycb=$SCAN_REPEATS")
step "classifier, MDN, GMM"
[ -f "$M/classifier.h5" ] || $V train -q --config configs/train/small/classifier.yaml --set data="$D" \
  --set encoder="$M/autoencoder.h5" --out "$M" "${REPEATS[@]}"
if [ ! -f "$M/mdn.h5" ]; then
  mkdir -p "$M/mdn"
  # Same data and encoder as the classifier: its cached features are valid for the MDN too.
  [ -f "$M/mdn/features.h5" ] || cp "$M/classifier/features.h5" "$M/mdn/features.h5"
  $V train -q --config configs/train/small/mdn.yaml --set data="$D" --set encoder="$M/autoencoder.h5" --out "$M" \
    "${REPEATS[@]}"
fi
[ -f "$M/gmm.h5" ] || $V train -q --config configs/train/small/gmm.yaml --set data="$D" --out "$M" "${REPEATS[@]}"

step "evaluation on held-out objects"
$V evaluate --config configs/train/small/autoencoder.yaml --set data="$R/recon/reconstruction.h5" --set out="$M"
$V evaluate --config configs/train/small/classifier.yaml --set data="$D" --set encoder="$M/autoencoder.h5" --set out="$M"
$V evaluate --config configs/train/small/mdn.yaml --set data="$D" --set encoder="$M/autoencoder.h5" --set out="$M"
$V evaluate --config configs/train/small/gmm.yaml --set data="$D" --set out="$M"

step "planning benchmark (30 held-out primitives x 4 poses x 2 types)"
[ -f "$R/benchmark/benchmark.json" ] || $V benchmark --config configs/benchmark.yaml --models "$M" \
  --out "$R/benchmark" --set objects.primitives=30 --set poses_per_object=4 --set judge=both
if [ -n "$YCB" ]; then
  step "planning benchmark (the scans of the test split x 4 poses x 2 types)"
  [ -f "$R/benchmark_ycb/benchmark.json" ] || $V benchmark --config configs/benchmark.yaml --models "$M" \
    --out "$R/benchmark_ycb" --meshes "$YCB" --set objects.training_objects=skip --set poses_per_object=4 \
    --set judge=both
fi
# The two judges on the heuristic's own attempts (docs/physics_judge.md, "The agreement study"),
# so that a change to the heuristic or a judge shows in every results run.
step "judge agreement (the heuristic's attempts on 50 other primitives${YCB:+ and the scans})"
[ -f "$R/agreement/agreement.txt" ] || $V agreement --config configs/agreement.yaml --out "$R/agreement" \
  --set "objects.meshes=$YCB" > "$R/agreement.log"
grep -m1 "^all:" "$R/agreement/agreement.txt"
step "done"
