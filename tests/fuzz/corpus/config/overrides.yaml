views: 4
noise:
  axial_sigma: 0.0015
out: runs/x
#--set
views=8
noise.axial_sigma=1e-4
optimizer.lr=[1, 2]
hand=hands/allegro.yaml
