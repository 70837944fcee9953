// SimulatorOptions from YAML.
#include "tools/sim_config.h"

#include "core/error.h"

namespace voxgrasp::tools {

SimulatorOptions read_simulator_options(Config& config, const std::string& prefix, const SimulatorOptions& d) {
  auto key = [&](const char* k) { return prefix.empty() ? std::string(k) : prefix + "." + k; };
  SimulatorOptions o = d;
  o.friction = config.get<double>(key("friction"), d.friction);
  o.cone_edges = config.get<int>(key("cone_edges"), d.cone_edges);
  o.mass = config.get<double>(key("mass"), d.mass);
  o.density = config.get<double>(key("density"), d.density);
  o.gravity = config.get<double>(key("gravity"), d.gravity);
  o.force_limit = config.get<double>(key("force_limit"), d.force_limit);
  o.lateral_disturbance = config.get<double>(key("disturbance.lateral"), d.lateral_disturbance);
  o.torsional_disturbance = config.get<double>(key("disturbance.torsional"), d.torsional_disturbance);
  o.residual_tolerance = config.get<double>(key("residual_tolerance"), d.residual_tolerance);
  o.contact_distance = config.get<double>(key("contact_distance"), d.contact_distance);
  o.penetration_tolerance = config.get<double>(key("penetration_tolerance"), d.penetration_tolerance);
  o.closing_step = config.get<double>(key("closing_step"), d.closing_step);
  o.max_closing_steps = config.get<int>(key("max_closing_steps"), d.max_closing_steps);
  o.bisection_steps = config.get<int>(key("bisection_steps"), d.bisection_steps);
  const std::string solver =
      config.get<std::string>(key("lift_solver"), d.lift_solver == LiftSolver::kCeres ? "ceres" : "active_set");
  VG_CHECK(solver == "active_set" || solver == "ceres", config.source() << ": key '" << key("lift_solver")
                                                                        << "' must be active_set or ceres (got '"
                                                                        << solver << "')");
  o.lift_solver = solver == "ceres" ? LiftSolver::kCeres : LiftSolver::kActiveSet;
  o.solver_iterations = config.get<int>(key("solver_iterations"), d.solver_iterations);
  o.quality_directions = config.get<int>(key("quality_directions"), d.quality_directions);
  std::string why;
  VG_CHECK(o.IsValid(&why), config.source() << ": " << why);
  return o;
}

}  // namespace voxgrasp::tools
