#!/usr/bin/env python3
"""Plan a grasp from a numpy depth image, as robot code would: the camera's intrinsics, a uint16
depth frame in millimetres (what most RGB-D drivers give), one Planner loaded once.

    PYTHONPATH=build /usr/bin/python3 tools/python/examples/plan_from_numpy.py \
        --scene runs/demo --models models/small

--scene is a folder written by `voxgrasp render` (depth.png, camera.yaml, scene.yaml); with a
real camera, pass its frame to planner.plan() instead.
"""
import argparse
import os

import numpy as np
import voxgrasp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", required=True, help="scene folder of `voxgrasp render`")
    ap.add_argument("--models", required=True, help="models folder (classifier.h5, mdn.h5, gmm.h5)")
    ap.add_argument("--prior", default="mdn", choices=["mdn", "gmm", "uniform"])
    ap.add_argument("--type", default="side", choices=["side", "overhead"])
    args = ap.parse_args()

    camera = voxgrasp.Camera.from_yaml(os.path.join(args.scene, "camera.yaml"))
    # A driver's frame: uint16 millimetres, 0 = no reading, [height, width], C-contiguous.
    depth_m = voxgrasp.read_depth(os.path.join(args.scene, "depth.png"))
    depth_mm = np.round(depth_m * 1000.0).astype(np.uint16)

    planner = voxgrasp.Planner(args.models, hand="allegro_right", starts=4, seed=0)
    plan = planner.plan(depth_mm, camera, prior=args.prior, grasp_type=args.type)

    np.set_printoptions(precision=4, suppress=True)
    print(plan)
    print("theta (object frame):", plan.theta)
    print("palm in the camera frame:\n", plan.palm_pose["camera"])
    print(f"p(success) {plan.success_probability:.3f}, status {plan.status}, "
          f"{plan.timings['total'] * 1e3:.1f} ms")
    outcome = voxgrasp.simulate(plan, args.scene, judge="quasi_static")
    print("simulated on the true mesh:", outcome["quasi_static"]["outcome"])


if __name__ == "__main__":
    main()
