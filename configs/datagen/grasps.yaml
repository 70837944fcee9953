# voxgrasp datagen grasps: heuristic grasps labelled by the grasp simulator (grasps.h5).
#
#   voxgrasp datagen grasps --config configs/datagen/grasps.yaml [--set grasps_per_view=50]
#       [--out runs/grasps/grasps.h5] [--meshes DIR] [--max-items N] [--fresh]
#
# For every object and view: a random scene (object in a stable resting pose on the table), a
# noisy depth render, perception (object frame, size, partial 32^3 grid), then grasps_per_view
# side / overhead preshapes from the heuristic planner in the perceived frame (tuning: the hand
# YAML's heuristic_planner section), each simulated on the true mesh (configs/sim/simulator.yaml).
# One row per grasp, with its outcome (held, collision, no_contact, slipped). Rows are appended and
# flushed view by view; running the same command again resumes an interrupted file (a different
# seed, view or grasp count, object list or hand is refused: use --fresh). The closing summary
# counts the whole file by grasp type and outcome.

# Paths: hand and the *_config files are relative to this file; out and objects.meshes to the
# current folder (README "The command line").
seed: 1
out: runs/datagen/grasps.h5
views_per_object: 5
grasps_per_view: 20
overhead_fraction: -1.0      # < 0: the planner's overhead_probability; else the chance of overhead
hand: ../hands/allegro.yaml
simulator_config: ../sim/simulator.yaml
simulator:
  judge: quasi_static          # quasi_static | mujoco (labels by the physics judge, ~40x slower: docs/physics_judge.md)
  physics_config: ../sim/physics.yaml       # judge mujoco

objects:
  meshes: ""                 # folder of meshes; "" = generated primitives
  scale: 1.0
  primitives: 20
  # sources: [{primitives: 1800}, {meshes: ../shared/meshes/ycb, scale: 1}]   # several sources in one
  #   file, in this order (replaces meshes / scale / primitives; at most one primitives entry, which
  #   may name its own kinds: {primitives: 1800, kinds: [box, cylinder, mug, bottle, bowl, banana]}).
  #   A meshes entry may add units: m | cm | mm (multiplies into scale; default m) and any entry
  #   views_per_object: V (its objects' views; default the job's views_per_object below), e.g.
  #   [{primitives: 1800}, {meshes: ../shared/meshes/ycb, scale: 1, views_per_object: 40}]
  #   (docs/hand_and_simulator.md "Objects from mesh files")
  primitive:
    min_extent: 0.05         # hand-sized: every extent 5–14 cm (the full primitive range is 4–25 cm)
    max_extent: 0.14         # (flat or long objects beyond it defeat most side grasps, docs/training.md)
    segments: 48
    rings: 24
    # kinds: [box, cylinder, sphere, ellipsoid, superquadric]   # the default, cycled in order; add
    #   household kinds mug, cup, bottle, bowl, banana, plank, hammer, box_cylinder, or all; their
    #   largest extent keeps to 5–14 cm, thin parts are thinner (docs/geometry.md "Household kinds")

proposals:                   # grasps planned on trained models besides the heuristic's: a second round
  models: ""                 # of data (docs/training.md "Planner proposals"). Models folder; "" = none
  prior: mdn                 # uniform | gmm | mdn
  per_view: 0                # the first per_view of each view's grasps_per_view (half side, half
                             # overhead: every planner start's result); 0 = heuristic grasps only
  objects: training          # training: only the objects of the models' classifier's train split
                             # (by SHA-256 and scale; needs its split.yaml and a data file with
                             # object identities), so validation and test rows stay heuristic; all
  # plan: {starts: ..., prior_weight: ...}   # the planner's settings (keys of configs/benchmark.yaml
  #   plan:); starts and max_replacements are set per view

scene:
  random_orientation: false  # grasp data: stable resting poses

job:
  resume: true               # continue an existing output file (--fresh overrides)
  max_items: -1              # stop after this many new views (-1 = all; --max-items overrides)
  batch_size: 0              # views per parallel batch (0 = 4 per thread)
  threads: 0                 # 0 = OpenMP default
