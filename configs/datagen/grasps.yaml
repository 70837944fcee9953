# voxgrasp datagen grasps: heuristic grasps labelled by the grasp simulator (grasps.h5).
#
#   voxgrasp datagen grasps --config configs/datagen/grasps.yaml [--set grasps_per_view=50]
#       [--out runs/grasps/grasps.h5] [--meshes DIR]
#
# For every object and view: a random scene (object in a stable resting pose on the table), a
# noisy depth render, perception (object frame, size, partial 32^3 grid), then grasps_per_view
# side / overhead preshapes from the heuristic planner in the perceived frame (tuning: the hand
# YAML's heuristic_planner section), each simulated on the true mesh (configs/sim/simulator.yaml).
# One row per grasp. The file is written afresh (no resume yet).

seed: 1
out: runs/datagen/grasps.h5
views_per_object: 5
grasps_per_view: 20
overhead_fraction: -1.0      # < 0: the planner's overhead_probability; else the chance of overhead
hand: configs/hands/allegro.yaml
simulator_config: configs/sim/simulator.yaml

objects:
  meshes: ""                 # folder of meshes; "" = generated primitives
  scale: 1.0
  primitives: 20
  primitive:
    min_extent: 0.04
    max_extent: 0.15         # hand-sized: most larger primitives cannot be enclosed by the hand
    segments: 48
    rings: 24

scene:
  random_orientation: false  # grasp data: stable resting poses

job:
  threads: 0                 # 0 = OpenMP default
