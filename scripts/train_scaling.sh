#!/usr/bin/env bash
# Training epochs at 1 and 2 processes: each model of the small configs trained for a few epochs
# alone (threads: 2) and under `mpirun -np 2 ... --mpi` (threads: 1 per rank), REPS times each;
# prints every epoch's seconds (metrics.csv) and the mean speed-up (docs/scaling.md, "Measured").
# The data and the encoder come from a quickstart run (scripts/quickstart.sh).
#   scripts/train_scaling.sh [QUICKSTART_RUN] [OUT]   # defaults runs/quickstart, runs/train_scaling
set -euo pipefail
cd "$(dirname "$0")/.."
RUN=${1:-runs/quickstart}
OUT=${2:-runs/train_scaling}
REPS=${REPS:-2}
V=${VOXGRASP:-build/bin/voxgrasp}
for f in "$RUN/recon/reconstruction.h5" "$RUN/grasps/grasps.h5" "$RUN/models/autoencoder.h5"; do
  [ -f "$f" ] || { echo "train_scaling: $f not found: run scripts/quickstart.sh first" >&2; exit 1; }
done
command -v mpirun >/dev/null || { echo "train_scaling: mpirun not found (scripts/setup.sh installs openmpi-bin)" >&2; exit 1; }
root=()
[ "$(id -u)" = 0 ] && root=(--allow-run-as-root)
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
rm -rf "$OUT"
mkdir -p "$OUT"
# model epochs data
jobs=("autoencoder 2 $RUN/recon/reconstruction.h5" "classifier 5 $RUN/grasps/grasps.h5" "mdn 5 $RUN/grasps/grasps.h5")
for j in "${jobs[@]}"; do
  read -r model epochs data <<<"$j"
  common=(train -q --config "configs/train/small/$model.yaml" --set "data=$data" --set "epochs=$epochs")
  [ "$model" = autoencoder ] || common+=(--set "encoder=$RUN/models/autoencoder.h5")
  for rep in $(seq "$REPS"); do
    echo "train_scaling: $model rep $rep: 1 process"
    "$V" "${common[@]}" --out "$OUT/one_$rep" --set threads=2 >/dev/null
    echo "train_scaling: $model rep $rep: mpirun -np 2"
    mpirun "${root[@]}" -np 2 "$V" "${common[@]}" --out "$OUT/two_$rep" --set threads=1 --mpi >/dev/null
  done
done
python3 - "$OUT" "$REPS" <<'PY'
import csv, sys
out, reps = sys.argv[1], int(sys.argv[2])
print("| model | epochs | 1 process (s per epoch) | mpirun -np 2 (s per epoch) | speed-up |")
print("|---|---|---|---|---|")
for model in ["autoencoder", "classifier", "mdn"]:
    t = {}
    for kind in ["one", "two"]:
        secs = []
        for rep in range(1, reps + 1):
            with open(f"{out}/{kind}_{rep}/{model}/metrics.csv") as f:
                secs += [float(r["seconds"]) for r in csv.DictReader(f)]
        t[kind] = secs
    m1, m2 = sum(t["one"]) / len(t["one"]), sum(t["two"]) / len(t["two"])
    fmt = lambda v: " / ".join(f"{x:.2f}" for x in v)
    print(f"| {model} | {len(t['one']) // reps} x {reps} | {fmt(t['one'])} (mean {m1:.2f}) | "
          f"{fmt(t['two'])} (mean {m2:.2f}) | {m1 / m2:.2f} |")
PY
