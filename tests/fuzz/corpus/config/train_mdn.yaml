# Mixture density network prior over successful grasps: Adam, batch 64, lr 1e-3 ÷10 every 30
# epochs, 90 epochs, frozen encoder.
model: mdn
data: runs/datagen/grasps.h5
encoder: models/full/autoencoder.h5
out: models/full
seed: 0
threads: 0
epochs: 90
batch_size: 64
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
positives_only: true
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
feature_cache: {disk: true, batch: 64}
optimizer:
  type: adam
  lr: 1.0e-3
  schedule: step
  step_size: 30
  gamma: 0.1
network: {}                     # object [128, 32] ReLU, 2 diagonal Gaussians over the 14-D θ
