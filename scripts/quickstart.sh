#!/usr/bin/env bash
# The whole mission on built-in data: generate primitive objects, reconstruction data, train the
# autoencoder, grasp data, train the classifier and MDN and fit the GMM, evaluate, render a demo
# scene of an object held out of training, plan on it with each prior and simulate each plan.
# Everything goes under one run folder; a step whose output exists is skipped, so a rerun resumes.
#
#   scripts/quickstart.sh                  # small configs (minutes on 2 cores), run folder runs/quickstart
#   scripts/quickstart.sh --full           # the paper-scale configs (hours), run folder runs/full
#   RUN=DIR scripts/quickstart.sh          # another run folder
set -euo pipefail
cd "$(dirname "$0")/.."

SCALE=small
for arg in "$@"; do
  case "$arg" in
    --full) SCALE=full ;;
    -h|--help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "quickstart: unknown option '$arg' (use --full or --help)" >&2; exit 2 ;;
  esac
done

# The pipeline needs the command line only; scripts/test.sh builds the tests and benchmarks.
TARGETS=${TARGETS:-voxgrasp} scripts/setup.sh
VG=build/bin/voxgrasp
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}

if [ "$SCALE" = full ]; then
  RUN=${RUN:-runs/full}
  TRAIN=configs/train
  RECON_SET=(--set objects.primitives=200 --set views_per_object=20)
  GRASP_SET=(--set objects.primitives=200 --set views_per_object=10 --set grasps_per_view=10)
else
  RUN=${RUN:-runs/quickstart}
  TRAIN=configs/train/small
  RECON_SET=()
  GRASP_SET=()
fi
MODELS=$RUN/models
mkdir -p "$RUN"
START=$(date +%s)

step() {  # step NAME DONE_FILE COMMAND...: runs COMMAND unless DONE_FILE exists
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
  echo "== $name: $(( $(date +%s) - t0 )) s"
}

step "reconstruction data" "$RUN/reconstruction.done" \
  bash -c "$VG datagen reconstruction --out $RUN/recon/reconstruction.h5 ${RECON_SET[*]:-} && touch $RUN/reconstruction.done"
step "train autoencoder" "$MODELS/autoencoder.h5" \
  "$VG" train --config "$TRAIN/autoencoder.yaml" --set data="$RUN/recon/reconstruction.h5" --out "$MODELS"
step "grasp data" "$RUN/grasps.done" \
  bash -c "$VG datagen grasps --out $RUN/grasps/grasps.h5 ${GRASP_SET[*]:-} && touch $RUN/grasps.done"
for model in classifier mdn; do
  step "train $model" "$MODELS/$model.h5" \
    "$VG" train --config "$TRAIN/$model.yaml" --set data="$RUN/grasps/grasps.h5" \
    --set encoder="$MODELS/autoencoder.h5" --out "$MODELS"
done
step "fit gmm" "$MODELS/gmm.h5" \
  "$VG" train --config "$TRAIN/gmm.yaml" --set data="$RUN/grasps/grasps.h5" --out "$MODELS"

echo "== evaluate (held-out objects)"
"$VG" evaluate --config "$TRAIN/autoencoder.yaml" --set data="$RUN/recon/reconstruction.h5" --set out="$MODELS"
for model in classifier mdn; do
  "$VG" evaluate --config "$TRAIN/$model.yaml" --set data="$RUN/grasps/grasps.h5" \
    --set encoder="$MODELS/autoencoder.h5" --set out="$MODELS"
done
"$VG" evaluate --config "$TRAIN/gmm.yaml" --set data="$RUN/grasps/grasps.h5" --set out="$MODELS"

# A demo object that no training set contains: a primitive from another seed.
DEMO=$RUN/demo
step "render demo scene" "$DEMO/depth.png" \
  "$VG" render --primitive box --seed 424242 --out "$DEMO"

echo "== plan and simulate on $DEMO"
SUMMARY=$RUN/summary.txt
mkdir -p "$RUN/plans"
: > "$SUMMARY"
for prior in mdn gmm uniform; do
  out=$RUN/plans/$prior
  if "$VG" plan --depth "$DEMO/depth.png" --camera "$DEMO/camera.yaml" --models "$MODELS" \
      --prior "$prior" --type side --out "$out" > "$out.log" 2>&1; then
    sim=$("$VG" simulate --grasp "$out/plan.json" --scene "$DEMO" --out "$out/simulated.png" 2>&1 |
          grep -m1 '^outcome:' || echo "outcome: simulate failed")
    p=$(grep -m1 -o '"success_probability": *[0-9.eE+-]*' "$out/plan.json" | sed 's/.*: *//' |
        awk '{printf "%.3f", $1}')
    t=$(grep -m1 -o '"time_s": *[0-9.eE+-]*' "$out/plan.json" | sed 's/.*: *//' | awk '{printf "%.3f", $1}')
    echo "$prior: plan $out/plan.json, picture $out/plan.png, p(success) ${p:-?}, planning ${t:-?} s, simulated $sim" |
      tee -a "$SUMMARY"
  else
    echo "$prior: planning failed: $(tail -1 "$out.log")" | tee -a "$SUMMARY"
  fi
done
echo "== quickstart finished in $(( $(date +%s) - START )) s; run folder $RUN; summary $SUMMARY"
