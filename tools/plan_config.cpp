// Config → PlannerOptions; see plan_config.h.
#include "tools/plan_config.h"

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
  o.scene.geometry = perceived_geometry_from_string(
      c.get<std::string>(key("collision_geometry"), perceived_geometry_name(o.scene.geometry)));
  o.scene.table_clearance = c.get<double>(key("table_clearance"), o.scene.table_clearance);
  o.scene.box_margin = c.get<double>(key("box_margin"), o.scene.box_margin);
  o.lbfgsb.max_iterations = c.get<int>(key("max_iterations"), o.lbfgsb.max_iterations);
  o.lbfgsb.solver = lbfgsb_solver_from_string(c.get<std::string>(key("optimizer"), to_string(o.lbfgsb.solver)));
  return o;
}

}  // namespace voxgrasp::tools
