#!/usr/bin/env bash
# Training epochs at 1 and 2 ranks: each model of the small configs trained for a few epochs in one
# process with 1 thread, in one process with 2 threads, and under `mpirun -np 2 ... --mpi` with 1
# thread per rank, REPS times each; prints every epoch's seconds (metrics.csv) and the speed-ups
# over one process with 1 thread (docs/scaling.md, "Measured on this machine").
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
    echo "train_scaling: $model rep $rep: 1 process, 1 thread"
    "$V" "${common[@]}" --out "$OUT/single_$rep" --set threads=1 >/dev/null
    echo "train_scaling: $model rep $rep: 1 process, 2 threads"
    "$V" "${common[@]}" --out "$OUT/one_$rep" --set threads=2 >/dev/null
    echo "train_scaling: $model rep $rep: mpirun -np 2"
    mpirun "${root[@]}" -np 2 "$V" "${common[@]}" --out "$OUT/two_$rep" --set threads=1 --mpi >/dev/null
  done
done
python3 - "$OUT" "$REPS" <<'PY'
import csv, sys
out, reps = sys.argv[1], int(sys.argv[2])
runs = [("single", "1 process, 1 thread"), ("one", "1 process, 2 threads"), ("two", "mpirun -np 2, 1 thread each")]
print("| model | epochs | " + " | ".join(f"{name} (s per epoch, mean)" for _, name in runs) +
      " | speed-up 2 threads | speed-up 2 ranks |")
print("|---|---|" + "---|" * (len(runs) + 2))
for model in ["autoencoder", "classifier", "mdn"]:
    mean = {}
    cells = []
    for kind, _ in runs:
        secs = []
        for rep in range(1, reps + 1):
            with open(f"{out}/{kind}_{rep}/{model}/metrics.csv") as f:
                secs += [float(r["seconds"]) for r in csv.DictReader(f)]
        mean[kind] = sum(secs) / len(secs)
        cells.append(" / ".join(f"{x:.2f}" for x in secs) + f" ({mean[kind]:.2f})")
    n = len(secs) // reps
    print(f"| {model} | {n} x {reps} | " + " | ".join(cells) +
          f" | {mean['single'] / mean['one']:.2f} | {mean['single'] / mean['two']:.2f} |")
PY
