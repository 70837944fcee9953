# Small MDN prior on the small autoencoder's frozen encoder.
model: mdn
data: runs/datagen/grasps.h5
encoder: models/small/autoencoder.h5
out: models/small
seed: 0
threads: 2
epochs: 30
batch_size: 64
positives_only: true
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
feature_cache: {disk: true, batch: 64}
optimizer: {type: adam, lr: 1.0e-3, schedule: step, step_size: 10, gamma: 0.1}
network: {object_widths: [32, 16], components: 2, norm: batch, activation: relu, seed: 4}
