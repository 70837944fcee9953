// Config → PlannerOptions; see plan_config.h.
#include "tools/plan_config.h"

#include <sstream>
#include <type_traits>

#include "core/error.h"

namespace voxgrasp::tools {

PlannerOptions read_planner_options(Config& c, const std::string& p, const PlannerOptions& defaults) {
  PlannerOptions o = defaults;
  auto key = [&](const char* name) { return p + "." + name; };
  o.objective.prior_weight = c.get<double>(key("prior_weight"), o.objective.prior_weight);
  o.starts = c.get<int>(key("starts"), o.starts);
  o.max_replacements = c.get<int>(key("max_replacements"), o.max_replacements);
  o.bounds.position_margin = c.get<double>(key("position_margin"), o.bounds.position_margin);
  o.bounds.palm_above_table = c.get<bool>(key("palm_above_table"), o.bounds.palm_above_table);
  o.collision_tolerance = c.get<double>(key("collision_tolerance"), o.collision_tolerance);
  o.collision_barrier = c.get<bool>(key("collision_barrier"), o.collision_barrier);
  o.start_draws = c.get<int>(key("start_draws"), o.start_draws);
  o.start_lift = c.get<double>(key("start_lift"), o.start_lift);
  o.scale_variables = c.get<bool>(key("scale_variables"), o.scale_variables);
  o.scene.geometry = perceived_geometry_from_string(
      c.get<std::string>(key("collision_geometry"), perceived_geometry_name(o.scene.geometry)));
  o.scene.table_clearance = c.get<double>(key("table_clearance"), o.scene.table_clearance);
  o.scene.box_margin = c.get<double>(key("box_margin"), o.scene.box_margin);
  o.lbfgsb.max_iterations = c.get<int>(key("max_iterations"), o.lbfgsb.max_iterations);
  o.lbfgsb.solver = lbfgsb_solver_from_string(c.get<std::string>(key("optimizer"), to_string(o.lbfgsb.solver)));
  return o;
}

std::string planner_options_yaml(const PlannerOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "prior_weight: " << o.objective.prior_weight << "\nposition_margin: " << o.bounds.position_margin
     << "\npalm_above_table: " << (o.bounds.palm_above_table ? "true" : "false")
     << "\ncollision_tolerance: " << o.collision_tolerance
     << "\ncollision_barrier: " << (o.collision_barrier ? "true" : "false") << "\nstart_draws: " << o.start_draws
     << "\nstart_lift: " << o.start_lift << "\nscale_variables: " << (o.scale_variables ? "true" : "false")
     << "\ncollision_geometry: " << perceived_geometry_name(o.scene.geometry)
     << "\ntable_clearance: " << o.scene.table_clearance << "\nbox_margin: " << o.scene.box_margin
     << "\nmax_iterations: " << o.lbfgsb.max_iterations << "\noptimizer: " << to_string(o.lbfgsb.solver) << "\n";
  return os.str();
}

SceneOptions read_scene_perception_options(Config& c, const PerceptionOptions& perception, const std::string& p) {
  SceneOptions o;
  o.perception = perception;
  const auto get = [&](const std::string& name, auto& value) {
    value = c.get<std::remove_reference_t<decltype(value)>>(p + "." + name, value);
  };
  get("link_distance", o.link_distance);
  get("link_radius", o.link_radius);
  get("min_object_pixels", o.min_object_pixels);
  get("filters.flying_pixel_ratio", o.filters.flying_pixel_ratio);
  get("filters.speckle_max_pixels", o.filters.speckle_max_pixels);
  get("filters.speckle_step_ratio", o.filters.speckle_step_ratio);
  get("plane.stride", o.plane.stride);
  get("plane.max_planes", o.plane.max_planes);
  get("plane.min_fraction", o.plane.min_fraction);
  get("plane.iterations", o.plane.iterations);
  get("plane.inlier_distance", o.plane.inlier_distance);
  get("plane.quantisation", o.plane.quantisation);
  get("plane.min_upness", o.plane.min_upness);
  get("plane.max_tilt_deg", o.plane.max_tilt_deg);
  get("plane.max_distance", o.plane.max_distance);
  get("plane.parallel_deg", o.plane.parallel_deg);
  get("graspable.max_extent", o.graspable.max_extent);
  get("graspable.max_width", o.graspable.max_width);
  get("graspable.min_extent", o.graspable.min_extent);
  get("graspable.max_distance", o.graspable.max_distance);
  get("graspable.border_margin", o.graspable.border_margin);
  get("graspable.max_gap", o.graspable.max_gap);
  std::string why;
  VG_CHECK(o.IsValid(&why), c.source() << ": " << p << ": " << why);
  return o;
}

}  // namespace voxgrasp::tools
