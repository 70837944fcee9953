# voxgrasp agreement: the two judges on the same heuristic grasp attempts (data/datagen/agreement_study.h).
# Attempts are made as `datagen grasps` makes them; each is judged on the true mesh by the
# quasi-static simulator (simulator_config) and the MuJoCo physics judge (physics_config).
# Paths: hand and the *_config files are relative to this file; out and objects.meshes to the
# current folder (README "The command line").
seed: 3
out: runs/agreement
hand: hands/allegro.yaml
datagen_config: datagen/grasps.yaml  # scene, noise, render, perception and primitive shapes
simulator_config: sim/simulator.yaml
physics_config: sim/physics.yaml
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
