# A seconds-long `voxgrasp benchmark` for the README check and tests: 2 generated primitives x 1
# pose x both grasp types x 4 planners, 2 starts per plan. Otherwise as configs/benchmark.yaml.
#
#   voxgrasp benchmark --config configs/benchmark_small.yaml --models DIR --out DIR

# Paths: hand and the *_config files are relative to this file; models, out and objects.meshes to
# the current folder (README "The command line").
seed: 7
models: runs/quickstart/models
out: runs/benchmark_small
poses_per_object: 1
types: [side, overhead]
planners: [heuristic, uniform, gmm, mdn]
objects:
  meshes: ""
  primitives: 2
  seed: 9001                   # not the training data's seed (datagen_config's seed is refused)
datagen_config: datagen/grasps.yaml
plan:
  starts: 2
  max_replacements: 2
job:
  parallel: trials
