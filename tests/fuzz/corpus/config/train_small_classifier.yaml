# Small grasp classifier on the small autoencoder's frozen encoder.
model: classifier
data: runs/datagen/grasps.h5
encoder: models/small/autoencoder.h5
out: models/small
seed: 0
threads: 2
epochs: 90
batch_size: 64
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
feature_cache: {disk: true, batch: 64}
optimizer: {type: adam, lr: 1.0e-3, schedule: step, step_size: 30, gamma: 0.1}
# Wider than the paper's 128-64 / 14-8 / 64-32, which underfit this data (train loss 0.45, val
# 0.47) and whose logit the planner exploits: docs/training.md, "Classifier widths". Inputs are
# standardised by the training rows' statistics (standardize_inputs, the default), and the loss is
# the plain likelihood (pos_weight 1), so p is calibrated for MAP inference: docs/training.md,
# "Standardised inputs".
network: {object_widths: [256, 128], config_widths: [128, 64], head_widths: [256, 128], norm: batch,
          activation: elu, seed: 3, pos_weight: 1.0}
