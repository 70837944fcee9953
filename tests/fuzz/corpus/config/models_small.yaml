# Narrow variants for tests and laptop training (32³ grids, few channels and units).
autoencoder:
  encoder: {grid: 32, channels: [4, 8, 8, 16], fc: 64, latent: 32, norm: batch, activation: elu, seed: 1}
  decoder: {channels: [16, 8, 8, 4], norm: batch, activation: elu, seed: 2}
  pos_weight: 1.0
classifier:
  object_widths: [32, 16]
  config_widths: [14, 8]
  head_widths: [16, 8]
  norm: batch
  activation: elu
  seed: 3
mdn:
  object_widths: [32, 16]
  components: 2
  norm: batch
  activation: relu
  seed: 4
