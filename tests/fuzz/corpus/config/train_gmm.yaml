# GMM prior over successful grasps: 2 components, full covariance, k-means++ initialisation,
# restarts, EM until the mean log-likelihood gain is below 1e-3.
model: gmm
data: runs/datagen/grasps.h5
out: models/full
seed: 0
positives_only: true
split: {test_fraction: 0.2, val_fraction: 0.1, seed: 0}
gmm:
  components: 2
  restarts: 5
  max_iterations: 300
  kmeans_iterations: 10
  tol: 1.0e-3
  reg_covar: 1.0e-6
