// SimulatorOptions and PhysicsOptions from YAML.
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
  o.push_distance = config.get<double>(key("push_distance"), d.push_distance);
  o.squeeze_slip = config.get<bool>(key("squeeze_slip"), d.squeeze_slip);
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

PhysicsOptions read_physics_options(Config& config, const std::string& prefix, const PhysicsOptions& d) {
  auto key = [&](const char* k) { return prefix.empty() ? std::string(k) : prefix + "." + k; };
  PhysicsOptions o = d;
  o.timestep = config.get<double>(key("world.timestep"), d.timestep);
  o.gravity = config.get<double>(key("world.gravity"), d.gravity);
  o.friction = config.get<double>(key("contact.friction"), d.friction);
  o.table_friction = config.get<double>(key("contact.table_friction"), d.table_friction);
  o.torsional_friction = config.get<double>(key("contact.torsional_friction"), d.torsional_friction);
  o.contact_time_constant = config.get<double>(key("contact.time_constant"), d.contact_time_constant);
  o.impratio = config.get<double>(key("contact.impratio"), d.impratio);
  o.cone = config.get<std::string>(key("contact.cone"), d.cone);
  o.solver = config.get<std::string>(key("contact.solver"), d.solver);
  o.solver_iterations = config.get<int>(key("contact.solver_iterations"), d.solver_iterations);
  o.mass = config.get<double>(key("object.mass"), d.mass);
  o.density = config.get<double>(key("object.density"), d.density);
  o.joint_stiffness = config.get<double>(key("hand.joint_stiffness"), d.joint_stiffness);
  o.joint_damping = config.get<double>(key("hand.joint_damping"), d.joint_damping);
  o.joint_armature = config.get<double>(key("hand.joint_armature"), d.joint_armature);
  o.torque_limit = config.get<double>(key("hand.torque_limit"), d.torque_limit);
  o.link_density = config.get<double>(key("hand.link_density"), d.link_density);
  o.palm_mass = config.get<double>(key("hand.palm_mass"), d.palm_mass);
  o.weld_time_constant = config.get<double>(key("hand.weld_time_constant"), d.weld_time_constant);
  o.settle_time = config.get<double>(key("protocol.settle_time"), d.settle_time);
  o.penetration_limit = config.get<double>(key("protocol.penetration_limit"), d.penetration_limit);
  o.closing_speed = config.get<double>(key("protocol.closing_speed"), d.closing_speed);
  o.squeeze = config.get<double>(key("protocol.squeeze"), d.squeeze);
  o.max_closing_time = config.get<double>(key("protocol.max_closing_time"), d.max_closing_time);
  o.stall_velocity = config.get<double>(key("protocol.stall_velocity"), d.stall_velocity);
  o.stall_time = config.get<double>(key("protocol.stall_time"), d.stall_time);
  o.push_distance = config.get<double>(key("protocol.push_distance"), d.push_distance);
  o.lift_height = config.get<double>(key("protocol.lift_height"), d.lift_height);
  o.lift_time = config.get<double>(key("protocol.lift_time"), d.lift_time);
  o.shake_amplitude = config.get<double>(key("protocol.shake_amplitude"), d.shake_amplitude);
  o.shake_period = config.get<double>(key("protocol.shake_period"), d.shake_period);
  o.hold_time = config.get<double>(key("protocol.hold_time"), d.hold_time);
  o.success_distance = config.get<double>(key("protocol.success_distance"), d.success_distance);
  o.success_angle = config.get<double>(key("protocol.success_angle"), d.success_angle);
  std::string why;
  VG_CHECK(o.IsValid(&why), config.source() << ": " << why);
  return o;
}

DecompositionOptions read_decomposition_options(Config& config, const std::string& prefix) {
  auto key = [&](const char* k) { return prefix + "." + k; };
  DecompositionOptions o;
  o.convex_ratio = config.get<double>(key("convex_ratio"), o.convex_ratio);
  o.max_parts = config.get<int>(key("max_parts"), o.max_parts);
  o.concavity = config.get<double>(key("concavity"), o.concavity);
  o.max_vertices_per_part = config.get<int>(key("max_vertices_per_part"), o.max_vertices_per_part);
  o.max_triangles = config.get<int>(key("max_triangles"), o.max_triangles);
  std::string why;
  VG_CHECK(o.IsValid(&why), config.source() << ": " << prefix << ": " << why);
  return o;
}

}  // namespace voxgrasp::tools
