#!/usr/bin/env bash
# The whole mission on built-in data (generated primitives, no scans needed): reconstruction data,
# the voxel autoencoder, grasp data labelled by the simulator, the grasp classifier, the MDN and GMM
# priors, their evaluation on held-out objects (the paper's Table 2 layout), then a planning
# benchmark on primitives no training set contains (success per planner and grasp type, with
# intervals) and a montage of the MDN planner's side grasps marked held or failed.
# Everything goes under one run folder; a step whose output exists is skipped, so a rerun resumes.
#
#   scripts/quickstart.sh           # models that work (the recipe of scripts/results.sh, smaller), runs/quickstart
#   scripts/quickstart.sh --tiny    # a seconds-long smoke run (tiny data; the models do not work), runs/quickstart_tiny
#   scripts/quickstart.sh --full    # the paper-scale configs (hours), runs/full
#   RUN=DIR scripts/quickstart.sh   # another run folder
set -euo pipefail
cd "$(dirname "$0")/.."

SCALE=default
for arg in "$@"; do
  case "$arg" in
    --tiny) SCALE=tiny ;;
    --full) SCALE=full ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "quickstart: unknown option '$arg' (use --tiny, --full or --help)" >&2; exit 2 ;;
  esac
done

# The pipeline needs the command line only; scripts/test.sh builds the tests and benchmarks.
TARGETS=${TARGETS:-voxgrasp} scripts/setup.sh
VG=build/bin/voxgrasp
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

# Data sizes, epochs and the benchmark per scale. Hand-sized primitives (5-14 cm) in stable resting
# poses for the autoencoder as for the grasp data, each from its own seed (no object in both).
SMALL_PRIMITIVES=(--set objects.primitive.min_extent=0.05 --set objects.primitive.max_extent=0.14
                  --set scene.random_orientation=false)
case "$SCALE" in
  default)
    RUN=${RUN:-runs/quickstart}
    TRAIN=configs/train/small
    RECON_SET=(--set seed=12 --set objects.primitives=100 --set views_per_object=8 "${SMALL_PRIMITIVES[@]}")
    AE_SET=(--set epochs=12 --set 'optimizer.milestones=[8, 11]')
    GRASP_SET=(--set seed=11 --set objects.primitives=600 --set views_per_object=8 --set grasps_per_view=20)
    NET_SET=(--set epochs=45 --set optimizer.step_size=15)
    BENCH_SET=(--set objects.primitives=10 --set poses_per_object=2 --set judge=both)
    ;;
  tiny)
    RUN=${RUN:-runs/quickstart_tiny}
    TRAIN=configs/train/small
    RECON_SET=()
    AE_SET=()
    GRASP_SET=()
    NET_SET=()
    BENCH_SET=(--set objects.primitives=2 --set poses_per_object=1 --set plan.starts=2)
    ;;
  full)
    RUN=${RUN:-runs/full}
    TRAIN=configs/train
    RECON_SET=(--set objects.primitives=200 --set views_per_object=20)
    AE_SET=()
    GRASP_SET=(--set objects.primitives=200 --set views_per_object=10 --set grasps_per_view=10)
    NET_SET=()
    BENCH_SET=(--set objects.primitives=30 --set poses_per_object=4)
    ;;
esac
MODELS=$RUN/models
# Files a previous run wrote with an older voxgrasp (HDF5 without checksums) are converted in
# place, the old ones kept as NAME.h5.old; current files are skipped (docs/perception.md, "HDF5 layer").
if [ -d "$RUN" ]; then "$VG" upgrade-h5 --quiet "$RUN"; fi
mkdir -p "$RUN" "$MODELS"
START=$(date +%s)
TIMES=$RUN/step_times.txt  # one line per step that ran, appended (a rerun keeps the earlier lines)

