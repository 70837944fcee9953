# Small autoencoder that trains in minutes on 2 cores (narrow layers, few epochs).
model: autoencoder
data: runs/datagen/reconstruction.h5
out: models/small
seed: 0
threads: 2
epochs: 10
batch_size: 16
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
optimizer:
  type: sgd
  lr: 1.0e-2
  momentum: 0.9
  schedule: multistep
  milestones: [6, 9]
  gamma: 0.1
network:                        # configs/models/small.yaml widths
  encoder: {grid: 32, channels: [4, 8, 8, 16], fc: 64, latent: 32, norm: batch, activation: elu, seed: 1}
  decoder: {channels: [16, 8, 8, 4], norm: batch, activation: elu, seed: 2}
  pos_weight: 1.0
