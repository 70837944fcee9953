# Grasp success classifier, the paper's settings: Adam, batch 64, lr 1e-3 ÷10 every 30 epochs,
# 90 epochs, frozen encoder (features computed once and cached).
model: classifier
data: runs/datagen/grasps.h5
encoder: models/full/autoencoder.h5
out: models/full
seed: 0
threads: 0
epochs: 90
batch_size: 64
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
feature_cache: {disk: true, batch: 64}
optimizer:
  type: adam
  lr: 1.0e-3
  beta1: 0.9
  beta2: 0.999
  eps: 1.0e-8
  schedule: step
  step_size: 30
  gamma: 0.1
network: {}                     # object [128, 64], config [14, 8], head [64, 32], batch norm, ELU
