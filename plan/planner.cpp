// Multi-start MAP grasp planning.
#include "plan/planner.h"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/enum_names.h"
#include "core/error.h"
#include "core/random.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"

namespace voxgrasp {

bool PlannerOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  if (starts < 1) os << "planner: starts is " << starts << ", expected >= 1";
  else if (max_replacements < 0) os << "planner: max_replacements is " << max_replacements << ", expected >= 0";
  else if (start_draws < 1) os << "planner: start_draws is " << start_draws << ", expected >= 1";
  else if (!(start_lift >= 0.0 && start_lift <= 0.1))
    os << "planner: start_lift is " << start_lift << ", expected metres in [0, 0.1]";
  else if (!(collision_tolerance >= 0.0))
    os << "planner: collision_tolerance is " << collision_tolerance << ", expected >= 0";
  else if (threads < 0) os << "planner: threads is " << threads << ", expected >= 0";
  std::string sub;
  if (os.str().empty() && !scene.IsValid(&sub)) os << sub;
  if (os.str().empty() && !objective.IsValid(&sub)) os << sub;
  if (os.str().empty() && !bounds.IsValid(&sub)) os << sub;
  if (os.str().empty() && !lbfgsb.IsValid(&sub)) os << "planner: " << sub;
  if (why) *why = os.str();
  return os.str().empty();
}

void PlannerOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

const char* to_string(PlanStatus status) {
  switch (status) {
    case PlanStatus::kSuccess: return "success";
    case PlanStatus::kCollision: return "collision";
    case PlanStatus::kFailed: return "failed";
  }
  return "?";
}

std::string PlanSummary::str() const {
  std::ostringstream os;
  os << "plan " << to_string(status) << " (" << grasp_type_name(type) << "): p " << initial_probability << " -> "
     << success_probability << ", log prior " << prior_log_density << ", cost " << initial_cost << " -> " << cost
     << ", " << iterations << " iterations (" << total_iterations << " in all), " << evaluations << " evaluations, "
     << starts_run << " starts (" << replacements << " replacements), " << seconds * 1e3 << " ms";
  if (!message.empty()) os << "; " << message;
  return os.str();
}

// ---- perceived scene ----

namespace {

// The exposed faces of the filled cells (object frame), two triangles each, outward winding.
TriangleMesh voxel_surface(const VoxelGrid& grid, const VoxelMapping& map) {
  TriangleMesh mesh;
  mesh.name = "perceived voxels";
  const double s = map.voxel_size;
  const int n = VoxelGrid::kSize;
  auto filled = [&](int i, int j, int k) { return VoxelGrid::in_bounds(i, j, k) && grid.at(i, j, k) != 0; };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        if (!grid.at(i, j, k)) continue;
        const Eigen::Vector3d lo = map.origin + s * Eigen::Vector3d(i, j, k);
        for (int axis = 0; axis < 3; ++axis)
          for (int side = 0; side < 2; ++side) {
            Eigen::Vector3i nb(i, j, k);
            nb[axis] += side ? 1 : -1;
            if (filled(nb[0], nb[1], nb[2])) continue;
            const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
            Eigen::Vector3d base = lo;
            base[axis] += side ? s : 0.0;
            Eigen::Vector3d e1 = Eigen::Vector3d::Zero(), e2 = Eigen::Vector3d::Zero();
            e1[a1] = s;
            e2[a2] = s;
            const int v0 = mesh.num_vertices();
            mesh.vertices.push_back(base);
            mesh.vertices.push_back(base + e1);
            mesh.vertices.push_back(base + e1 + e2);
            mesh.vertices.push_back(base + e2);
            // e1 × e2 points along +axis: keep for the + side, flip for the − side.
            if (side) {
              mesh.triangles.emplace_back(v0, v0 + 1, v0 + 2);
              mesh.triangles.emplace_back(v0, v0 + 2, v0 + 3);
            } else {
              mesh.triangles.emplace_back(v0, v0 + 2, v0 + 1);
              mesh.triangles.emplace_back(v0, v0 + 3, v0 + 2);
            }
          }
      }
  return mesh;
}

TablePlane table_below(const Eigen::Vector3d& size) {
  TablePlane t;
  t.normal = Eigen::Vector3d::UnitZ();
  t.offset = 0.5 * size.z();
  return t;
}

