# Small MDN prior on the small autoencoder's frozen encoder.
model: mdn
data: runs/datagen/grasps.h5
encoder: models/small/autoencoder.h5
out: models/small
seed: 0
threads: 2
epochs: 90
batch_size: 64
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
positives_only: true
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
feature_cache: {disk: true, batch: 64}
optimizer: {type: adam, lr: 1.0e-3, schedule: step, step_size: 30, gamma: 0.1}
# 8 diagonal components (the paper: 2): the grasp vector's position and orientation are
# correlated, which a 2-component diagonal mixture cannot follow (held-out NLL -9.56 with 2,
# -10.74 with 8, docs/training.md).
network: {object_widths: [128, 64], components: 8, norm: batch, activation: relu, seed: 4}
