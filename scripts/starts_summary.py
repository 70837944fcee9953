#!/usr/bin/env python3
"""Per grasp type and planner, from a benchmark's starts.csv: the starts, the share in which the
classifier's p rose, and the L-BFGS-B iterations (median, share at the cap).

    scripts/starts_summary.py runs/results/benchmark/starts.csv [--cap 100]
"""
import argparse
import csv
import statistics
import sys
from collections import defaultdict


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv", help="starts.csv of voxgrasp benchmark")
    ap.add_argument("--cap", type=int, default=100, help="L-BFGS-B's iteration cap (plan.lbfgsb.max_iterations)")
    a = ap.parse_args()
    rows = defaultdict(list)
    try:
        with open(a.csv, newline="") as f:
            for r in csv.DictReader(f):
                rows[(r["type"], r["planner"])].append(r)
    except (OSError, KeyError) as e:
        sys.exit(f"starts_summary: {a.csv}: {e}")
    print(f"{'type':9} {'planner':8} {'starts':>6} {'p rose':>7} {'median it':>9} {'at cap':>7}")
    for (t, p), rs in sorted(rows.items()):
        it = [int(r["iterations"]) for r in rs]
        rose = sum(r["raised"] == "1" for r in rs) / len(rs)
        cap = sum(i >= a.cap for i in it) / len(rs)
        print(f"{t:9} {p:8} {len(rs):6d} {100 * rose:6.1f}% {statistics.median(it):9.0f} {100 * cap:6.1f}%")


if __name__ == "__main__":
    main()
