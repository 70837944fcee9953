# voxgrasp datagen reconstruction: partial-view / full-mesh voxel pairs for the autoencoder.
#
#   voxgrasp datagen reconstruction --config configs/datagen/reconstruction.yaml \
#       [--set views_per_object=50] [--out runs/recon/reconstruction.h5] [--meshes DIR]
#
# For every object and view: a random scene (object in a random orientation resting on the
# table, camera at a random distance / elevation / azimuth), a noisy depth render, perception
# (RANSAC table, clusters, object frame), the partial 32^3 grid of the perceived points, and the
# full grid of the true mesh voxelized in the *estimated* frame and size. Rows are appended and
# flushed as they are made; running the same command again resumes an interrupted file.
# Units: metres, degrees where a key says _deg. The default (20 primitives x 10 views) takes
# well under a minute on two cores.

seed: 1                      # everything random derives from it (item i uses Rng::stream(seed, i))
out: runs/datagen/reconstruction.h5
views_per_object: 10

objects:
  meshes: ""                 # folder of meshes (obj, ply, stl, ...); "" = generated primitives
  scale: 1.0                 # applied to loaded meshes (0.001 for millimetre files)
  primitives: 20             # how many primitives to generate when meshes is ""
  # sources: [{primitives: 300}, {meshes: ../shared/meshes/ycb, scale: 1}]   # several sources in one
  #   file, in this order (replaces meshes / scale / primitives; at most one primitives entry, which
  #   may name its own kinds: {primitives: 300, kinds: [box, mug, bottle]}).
  #   A meshes entry may add units: m | cm | mm (multiplies into scale; default m) and any entry
  #   views_per_object: V (its objects' views; default the job's views_per_object below), e.g.
  #   [{primitives: 300}, {meshes: ../shared/meshes/ycb, scale: 1, views_per_object: 40}]
  #   (docs/hand_and_simulator.md "Objects from mesh files")
  primitive:                 # written to <out folder>/primitives as OBJ
    min_extent: 0.04         # smallest extent along any axis (household kinds: of the largest one)
    max_extent: 0.25         # largest extent along any axis
    segments: 48
    rings: 24
    # kinds: [box, cylinder, sphere, ellipsoid, superquadric]   # the default, cycled in order; add
    #   household kinds mug, cup, bottle, bowl, banana, plank, hammer, box_cylinder, or all
    #   (docs/geometry.md "Household kinds")

scene:
  random_orientation: true   # reconstruction data: any orientation (lowered onto the table)
  camera:                    # Kinect v2 depth camera
    width: 512
    height: 424
    fx: 365.0
    fy: 365.0
    cx: 256.0
    cy: 212.0
  camera_distance_min: 0.55  # eye to look-at point
  camera_distance_max: 0.9
  elevation_min_deg: 30.0    # above the table plane
  elevation_max_deg: 75.0
  azimuth_min_deg: -180.0
  azimuth_max_deg: 180.0
  look_at_jitter: 0.02       # added to the object's centre, per axis
  object_yaw_min_deg: -180.0
  object_yaw_max_deg: 180.0
  table_x_min: -0.1          # object position on the table
  table_x_max: 0.1
  table_y_min: -0.1
  table_y_max: 0.1

render:
  table: true                # render the table plane z = 0
  table_half_extent: 0.0     # <= 0: infinite plane
  max_depth: 10.0

noise:                       # Kinect-style sensor noise (data/render/sensor_noise.h)
  enabled: true
  axial_sigma_base: 0.0015
  axial_sigma_quadratic: 0.0019
  axial_reference_depth: 0.4
  lateral_sigma_px: 0.5
  max_incidence_deg: 78.0
  edge_threshold: 0.02
  edge_dropout: 0.7
  random_dropout: 0.002
  min_range: 0.3
  max_range: 4.5
  quantization: 0.001

perception:                  # the same code (and keys) as planning from a real depth image
  min_depth: 0.2             # readings outside [min_depth, max_depth] are ignored
  max_depth: 3.0
  plane_method: pcl          # pcl (PCL's SACSegmentation, the default) | ransac (ours, PCL's model); docs/perception.md
  plane_stride: 4            # RANSAC sees every 4th pixel in u and v
  ransac_distance: 0.006     # inlier distance to the table plane
  ransac_iterations: 500
  min_table_fraction: 0.1    # of the sampled points must lie on the table
  use_camera_pose: true      # with a known camera pose, the table normal is within tilt of world z
  table_max_tilt_deg: 15.0
  above_table_margin: 0.006  # lower points count as table
  max_object_height: 0.6
  workspace_radius: 0.0      # horizontal radius around the optical axis' table point; 0 = anywhere
  voxel_leaf: 0.004          # downsampling before clustering
  cluster_tolerance: 0.015   # Euclidean clustering distance
  min_cluster_size: 30       # in downsampled points; smaller clusters are noise
  max_cluster_size: 1000000
  cluster_method: grid       # grid (ours, PCL's semantics, the default) | pcl (PCL's; same points, ~20 ms slower)
  choice: largest            # largest | nearest_center (centroid nearest the image centre)
  outlier_mean_k: 16         # statistical outlier removal (0 = off)
  outlier_stddev: 2.5
  frame:
    resting_tolerance: 0.01  # lowest point this close to the table: z extent starts at the table
    min_extent: 0.002
    footprint_cell: 0.003    # projected points de-duplicated per cell before PCA
    extent_trim: 0.002       # fraction of points ignored at each end when measuring extents

job:
  resume: true               # continue an existing output file (--fresh overrides)
  max_items: -1              # stop after this many new rows (-1 = all)
  batch_size: 0              # items per parallel batch (0 = 8 per thread)
  threads: 0                 # OpenMP threads (0 = OMP_NUM_THREADS / all cores)
