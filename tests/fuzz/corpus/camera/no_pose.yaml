# Depth camera, ROS camera_info layout; world_from_camera: camera pose in the world (z up, table z = 0), quaternion order qx, qy, qz, qw
image_width: 64
image_height: 48
camera_name: voxgrasp_depth
camera_matrix:
  rows: 3
  cols: 3
  data: [60, 0, 31.5, 0, 61, 23.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [0, 0, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
projection_matrix:
  rows: 3
  cols: 4
  data: [60, 0, 31.5, 0, 0, 61, 23.5, 0, 0, 0, 1, 0]
