#!/usr/bin/env python3
"""Paired A/B timing of two voxgrasp_bench binaries on a noisy machine.

Each round runs binary A and binary B back to back (the order alternating), pinned to one CPU with
one OpenMP thread, and records the CPU time of every benchmark the filter selects. Prints, per
benchmark, the median time of each binary and the median and quartiles of the per-round ratio B/A:
neighbouring runs share the machine's state, so their ratio is steadier than either time.

    scripts/bench_paired.py OLD_BENCH NEW_BENCH ROUNDS [FILTER] [CPU]
    scripts/bench_paired.py /tmp/before_voxgrasp_bench build/bin/voxgrasp_bench 24 'PlanObjectiveGrad'
"""
import collections
import os
import statistics
import subprocess
import sys


def run(binary, bench_filter, cpu, env):
    out = subprocess.run(['taskset', '-c', cpu, binary, '--benchmark_filter=' + bench_filter,
                          '--benchmark_min_time=0.05', '--benchmark_format=csv'],
                         capture_output=True, text=True, env=env, check=True).stdout
    times = {}
    for line in out.splitlines():
        if line.startswith('"BM_'):
            fields = line.split(',')
            times[fields[0].strip('"')] = float(fields[3])  # cpu_time, in the benchmark's unit
    return times


def main():
    if len(sys.argv) < 4:
        sys.exit(__doc__)
    a_bin, b_bin, rounds = sys.argv[1], sys.argv[2], int(sys.argv[3])
    bench_filter = sys.argv[4] if len(sys.argv) > 4 else 'PlanObjectiveGrad'
    cpu = sys.argv[5] if len(sys.argv) > 5 else '1'
    env = dict(os.environ, OMP_WAIT_POLICY='passive', OMP_NUM_THREADS='1')
    ratios, ta, tb = (collections.defaultdict(list) for _ in range(3))
    for r in range(rounds):
        if r % 2 == 0:
            a, b = run(a_bin, bench_filter, cpu, env), run(b_bin, bench_filter, cpu, env)
        else:
            b, a = run(b_bin, bench_filter, cpu, env), run(a_bin, bench_filter, cpu, env)
        for name in a:
            if name in b:
                ratios[name].append(b[name] / a[name])
                ta[name].append(a[name])
                tb[name].append(b[name])
    for name in sorted(ratios):
        q = statistics.quantiles(ratios[name], n=4) if len(ratios[name]) > 1 else [ratios[name][0]] * 3
        print('%-28s A median %.3g  B median %.3g  B/A median %.3f (quartiles %.3f-%.3f)' %
              (name, statistics.median(ta[name]), statistics.median(tb[name]), statistics.median(ratios[name]),
               q[0], q[2]))


if __name__ == '__main__':
    main()
