# voxgrasp benchmark: the simulated planning benchmark (docs/planning_benchmark.md; the paper's
# Figures 4 and 5 in simulation).
#
#   voxgrasp benchmark --config configs/benchmark.yaml [--models DIR] [--meshes DIR] [--out DIR]
#       [--set poses_per_object=4] [--json] [--print-config]
#
# Every object x pose is a scene made exactly as `datagen grasps` makes its views (stable resting
# pose, noisy depth render, perception, partial 32^3 grid in the perceived object frame); every
# scene x grasp type x planner is one trial: plan, then simulate the plan on the TRUE mesh at its
# true pose (with judge: mujoco|both, in MuJoCo too). Writes OUT/benchmark.csv (one row per
# trial), OUT/benchmark.json, OUT/config.yaml and OUT/montage_<planner>_<type>.png (montage: below).

# Paths: hand and the *_config files are relative to this file; models, out and objects.meshes to
# the current folder (README "The command line").
seed: 7                        # scenes, planner starts, heuristic samples
models: runs/quickstart/models # classifier.h5, gmm.h5, mdn.h5 as `voxgrasp plan --models` reads them
out: runs/benchmark
hand: hands/allegro.yaml
simulator_config: sim/simulator.yaml          # the simulator that labelled the training grasps
judge: quasi_static            # quasi_static | mujoco | both: mujoco/both also judge every plan in MuJoCo
physics_config: sim/physics.yaml              # the MuJoCo judge's settings (read for judge mujoco or both)
poses_per_object: 2
types: [side, overhead]
planners: [heuristic, uniform, gmm, mdn]       # any subset, in the table's column order

objects:
  meshes: ""                   # folder of meshes never used in training; "" = generated primitives
  scale: 1.0
  # Generated primitives: the training data's generator with ANOTHER seed (datagen_config's seed
  # is refused), so these are new shapes and sizes from the same distribution; their extents and
  # tessellation are datagen_config's objects.primitive (override here: primitive: {max_extent: ..}).
  # A benchmark object identical to a training mesh recorded in the models' run folders is refused.
  # training_objects: skip leaves out (and counts) the given objects that a model trained or
  # validated on (same SHA-256 and scale): a scan folder whose test split is the evaluation set.
  # training_objects: only keeps just those objects: an in-sample diagnostic (how the planners do on
  # objects the models know), never a held-out result.
  training_objects: refuse       # refuse | skip | only
  primitives: 10
  seed: 9001

# Scenes, sensor noise, rendering, perception and the primitives' ranges come from the grasp-data
# config the models were trained on, so the benchmark sees what training saw; keys under scene:,
# noise:, render:, perception:, objects.primitive: here override single values (same names).
datagen_config: datagen/grasps.yaml

plan:                          # as `voxgrasp plan` (plan/planner.h)
  prior_weight: 0.5            # lambda
  starts: 4
  max_replacements: 5          # colliding results replaced by new starts (the paper's protocol)
  position_margin: 0.12        # metres around the object's box for the palm position
  palm_above_table: true
  collision_barrier: true      # +inf cost where the preshape penetrates the perceived object or table
  start_draws: 20              # starts drawn until collision-free, at most this often
  start_lift: 0.01             # metres a start that meets only the table is lifted (1 mm steps) to clear it
  scale_variables: true        # L-BFGS-B on θ / (the classifier's θ std): cm and 0.1 rad weigh alike
  collision_geometry: box      # box (the perceived box, covers the unseen side) | voxels (partial grid)
  table_clearance: 0.005       # metres every hand shape keeps above the perceived table
  box_margin: 0.0              # metres the perceived box grows on its sides and top (docs/planning_benchmark.md)
  collision_tolerance: 0.002   # metres of penetration of the perceived geometry tolerated
  max_iterations: 100          # L-BFGS-B
  optimizer: own               # own (plan/lbfgsb.cpp) | reference (L-BFGS-B 3.0 Fortran, docs/planning_benchmark.md)
  uniform:
    position_delta: 0.05       # metres around the heuristic start
    angle_delta: 0.15707963267948966   # 0.05 pi radians

montage:                       # OUT/montage_<planner>_<type>.png: every plan of one planner and type over
  write: true                  # its depth image, framed green (held) or red (failed, with the reason)
  planner: ""                  # "" = mdn when it runs, else the last planner listed
  type: ""                     # "" = the first type listed

job:
  threads: 0                   # 0 = OpenMP default
  parallel: trials             # trials (one plan per thread) or starts (each plan's starts in parallel)