step() {  # step NAME DONE_FILE COMMAND...: runs COMMAND unless DONE_FILE exists, prints its time
  local name=$1 done_file=$2
  shift 2
  if [ -e "$done_file" ]; then
    echo "== $name: done already ($done_file)"
    return
  fi
  echo "== $name"
  local t0
  t0=$(date +%s)
  "$@"
  local secs=$(( $(date +%s) - t0 ))
  echo "== $name: ${secs} s"
  echo "$(date -u +%FT%TZ) $name: ${secs} s" >> "$TIMES"
}

R=$RUN/recon/reconstruction.h5
D=$RUN/grasps/grasps.h5
step "reconstruction data" "$RUN/reconstruction.done" \
  bash -c "$VG datagen reconstruction --out $R ${RECON_SET[*]:-} && touch $RUN/reconstruction.done"
step "train autoencoder" "$MODELS/autoencoder.h5" \
  "$VG" train --config "$TRAIN/autoencoder.yaml" --set data="$R" --out "$MODELS" "${AE_SET[@]}"
# (Making the grasp data beside the autoencoder was slower in all, 163 s against 152 s in turn:
# both use both cores.)
step "grasp data" "$RUN/grasps.done" \
  bash -c "$VG datagen grasps --out $D ${GRASP_SET[*]:-} && touch $RUN/grasps.done"
step "train classifier" "$MODELS/classifier.h5" \
  "$VG" train --config "$TRAIN/classifier.yaml" --set data="$D" --set encoder="$MODELS/autoencoder.h5" \
  --out "$MODELS" "${NET_SET[@]}"
# Same data and encoder as the classifier: its cached features serve the MDN too.
if [ ! -e "$MODELS/mdn.h5" ] && [ -e "$MODELS/classifier/features.h5" ] && [ ! -e "$MODELS/mdn/features.h5" ]; then
  mkdir -p "$MODELS/mdn" && cp "$MODELS/classifier/features.h5" "$MODELS/mdn/features.h5"
fi
step "train mdn" "$MODELS/mdn.h5" \
  "$VG" train --config "$TRAIN/mdn.yaml" --set data="$D" --set encoder="$MODELS/autoencoder.h5" \
  --out "$MODELS" "${NET_SET[@]}"
step "fit gmm" "$MODELS/gmm.h5" \
  "$VG" train --config "$TRAIN/gmm.yaml" --set data="$D" --out "$MODELS"

EVAL=$RUN/evaluation.txt
evaluate_all() {
  {
    "$VG" evaluate --config "$TRAIN/autoencoder.yaml" --set data="$R" --set out="$MODELS"
    "$VG" evaluate --config "$TRAIN/classifier.yaml" --set data="$D" --set encoder="$MODELS/autoencoder.h5" \
      --set out="$MODELS" --reliability "$RUN/reliability.png"
    "$VG" evaluate --config "$TRAIN/mdn.yaml" --set data="$D" --set encoder="$MODELS/autoencoder.h5" --set out="$MODELS"
    "$VG" evaluate --config "$TRAIN/gmm.yaml" --set data="$D" --set out="$MODELS"
  } > "$EVAL.part"
  mv "$EVAL.part" "$EVAL"
}
step "evaluate on held-out objects" "$EVAL" evaluate_all
cat "$EVAL"

B=$RUN/benchmark
step "planning benchmark on held-out primitives" "$B/benchmark.json" \
  bash -c "$VG benchmark --models $MODELS --out $B ${BENCH_SET[*]} > $B.txt.part && mv $B.txt.part $B.txt"
cat "$B.txt"

echo
echo "== quickstart finished in $(( $(date +%s) - START )) s; run folder $RUN"
echo "   step times        $TIMES"
echo "   models            $MODELS/{autoencoder,classifier,mdn,gmm}.h5 (training curves: $MODELS/*/curves.png)"
echo "   evaluation        $EVAL (reliability diagram $RUN/reliability.png)"
echo "   benchmark         $B.txt, $B/benchmark.csv, $B/benchmark.json"
for m in "$B"/montage_*.png; do [ -e "$m" ] && echo "   montage           $m"; done
echo "   plan your own     $VG plan --depth DEPTH.png --camera CAMERA.yaml --models $MODELS --out DIR"