constexpr EnumName<PerceivedGeometry> kPerceivedGeometryNames[] = {{PerceivedGeometry::kBox, "box"},
                                                                   {PerceivedGeometry::kVoxels, "voxels"}};

}  // namespace

const char* perceived_geometry_name(PerceivedGeometry g) { return enum_name(g, kPerceivedGeometryNames); }

PerceivedGeometry perceived_geometry_from_string(const std::string& s) {
  return enum_from_name(s, kPerceivedGeometryNames, "planner: unknown collision geometry");
}

bool PerceivedSceneOptions::IsValid(std::string* why) const {
  if (!(table_clearance >= 0.0)) {
    if (why) *why = "planner: table_clearance is " + std::to_string(table_clearance) + ", expected >= 0";
    return false;
  }
  if (!(box_margin >= 0.0)) {
    if (why) *why = "planner: box_margin is " + std::to_string(box_margin) + ", expected >= 0";
    return false;
  }
  return true;
}

PerceivedScene::PerceivedScene(const VoxelGrid& voxels, const Eigen::Vector3d& size, const TablePlane& table,
                               const PerceivedSceneOptions& options)
    : table_(table), keep_above_(table) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  keep_above_.offset -= options.table_clearance;  // height' = height − clearance
  VG_CHECK(std::abs(table.normal.norm() - 1.0) < 1e-6,
           "perceived scene: table normal has norm " << table.normal.norm() << ", expected 1");
  VG_CHECK(size.allFinite() && (size.array() > 0).all(),
           "perceived scene: object size " << size.transpose() << " must be positive");
  TriangleMesh mesh;
  if (options.geometry == PerceivedGeometry::kBox) {
    const double m = options.box_margin;
    Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
    up.translation().z() = 0.5 * m;  // bottom face stays at −size.z / 2
    mesh = transform_mesh(make_box(size + Eigen::Vector3d(2 * m, 2 * m, m), 1), up);
  } else {
    mesh = voxel_surface(voxels, VoxelMapping::from_size(size));
  }
  if (mesh.num_triangles() > 0) mesh_ = std::make_shared<const CollisionMesh>(mesh);
}

PerceivedScene::PerceivedScene(const VoxelGrid& voxels, const Eigen::Vector3d& size,
                               const PerceivedSceneOptions& options)
    : PerceivedScene(voxels, size, table_below(size), options) {}

HandCollision PerceivedScene::collision(const HandModel& hand, const Eigen::VectorXd& theta, GraspType type,
                                        double tolerance, HandWorkspace* ws) const {
  const GraspConfig g = grasp_from_vector(hand, theta, type);
  // As the simulator places the hand: joints clamped to the URDF limits (the preshape ranges of
  // the hand YAML may be wider).
  hand.forward_kinematics(g.object_from_palm, hand.clamp_to_limits(g.joints), ws);
  if (mesh_) return find_hand_collision(hand, *ws, *mesh_, keep_above_, tolerance);
  HandCollision c;
  for (size_t s = 0; s < hand.shapes().size(); ++s) {
    if (shape_table_height(hand.shapes()[s], ws->shape_poses[s], keep_above_) < -tolerance) {
      c.link = hand.shapes()[s].link;
      c.with_table = true;
      return c;
    }
  }
  return c;
}

// ---- planning ----

