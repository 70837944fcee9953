# Model sizes of the paper (DESIGN.md "The networks"); read by nn/model_config.h's *_from_yaml.
autoencoder:
  encoder: {grid: 32, channels: [8, 16, 32, 64], fc: 343, latent: 100, norm: batch, activation: elu, seed: 1}
  decoder: {channels: [64, 32, 16, 8], norm: batch, activation: elu, seed: 2}
  pos_weight: 1.0
classifier:
  object_widths: [128, 64]
  config_widths: [14, 8]
  head_widths: [64, 32]
  norm: batch
  activation: elu
  seed: 3
mdn:
  object_widths: [128, 32]
  components: 2
  norm: batch
  activation: relu
  seed: 4
