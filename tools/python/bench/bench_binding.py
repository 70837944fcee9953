#!/usr/bin/env python3
"""The Python binding's overhead on planner.plan: the wall time of the Python call minus the C++
planning call it wraps (timed inside the binding, timings["call"]), over many plans of one depth
image. The overhead is the numpy conversion of the depth image, the GIL hand-off and building the
result; docs/benchmarks.md has the measured numbers.

    PYTHONPATH=build /usr/bin/python3 tools/python/bench/bench_binding.py --scene runs/demo --models models/small
"""
import argparse
import os
import statistics
import time

import numpy as np
import voxgrasp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True)
    ap.add_argument("--models", required=True)
    ap.add_argument("--plans", type=int, default=50)
    ap.add_argument("--starts", type=int, default=4)
    args = ap.parse_args()
    camera = voxgrasp.Camera.from_yaml(os.path.join(args.scene, "camera.yaml"))
    depth_m = voxgrasp.read_depth(os.path.join(args.scene, "depth.png"))
    depth_mm = np.round(depth_m * 1000.0).astype(np.uint16)
    planner = voxgrasp.Planner(args.models, starts=args.starts, seed=0)
    for name, depth in (("uint16 mm", depth_mm), ("float32 m", depth_m)):
        planner.plan(depth, camera)  # warm-up
        walls, calls = [], []
        for _ in range(args.plans):
            t0 = time.perf_counter()
            plan = planner.plan(depth, camera)
            walls.append(time.perf_counter() - t0)
            calls.append(plan.timings["call"])
        over = [w - c for w, c in zip(walls, calls)]
        print(f"{name} {depth.shape[1]}x{depth.shape[0]}, {args.plans} plans: C++ call median "
              f"{statistics.median(calls) * 1e3:.2f} ms; binding overhead median {statistics.median(over) * 1e3:.3f} ms, "
              f"max {max(over) * 1e3:.3f} ms")


if __name__ == "__main__":
    main()