namespace {

// θ's entrywise scale for the optimiser (PlannerOptions::scale_variables): the classifier's θ
// standard deviations, or ones.
Eigen::VectorXd variable_scale(GraspSuccessNet<float>& net, const PlannerOptions& opt) {
  const int d = net.config().theta_dim;
  Eigen::VectorXd s = Eigen::VectorXd::Ones(d);
  if (!opt.scale_variables) return s;
  const Buffer<float>* std = net.find_buffer("config.input.std");
  if (!std || std->value.size() != d) return s;
  for (int i = 0; i < d; ++i) s[i] = std->value[i] > 0.0f ? static_cast<double>(std->value[i]) : 1.0;
  return s;
}

// A start whose only collision is with the table, lifted along the perceived table's normal 1 mm
// at a time, at most opt.start_lift, within `box` (PlannerOptions::start_lift): true once it is
// free, *theta then the lifted start; false (theta unchanged) when the lift meets the object or
// ends still on the table.
bool lift_off_table(const HandModel& hand, const PerceivedScene& scene, const PlannerOptions& opt,
                    const GraspBounds& box, HandWorkspace* ws, Eigen::VectorXd* theta) {
  constexpr double kStep = 0.001;  // m
  const Eigen::Vector3d up = scene.table().normal.normalized();
  for (int k = 1; k * kStep <= opt.start_lift + 1e-12; ++k) {
    Eigen::VectorXd lifted = *theta;
    lifted.head<3>() += (k * kStep) * up;
    lifted = box.clamp(lifted);
    const HandCollision c = scene.collision(hand, lifted, opt.type, opt.collision_tolerance, ws);
    if (!c) {
      *theta = lifted;
      return true;
    }
    if (!c.with_table) return false;  // lifted into the object
  }
  return false;
}

PlanStart run_start(int index, const HandModel& hand, PlanningObjective<float>& obj, const GraspPrior<float>& prior,
                    const GraspBounds& bounds, const PerceivedScene* scene, const PlannerOptions& opt,
                    const Eigen::VectorXd& scale, HandWorkspace* ws) {
  PlanStart r;
  r.index = index;
  Rng rng = Rng::stream(opt.seed, static_cast<std::uint64_t>(index));
  const bool barrier = opt.check_collisions && opt.collision_barrier && scene != nullptr;
  auto collision = [&](const Eigen::VectorXd& t) {
    return scene->collision(hand, t, opt.type, opt.collision_tolerance, ws);
  };
  GraspBounds box = bounds;
  const int draws = barrier ? opt.start_draws : 1;
  bool start_collides = false;
  for (int d = 0; d < draws; ++d) {
    const Eigen::VectorXd theta0 = prior.sample(rng);
    box = bounds;
    if (prior.kind() == PriorKind::kUniform) {
      GraspBounds support;
      prior.support(theta0, &support.lower, &support.upper);
      box = intersect(bounds, support);
    }
    r.theta0 = box.clamp(theta0);
    if (!barrier) break;
    const HandCollision c = collision(r.theta0);
    start_collides = static_cast<bool>(c);
    if (start_collides && c.with_table && opt.start_lift > 0.0)
      start_collides = !lift_off_table(hand, *scene, opt, box, ws, &r.theta0);
    if (!start_collides) break;
  }
  // L-BFGS-B's variables: x = θ / scale (entrywise).
  Eigen::VectorXd x = r.theta0.cwiseQuotient(scale);
  const long evals_before = obj.evaluations();
  r.initial_probability = obj.success_probability(r.theta0);
  r.initial_prior_log_density = prior.log_density(r.theta0);
  // No collision-free start in start_draws draws: optimise from the last draw without the
  // barrier (its cost would be +inf from the start), as the paper's protocol does; the result is
  // checked below and replaced when it still collides.
  const bool use_barrier = barrier && !start_collides;
  const LbfgsbSummary s = lbfgsb_minimize(
      [&](const Eigen::VectorXd& xs, Eigen::VectorXd* g) {
        const Eigen::VectorXd t = xs.cwiseProduct(scale);
        if (use_barrier && collision(t)) {
          if (g) g->setZero(t.size());
          return std::numeric_limits<double>::infinity();
        }
        const double c = obj.evaluate(t, g);
        if (g) *g = g->cwiseProduct(scale);  // d cost / dx = scale · d cost / dθ
        return c;
      },
      box.lower.cwiseQuotient(scale), box.upper.cwiseQuotient(scale), &x, opt.lbfgsb);
  x = x.cwiseProduct(scale);
  r.theta = x;
  r.status = s.status;
  r.iterations = s.iterations;
  r.evaluations = static_cast<int>(obj.evaluations() - evals_before);
  r.initial_cost = s.initial_cost;
  r.cost = s.final_cost;
  r.probability = obj.success_probability(x);
  r.prior_log_density = prior.log_density(x);
  r.inside_bounds = bounds.contains(x, 1e-12);
  if (opt.check_collisions && scene) r.collision = collision(x);
  return r;
}

}  // namespace

