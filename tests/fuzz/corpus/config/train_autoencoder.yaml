# Voxel autoencoder, the paper's settings: momentum SGD 0.9, batch 64, lr 1e-3 ÷10 at epochs 20
# and 80, 100 epochs. `voxgrasp train --config configs/train/autoencoder.yaml`
model: autoencoder
data: runs/datagen/reconstruction.h5
out: models/full                # writes models/full/autoencoder.h5 and the run folder models/full/autoencoder/
seed: 0                         # shuffle of epoch e: Rng::stream(seed, e)
threads: 0                      # 0: all cores (resume bitwise needs the same thread count)
epochs: 100
batch_size: 64
select: best  # the model is the lowest validation loss's epoch (checkpoints/best.h5); last: the last epoch
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}   # by object
optimizer:
  type: sgd
  lr: 1.0e-3
  momentum: 0.9
  nesterov: false
  weight_decay: 0.0
  schedule: multistep
  milestones: [20, 80]
  gamma: 0.1
network: {}                     # nn/model_config.h defaults: the paper's full-size encoder/decoder
