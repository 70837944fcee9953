# Small GMM prior (the same model as the full one: EM is cheap).
model: gmm
data: runs/datagen/grasps.h5
out: models/small
seed: 0
positives_only: true
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
gmm: {components: 2, restarts: 3, max_iterations: 200, tol: 1.0e-3}
