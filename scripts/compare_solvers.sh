#!/usr/bin/env bash
# The two L-BFGS-B solvers (plan.optimizer: own | reference) on the planning benchmark's problems:
# runs `voxgrasp benchmark` once per solver on held-out primitives and on the YCB scans (when
# ../shared/meshes/ycb exists), then compares them start by start (the same seed gives both
# solvers the same starts) and prints the success tables side by side (docs/planning_benchmark.md,
# "The two L-BFGS-B solvers").
#   scripts/compare_solvers.sh MODELS [OUT]   # OUT defaults to runs/solvers
#   SKIP_RUNS=1 scripts/compare_solvers.sh MODELS OUT   # only the comparison, from earlier runs
set -euo pipefail
cd "$(dirname "$0")/.."
MODELS=${1:?usage: scripts/compare_solvers.sh MODELS [OUT]}
OUT=${2:-runs/solvers}
V=${VOXGRASP:-build/bin/voxgrasp}
YCB=../shared/meshes/ycb
sets=(prims)
[ -d "$YCB" ] && sets+=(ycb) || echo "compare_solvers: $YCB not found, primitives only"

if [ -z "${SKIP_RUNS:-}" ]; then
  mkdir -p "$OUT"
  for s in own reference; do
    $V benchmark --config configs/benchmark.yaml --models "$MODELS" --out "$OUT/prims_$s" \
      --set objects.primitives=30 --set poses_per_object=4 --set judge=both --set plan.optimizer=$s
    if [ -d "$YCB" ]; then
      $V benchmark --config configs/benchmark.yaml --models "$MODELS" --out "$OUT/ycb_$s" \
        --meshes "$YCB" --set poses_per_object=4 --set judge=both --set plan.optimizer=$s
    fi
  done
fi

python3 - "$OUT" "${sets[@]}" <<'EOF'
import csv, json, statistics, sys
from collections import Counter, defaultdict

out, sets = sys.argv[1], sys.argv[2:]

def starts(path):
    rows = {}
    with open(path) as f:
        for r in csv.DictReader(f):
            rows[(r["object"], r["scene"], r["pose"], r["type"], r["planner"], r["start"])] = r
    return rows

for name in sets:
    own = json.load(open(f"{out}/{name}_own/benchmark.json"))
    ref = json.load(open(f"{out}/{name}_reference/benchmark.json"))
    print(f"\n## {name}: {own['trials']} trials per solver\n")
    print("success rate [95% interval], all objects (quasi-static judge | MuJoCo judge)\n")
    print("| type | planner | own | reference | own (MuJoCo) | reference (MuJoCo) |")
    print("|---|---|---|---|---|---|")
    for t in own["table"]:
        for p in own["table"][t]["all"]:
            cells = []
            for judge in ("table", "mujoco"):
                for d in (own, ref):
                    tab = d[judge] if judge == "table" else d[judge]["table"]
                    a = tab[t]["all"][p]
                    cells.append(f"{a['rate']:.2f} [{a['rate_ci95'][0]:.2f}, {a['rate_ci95'][1]:.2f}]")
            print(f"| {t} | {p} | " + " | ".join(cells) + " |")
    print("\nplanning time per plan, median / p95 (ms), all types\n")
    print("| planner | own | reference | ratio of medians |")
    print("|---|---|---|---|")
    for p, po in own["planners"].items():
        if p == "heuristic":
            continue
        a, b = po["time_s"], ref["planners"][p]["time_s"]
        print(f"| {p} | {1e3*a['median']:.1f} / {1e3*a['p95']:.1f} | {1e3*b['median']:.1f} / {1e3*b['p95']:.1f} "
              f"| {b['median']/a['median']:.2f} |")

    so, sr = starts(f"{out}/{name}_own/starts.csv"), starts(f"{out}/{name}_reference/starts.csv")
    keys = sorted(set(so) & set(sr))
    same_start = [k for k in keys if all(so[k][f"theta0_{d}"] == sr[k][f"theta0_{d}"] for d in range(14))]
    print(f"\nper start: {len(same_start)} starts with the same theta0 in both runs "
          f"(of {len(so)} own, {len(sr)} reference)\n")
    print("| type | planner | starts | final cost own / ref (median) | ref lower / equal / higher "
          "| iterations own / ref (mean) | evaluations own / ref (mean) |")
    print("|---|---|---|---|---|---|---|")
    groups = defaultdict(list)
    for k in same_start:
        groups[(k[3], k[4])].append(k)
    reasons = {"own": Counter(), "reference": Counter()}
    for (t, p), ks in sorted(groups.items()):
        co = [float(so[k]["cost"]) for k in ks]
        cr = [float(sr[k]["cost"]) for k in ks]
        lower = sum(r < o - 1e-6 * max(1, abs(o)) for o, r in zip(co, cr))
        higher = sum(r > o + 1e-6 * max(1, abs(o)) for o, r in zip(co, cr))
        it = [statistics.mean(int(s[k]["iterations"]) for k in ks) for s in (so, sr)]
        ev = [statistics.mean(int(s[k]["evaluations"]) for k in ks) for s in (so, sr)]
        print(f"| {t} | {p} | {len(ks)} | {statistics.median(co):.3f} / {statistics.median(cr):.3f} "
              f"| {lower} / {len(ks) - lower - higher} / {higher} | {it[0]:.1f} / {it[1]:.1f} | {ev[0]:.1f} / {ev[1]:.1f} |")
        for k in ks:
            reasons["own"][(t, so[k]["lbfgsb_status"])] += 1
            reasons["reference"][(t, sr[k]["lbfgsb_status"])] += 1
    print("\ntermination reasons (starts)\n")
    print("| type | reason | own | reference |")
    print("|---|---|---|---|")
    for key in sorted(set(reasons["own"]) | set(reasons["reference"])):
        print(f"| {key[0]} | {key[1]} | {reasons['own'][key]} | {reasons['reference'][key]} |")
EOF
