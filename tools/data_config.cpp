// Config → data/ Options; see data_config.h.
#include "tools/data_config.h"

namespace voxgrasp::tools {

namespace {
// get() of `prefix.name` with `value` as the fallback, written back into `value`.
template <typename T>
void read(Config& c, const std::string& prefix, const char* name, T& value) {
  value = c.get<T>(prefix + "." + name, value);
}
}  // namespace

PerceptionOptions read_perception_options(Config& c, const std::string& p, const PerceptionOptions& defaults) {
  PerceptionOptions o = defaults;
  read(c, p, "min_depth", o.min_depth);
  read(c, p, "max_depth", o.max_depth);
  o.plane_method = plane_method_from_string(c.get<std::string>(p + ".plane_method", plane_method_name(o.plane_method)));
  read(c, p, "plane_stride", o.plane_stride);
  read(c, p, "ransac_distance", o.ransac_distance);
  read(c, p, "ransac_iterations", o.ransac_iterations);
  read(c, p, "min_table_fraction", o.min_table_fraction);
  read(c, p, "use_camera_pose", o.use_camera_pose);
  read(c, p, "table_max_tilt_deg", o.table_max_tilt_deg);
  read(c, p, "above_table_margin", o.above_table_margin);
  read(c, p, "max_object_height", o.max_object_height);
  read(c, p, "workspace_radius", o.workspace_radius);
  read(c, p, "voxel_leaf", o.voxel_leaf);
  read(c, p, "cluster_tolerance", o.cluster_tolerance);
  read(c, p, "min_cluster_size", o.min_cluster_size);
  read(c, p, "max_cluster_size", o.max_cluster_size);
  o.cluster_method =
      cluster_method_from_string(c.get<std::string>(p + ".cluster_method", cluster_method_name(o.cluster_method)));
  o.choice = cluster_choice_from_string(c.get<std::string>(p + ".choice", cluster_choice_name(o.choice)));
  read(c, p, "outlier_mean_k", o.outlier_mean_k);
  read(c, p, "outlier_stddev", o.outlier_stddev);
  read(c, p, "frame.resting_tolerance", o.frame.resting_tolerance);
  read(c, p, "frame.min_extent", o.frame.min_extent);
  read(c, p, "frame.footprint_cell", o.frame.footprint_cell);
  read(c, p, "frame.extent_trim", o.frame.extent_trim);
  o.validate();
  return o;
}

SensorNoiseOptions read_noise_options(Config& c, const std::string& p, const SensorNoiseOptions& defaults) {
  SensorNoiseOptions o = defaults;
  read(c, p, "enabled", o.enabled);
  read(c, p, "axial_sigma_base", o.axial_sigma_base);
  read(c, p, "axial_sigma_quadratic", o.axial_sigma_quadratic);
  read(c, p, "axial_reference_depth", o.axial_reference_depth);
  read(c, p, "lateral_sigma_px", o.lateral_sigma_px);
  read(c, p, "max_incidence_deg", o.max_incidence_deg);
  read(c, p, "edge_threshold", o.edge_threshold);
  read(c, p, "edge_dropout", o.edge_dropout);
  read(c, p, "random_dropout", o.random_dropout);
  read(c, p, "min_range", o.min_range);
  read(c, p, "max_range", o.max_range);
  read(c, p, "quantization", o.quantization);
  o.validate();
  return o;
}

SceneSamplerOptions read_scene_options(Config& c, const std::string& p, const SceneSamplerOptions& defaults) {
  SceneSamplerOptions o = defaults;
  read(c, p, "camera.width", o.intrinsics.width);
  read(c, p, "camera.height", o.intrinsics.height);
  read(c, p, "camera.fx", o.intrinsics.fx);
  read(c, p, "camera.fy", o.intrinsics.fy);
  read(c, p, "camera.cx", o.intrinsics.cx);
  read(c, p, "camera.cy", o.intrinsics.cy);
  read(c, p, "camera_distance_min", o.camera_distance_min);
  read(c, p, "camera_distance_max", o.camera_distance_max);
  read(c, p, "elevation_min_deg", o.elevation_min_deg);
  read(c, p, "elevation_max_deg", o.elevation_max_deg);
  read(c, p, "azimuth_min_deg", o.azimuth_min_deg);
  read(c, p, "azimuth_max_deg", o.azimuth_max_deg);
  read(c, p, "look_at_jitter", o.look_at_jitter);
  read(c, p, "object_yaw_min_deg", o.object_yaw_min_deg);
  read(c, p, "object_yaw_max_deg", o.object_yaw_max_deg);
  read(c, p, "table_x_min", o.table_x_min);
  read(c, p, "table_x_max", o.table_x_max);
  read(c, p, "table_y_min", o.table_y_min);
  read(c, p, "table_y_max", o.table_y_max);
  read(c, p, "random_orientation", o.random_orientation);
  o.intrinsics.validate();
  o.validate();
  return o;
}

RenderOptions read_render_options(Config& c, const std::string& p, const RenderOptions& defaults) {
  RenderOptions o = defaults;
  read(c, p, "table", o.table);
  read(c, p, "table_half_extent", o.table_half_extent);
  read(c, p, "max_depth", o.max_depth);
  std::string why;
  VG_CHECK(o.IsValid(&why), "config " << c.source() << ": " << p << ": " << why);
  return o;
}

PrimitiveOptions read_primitive_options(Config& c, const std::string& p, const PrimitiveOptions& defaults) {
  PrimitiveOptions o = defaults;
  read(c, p, "min_extent", o.min_extent);
  read(c, p, "max_extent", o.max_extent);
  read(c, p, "segments", o.segments);
  read(c, p, "rings", o.rings);
  if (c.has(p + ".kinds")) o.kinds = read_primitive_kinds(c, p + ".kinds");
  std::string why;
  VG_CHECK(o.IsValid(&why), "config " << c.source() << ": " << p << ": " << why);
  return o;
}

std::vector<PrimitiveKind> read_primitive_kinds(Config& c, const std::string& key) {
  const YAML::Node n = c.node(key);
  const std::string where = c.source() + ": " + key;
  std::vector<std::string> names;
  if (n.IsScalar()) names = {c.get<std::string>(key, "")};
  else if (n.IsSequence()) names = c.get<std::vector<std::string>>(key, {});
  else VG_FAIL(where << " must be a list of primitive kinds or all");
  return primitive_kinds_from_names(names, where);
}

}  // namespace voxgrasp::tools
