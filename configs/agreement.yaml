# voxgrasp agreement: the two judges on the same heuristic grasp attempts (data/datagen/agreement_study.h).
# Attempts are made as `datagen grasps` makes them; each is judged on the true mesh by the
# quasi-static simulator (simulator_config) and the MuJoCo physics judge (physics_config).
seed: 3
out: runs/agreement
hand: configs/hands/allegro.yaml
datagen_config: configs/datagen/grasps.yaml  # scene, noise, render, perception and primitive shapes
simulator_config: configs/sim/simulator.yaml
physics_config: configs/sim/physics.yaml
objects:
  primitives: 50               # generated primitives (source "primitives"), written to OUT/primitives
  seed: 9101                   # their seed (not the training data's)
  meshes: ../shared/meshes/ycb  # a folder of real scans (source "scans"); skipped with a note when absent; "" = none
  scale: 1.0
views_per_object: 5
grasps_per_view: 5             # 50 x 5 x 5 + 39 scans x 5 x 5 = 2,225 attempts
overhead_fraction: -1          # < 0: the hand YAML's overhead_probability
pictures_per_cause: 2          # disagreement pictures per (quasi-static, MuJoCo) outcome pair
job:
  threads: 0                   # 0 = all cores