PlanSummary plan_grasp(const HandModel& hand, GraspSuccessNet<float>& net, GraspPrior<float>& prior,
                       const Tensor<float>& features, const Eigen::Vector3d& size, const PerceivedScene* scene,
                       const PlannerOptions& options, const std::vector<GraspSuccessNet<float>*>& others) {
  options.validate();
  VG_CHECK(!options.check_collisions || scene, "planner: collision checks are on but no perceived scene was given");
  VG_CHECK(net.config().theta_dim == hand.grasp_dims(), "planner: classifier takes "
                                                            << net.config().theta_dim << "-D grasps, hand '"
                                                            << hand.name() << "' has " << hand.grasp_dims());
  const auto t_start = std::chrono::steady_clock::now();
  PlanSummary sum;
  sum.type = options.type;
  sum.bounds = planning_bounds(hand, size, options.bounds);

  Tensor<float> sz(Shape{1, 3});
  for (int i = 0; i < 3; ++i) sz[i] = static_cast<float>(size[i]);
  prior.set_object(features, sz, options.type);
  // One objective per concurrent start, made serially (construction touches the shared net).
  std::vector<std::unique_ptr<PlanningObjective<float>>> objectives;
  for (int i = 0; i < options.starts; ++i) {
    objectives.push_back(std::make_unique<PlanningObjective<float>>(net, others, prior, options.objective));
    objectives.back()->set_object(features, sz, options.type);
  }

  const Eigen::VectorXd scale = variable_scale(net, options);
  std::vector<int> pending;
  for (int i = 0; i < options.starts; ++i) pending.push_back(i);
  int next_index = options.starts;
  const int threads = options.threads > 0 ? options.threads : omp_get_max_threads();
  while (!pending.empty()) {
    std::vector<PlanStart> round(pending.size());
    std::vector<std::string> errors(pending.size());
#pragma omp parallel num_threads(threads)
    {
      HandWorkspace ws;
#pragma omp for schedule(dynamic, 1)
      for (int j = 0; j < static_cast<int>(pending.size()); ++j) {
        try {
          round[static_cast<size_t>(j)] =
              run_start(pending[static_cast<size_t>(j)], hand, *objectives[static_cast<size_t>(j)], prior, sum.bounds,
                        scene, options, scale, &ws);
        } catch (const std::exception& e) {
          errors[static_cast<size_t>(j)] = e.what();
        }
      }
    }
    for (const std::string& e : errors) VG_CHECK(e.empty(), e);
    int colliding = 0;
    for (PlanStart& r : round) {
      if (r.collision) ++colliding;
      sum.starts.push_back(std::move(r));
    }
    pending.clear();
    const int more = std::min(colliding, options.max_replacements - sum.replacements);
    for (int i = 0; i < more; ++i) pending.push_back(next_index++);
    sum.replacements += more;
  }

  // The best posterior: lowest cost among collision-free results, else among all.
  int best = -1;
  bool best_free = false;
  for (size_t i = 0; i < sum.starts.size(); ++i) {
    const PlanStart& r = sum.starts[i];
    sum.total_iterations += r.iterations;
    sum.evaluations += r.evaluations;
    if (!std::isfinite(r.cost)) continue;
    const bool is_free = !r.collision;
    if (best < 0 || (is_free && !best_free) ||
        (is_free == best_free && r.cost < sum.starts[static_cast<size_t>(best)].cost)) {
      best = static_cast<int>(i);
      best_free = is_free;
    }
  }
  sum.starts_run = static_cast<int>(sum.starts.size());
  if (best < 0) {
    sum.status = PlanStatus::kFailed;
    sum.message = "no start gave a finite cost";
  } else {
    const PlanStart& r = sum.starts[static_cast<size_t>(best)];
    sum.chosen = best;
    sum.status = best_free ? PlanStatus::kSuccess : PlanStatus::kCollision;
    sum.theta = r.theta;
    sum.initial_theta = r.theta0;
    sum.initial_probability = r.initial_probability;
    sum.success_probability = r.probability;
    sum.prior_log_density = r.prior_log_density;
    sum.initial_cost = r.initial_cost;
    sum.cost = r.cost;
    sum.iterations = r.iterations;
    sum.message = std::string("start ") + std::to_string(r.index) + ", L-BFGS-B " + to_string(r.status);
    if (!best_free) {
      sum.message += ", every start's preshape collides (link " + std::to_string(r.collision.link) +
                     (r.collision.with_table ? " with the table)" : " with the object)");
    }
  }
  sum.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return sum;
}

}  // namespace voxgrasp
