// Grasp simulator: placement check, closing with contact stops, contacts, and the quasi-static
// lift test as bounded non-negative least squares in Ceres (Ceres stays inside this file).
#include "data/sim/grasp_simulator.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool SimulatorOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "simulator options: " + m;
    return false;
  };
  if (!(friction >= 0.0)) return fail("friction " + std::to_string(friction) + " < 0");
  if (cone_edges < 3) return fail("cone_edges " + std::to_string(cone_edges) + " < 3");
  if (mass <= 0.0 && !(density > 0.0))
    return fail("mass " + std::to_string(mass) + " <= 0 needs density > 0 (got " + std::to_string(density) + ")");
  if (!(gravity > 0.0)) return fail("gravity must be > 0");
  if (!(force_limit > 0.0)) return fail("force_limit " + std::to_string(force_limit) + " must be > 0");
  if (!(lateral_disturbance >= 0.0) || !(torsional_disturbance >= 0.0)) return fail("disturbances must be >= 0");
  if (!(residual_tolerance > 0.0)) return fail("residual_tolerance must be > 0");
  if (!(contact_distance > 0.0)) return fail("contact_distance must be > 0");
  if (!(penetration_tolerance >= 0.0)) return fail("penetration_tolerance must be >= 0");
  if (!(closing_step > 0.0 && closing_step < 0.5))
    return fail("closing_step " + std::to_string(closing_step) + " must be in (0, 0.5) rad");
  if (max_closing_steps < 1 || bisection_steps < 0 || solver_iterations < 1 || quality_directions < 12)
    return fail("step, bisection, solver and direction counts must be positive (directions >= 12)");
  return true;
}

void SimulatorOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

const char* grasp_outcome_name(GraspOutcome outcome) {
  switch (outcome) {
    case GraspOutcome::kHeld: return "held";
    case GraspOutcome::kCollision: return "collision";
    case GraspOutcome::kNoContact: return "no_contact";
    case GraspOutcome::kSlipped: return "slipped";
    case GraspOutcome::kPushed: return "pushed";
  }
  return "?";
}

std::string SimulationResult::str() const {
  std::ostringstream os;
  os << grasp_outcome_name(outcome) << ": " << contacts.size() << " contacts, epsilon " << epsilon
     << ", worst residual " << worst_residual << " (case " << worst_case << "), mass " << mass << " kg";
  if (!detail.empty()) os << " — " << detail;
  return os.str();
}

SimObject make_sim_object(const TriangleMesh& mesh) {
  SimObject o;
  o.collider = std::make_shared<const CollisionMesh>(mesh);
  o.volume = std::abs(mesh_volume(mesh));
  o.center_of_mass = mesh_center_of_mass(mesh);
  double r = 0.0;
  for (const auto& v : mesh.vertices) r = std::max(r, (v - o.center_of_mass).norm());
  o.radius = std::max(r, 1e-3);
  o.name = mesh.name;
  return o;
}

GraspSimulator::GraspSimulator(std::shared_ptr<const HandModel> hand, const SimulatorOptions& options)
    : hand_(std::move(hand)), options_(options) {
  VG_CHECK(hand_ != nullptr, "GraspSimulator: no hand model");
  options_.validate();
}

namespace {

// Residual of the wrench balance r = A α + b (A [6, N] already scaled, b [6]); the bounds
// 0 <= α <= force_limit are Ceres parameter bounds.
class WrenchBalance : public ceres::CostFunction {
 public:
  WrenchBalance(const Eigen::Matrix<double, 6, Eigen::Dynamic>* A, const Eigen::Matrix<double, 6, 1>* b)
      : A_(A), b_(b), n_(static_cast<int>(A->cols())) {
    set_num_residuals(6);
    mutable_parameter_block_sizes()->push_back(n_);
  }
  bool Evaluate(double const* const* params, double* residuals, double** jacobians) const override {
    Eigen::Map<const Eigen::VectorXd> a(params[0], n_);
    Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
    r = (*A_) * a + (*b_);
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], 6, n_);
      J = *A_;
    }
    return true;
  }

 private:
  const Eigen::Matrix<double, 6, Eigen::Dynamic>* A_;
  const Eigen::Matrix<double, 6, 1>* b_;
  int n_;
};

struct LinkState {
  double object_distance = 1e9;  // min over shapes (within contact distance), else large
  double table_height = 1e9;     // min over shapes
};

class Closer {
 public:
  Closer(const HandModel& hand, const CollisionMesh& mesh, const TablePlane& table,
         const Eigen::Isometry3d& mesh_from_palm, const SimulatorOptions& o)
      : hand_(hand), mesh_(mesh), table_(table), mesh_from_palm_(mesh_from_palm), o_(o) {}

  // Link states at q for `links` (forward kinematics of the whole hand).
  void evaluate(const Eigen::VectorXd& q, const std::vector<int>& links, std::vector<LinkState>* out) {
    hand_.forward_kinematics(mesh_from_palm_, q, &ws_);
    out->assign(links.size(), LinkState());
    const Eigen::AlignedBox3d& bounds = mesh_.bounds();
    for (size_t i = 0; i < links.size(); ++i) {
      LinkState& st = (*out)[i];
      for (int s : hand_.links()[links[i]].shapes) {
        const HandShape& shape = hand_.shapes()[s];
        const Eigen::Isometry3d& pose = ws_.shape_poses[s];
        st.table_height = std::min(st.table_height, shape_table_height(shape, pose, table_));
        double reach = shape.bounding_radius + o_.contact_distance;
        if (bounds.exteriorDistance(pose.translation()) > reach) continue;
        SurfacePoint sp = shape_distance(mesh_, shape, pose, o_.contact_distance);
        if (sp.found) st.object_distance = std::min(st.object_distance, sp.distance);
      }
    }
  }

  // Which of `links` are blocked at state `now`, given table heights `before` the step.
  static std::vector<int> blocked(const std::vector<int>& links, const std::vector<LinkState>& now,
                                  const std::vector<LinkState>& before, double contact) {
    std::vector<int> b;
    for (size_t i = 0; i < links.size(); ++i) {
      bool object = now[i].object_distance < contact;
      bool table = now[i].table_height < std::min(0.0, before[i].table_height) - 1e-6;
      if (object || table) b.push_back(links[i]);
    }
    return b;
  }

  // Closes the fingers together from q (modified in place), one step of every active finger at a
  // time (fingers do not touch each other, so without pushing the order does not matter). With
  // push_distance > 0, a touching link the other contacts do not oppose shoves the object
  // (push()). Returns the steps taken by all fingers together; *push gets the object's travel.
  int close(Eigen::VectorXd* q, double* push) {
    int steps = 0;
    *push = 0.0;
    const Eigen::VectorXd upper = hand_.upper_limits();
    const int nf = static_cast<int>(hand_.fingers().size());
    std::vector<std::vector<bool>> active(nf);
    for (int fi = 0; fi < nf; ++fi) {
      const Finger& f = hand_.fingers()[fi];
      active[fi].resize(f.closing.size());
      for (size_t i = 0; i < f.closing.size(); ++i) active[fi][i] = (*q)[f.closing[i]] < upper[f.closing[i]] - 1e-12;
    }
    std::vector<int> finger_steps(nf, 0);
    for (bool any = true; any;) {
      any = false;
      for (int fi = 0; fi < nf; ++fi) {
        std::vector<bool>& act = active[fi];
        if (finger_steps[fi] >= o_.max_closing_steps || std::none_of(act.begin(), act.end(), [](bool a) { return a; }))
          continue;
        any = true;
        ++finger_steps[fi];
        ++steps;
        step_finger(hand_.fingers()[fi], upper, q, &act, push);
        if (o_.push_distance > 0.0 && *push > o_.push_distance) return steps;
      }
    }
    return steps;
  }

  // One closing step of finger f (its active closing joints `act`).
  void step_finger(const Finger& f, const Eigen::VectorXd& upper, Eigen::VectorXd* q, std::vector<bool>* act,
                   double* push) {
    std::vector<bool>& active = *act;
    const int nc = static_cast<int>(f.closing.size());
    // Links moved by an active joint.
    std::vector<int> moving;
    for (int l : f.links) {
      const auto& anc = hand_.links()[l].ancestors;
      for (int i = 0; i < nc; ++i)
        if (active[i] && std::find(anc.begin(), anc.end(), f.closing[i]) != anc.end()) {
          moving.push_back(l);
          break;
        }
    }
    std::vector<LinkState> before, now;
    evaluate(*q, moving, &before);
    Eigen::VectorXd q0 = *q, delta = Eigen::VectorXd::Zero(q->size());
    for (int i = 0; i < nc; ++i) {
      if (!active[i]) continue;
      int j = f.closing[i];
      delta[j] = std::min(q0[j] + f.speeds[i] * o_.closing_step, upper[j]) - q0[j];
    }
    evaluate(q0 + delta, moving, &now);
    std::vector<int> hit = blocked(moving, now, before, o_.contact_distance);
    if (!hit.empty()) {
      double lo = 0.0, hi = 1.0;
      for (int b = 0; b < o_.bisection_steps; ++b) {
        double mid = 0.5 * (lo + hi);
        evaluate(q0 + mid * delta, moving, &now);
        std::vector<int> h = blocked(moving, now, before, o_.contact_distance);
        if (h.empty()) {
          lo = mid;
        } else {
          hi = mid;
          hit = h;
        }
      }
      *q = q0 + hi * delta;
      // A lone object hit with an unopposed push along the table shoves the object instead of
      // stopping the finger: the rest of the step goes on and the object moves out of its way.
      if (o_.push_distance > 0.0 && hit.size() == 1 && shoves(*q, q0 + delta, hit[0], push)) {
        *q = q0 + delta;
        hit.clear();
      }
    } else {
      *q = q0 + delta;
    }
    for (int l : hit) {
      const auto& anc = hand_.links()[l].ancestors;
      for (int i = 0; i < nc; ++i)
        if (std::find(anc.begin(), anc.end(), f.closing[i]) != anc.end()) active[i] = false;
    }
    for (int i = 0; i < nc; ++i)
      if ((*q)[f.closing[i]] >= upper[f.closing[i]] - 1e-12) active[i] = false;
  }

  // Link `link` touches the object at q_touch and would go on to q_next. If that touch pushes the
  // object along the table (its push into the object has a horizontal part of at least half its
  // length) and no other current contact pushes back (horizontal pushes within 60° of opposite),
  // the object moves along the push by the contact point's travel to q_next: the hand's pose in
  // the mesh frame shifts the other way. Adds the travel to *push; true when it moved.
  bool shoves(const Eigen::VectorXd& q_touch, const Eigen::VectorXd& q_next, int link, double* push) {
    const Eigen::Vector3d up = table_.normal;  // world +z, mesh frame
    auto along_table = [&](const Eigen::Vector3d& normal, Eigen::Vector3d* dir) {
      Eigen::Vector3d p = -normal;  // the hand pushes into the object
      p -= p.dot(up) * up;
      if (p.norm() < 0.5) return false;
      *dir = p.normalized();
      return true;
    };
    const std::vector<GraspContact> touching = contacts(q_touch);
    Eigen::Vector3d dir = Eigen::Vector3d::Zero(), point = Eigen::Vector3d::Zero();
    double closest = 1e9;
    for (const GraspContact& c : touching)
      if (c.link == link && c.distance < closest) {
        closest = c.distance;
        point = c.position;
        if (!along_table(c.normal, &dir)) return false;  // into the table or up: nothing moves
      }
    if (closest >= 1e9) return false;  // the hit was the table
    for (const GraspContact& c : touching) {
      Eigen::Vector3d other;
      if (c.link != link && along_table(c.normal, &other) && other.dot(dir) < -0.5) return false;  // opposed
    }
    // The contact point's travel along the push from q_touch to q_next (mesh frame).
    const Eigen::Isometry3d a = hand_.link_poses(mesh_from_palm_, q_touch)[link];
    const Eigen::Isometry3d b = hand_.link_poses(mesh_from_palm_, q_next)[link];
    const double travel = std::max(0.0, (b * (a.inverse() * point) - point).dot(dir));
    mesh_from_palm_.translation() -= travel * dir;  // the object moves by +travel·dir
    *push += travel;
    return true;
  }

  // Contacts of every shape within the contact distance at q.
  std::vector<GraspContact> contacts(const Eigen::VectorXd& q) {
    hand_.forward_kinematics(mesh_from_palm_, q, &ws_);
    std::vector<GraspContact> out;
    const Eigen::AlignedBox3d& bounds = mesh_.bounds();
    for (size_t s = 0; s < hand_.shapes().size(); ++s) {
      const HandShape& shape = hand_.shapes()[s];
      const Eigen::Isometry3d& pose = ws_.shape_poses[s];
      if (bounds.exteriorDistance(pose.translation()) > shape.bounding_radius + o_.contact_distance) continue;
      SurfacePoint sp = shape_distance(mesh_, shape, pose, o_.contact_distance);
      if (!sp.found) continue;
      GraspContact c;
      c.position = sp.point;
      Eigen::Vector3d d = sp.on_shape - sp.point;
      c.normal = d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : sp.normal;
      c.link = shape.link;
      c.distance = sp.distance;
      out.push_back(c);
    }
    return out;
  }

  // `contacts` at q less those that slide up and off under the squeeze (slides_up_under_squeeze):
  // a finger link's contact point moves along d when the finger's closing joints go on closing one
  // step. Palm contacts stay.
  std::vector<GraspContact> without_upward_slides(const Eigen::VectorXd& q, const std::vector<GraspContact>& contacts) {
    const Eigen::VectorXd upper = hand_.upper_limits();
    const std::vector<Finger>& fingers = hand_.fingers();
    const std::vector<Eigen::Isometry3d> at = hand_.link_poses(mesh_from_palm_, q);
    std::vector<std::vector<Eigen::Isometry3d>> squeezed(fingers.size());  // link poses one step on, per finger
    std::vector<GraspContact> kept;
    for (const GraspContact& c : contacts) {
      const auto finger = std::find_if(fingers.begin(), fingers.end(), [&](const Finger& f) {
        return std::find(f.links.begin(), f.links.end(), c.link) != f.links.end();
      });
      if (finger != fingers.end()) {
        std::vector<Eigen::Isometry3d>& moved = squeezed[static_cast<size_t>(finger - fingers.begin())];
        if (moved.empty()) {
          Eigen::VectorXd next = q;
          for (size_t i = 0; i < finger->closing.size(); ++i) {
            const int j = finger->closing[i];
            next[j] = std::min(q[j] + finger->speeds[i] * o_.closing_step, upper[j]);
          }
          moved = hand_.link_poses(mesh_from_palm_, next);
        }
        const Eigen::Vector3d d = moved[c.link] * (at[c.link].inverse() * c.position) - c.position;
        if (slides_up_under_squeeze(c.normal, d, table_.normal, o_.friction)) continue;
      }
      kept.push_back(c);
    }
    return kept;
  }

  const HandWorkspace& workspace() const { return ws_; }
  HandWorkspace& workspace() { return ws_; }

 private:
  const HandModel& hand_;
  const CollisionMesh& mesh_;
  TablePlane table_;
  Eigen::Isometry3d mesh_from_palm_;
  const SimulatorOptions& o_;
  HandWorkspace ws_;
};

}  // namespace

bool slides_up_under_squeeze(const Eigen::Vector3d& normal, const Eigen::Vector3d& motion, const Eigen::Vector3d& up,
                             double friction) {
  if (motion.norm() < 1e-9 || normal.dot(up) <= kSqueezeSlipMinNormalUp) return false;
  const Eigen::Vector3d d = motion.normalized();
  const bool outside_cone = d.dot(-normal) < 1.0 / std::sqrt(1.0 + friction * friction);
  const Eigen::Vector3d slide = d - d.dot(normal) * normal;  // the part along the surface
  return outside_cone && slide.dot(up) > 0.0;
}

namespace {

// The table, world z = 0, in the mesh frame: unit normal (world +z) and offset (metres).
TablePlane table_in_mesh_frame(const Eigen::Isometry3d& mesh_from_world) {
  const Eigen::Matrix3d R_mw = mesh_from_world.linear();
  TablePlane table;
  table.normal = R_mw * Eigen::Vector3d::UnitZ();
  table.offset = -table.normal.dot(mesh_from_world.translation());
  return table;
}

// A wrench [force; torque] on the object, mesh frame.
using Wrench = Eigen::Matrix<double, 6, 1>;

// The loads the lift test must balance, mesh frame (R_mw: mesh_from_world rotation), forces in
// units of the weight and torques in units of weight · radius: the weight; with lat > 0 the
// weight plus lat along world +x, −x, +y, −y; with tor > 0 the weight plus ±tor about world z.
std::vector<Wrench> lift_cases(const Eigen::Matrix3d& R_mw, double lat, double tor) {
  const Eigen::Vector3d down = R_mw * Eigen::Vector3d(0, 0, -1);
  const Eigen::Vector3d ex = R_mw * Eigen::Vector3d::UnitX(), ey = R_mw * Eigen::Vector3d::UnitY();
  const Eigen::Vector3d ez = -down;
  std::vector<Wrench> cases;
  auto add_case = [&](const Eigen::Vector3d& force, const Eigen::Vector3d& torque) {
    Wrench w;
    w.head<3>() = force;   // in units of the weight
    w.tail<3>() = torque;  // torque / (weight · radius)
    cases.push_back(w);
  };
  add_case(down, Eigen::Vector3d::Zero());
  if (lat > 0.0) {
    add_case(down + lat * ex, Eigen::Vector3d::Zero());
    add_case(down - lat * ex, Eigen::Vector3d::Zero());
    add_case(down + lat * ey, Eigen::Vector3d::Zero());
    add_case(down - lat * ey, Eigen::Vector3d::Zero());
  }
  if (tor > 0.0) {
    add_case(down, tor * ez);
    add_case(down, -tor * ez);
  }
  return cases;
}

// The Ceres problem min |A α + b|² over 0 <= α <= force_limit (A [6, N], b [6], α [N] kept at
// their addresses), and its solver options in *sopts.
std::unique_ptr<ceres::Problem> make_lift_problem(const Eigen::Matrix<double, 6, Eigen::Dynamic>& A, const Wrench& b,
                                                  const SimulatorOptions& o, Eigen::VectorXd* alpha,
                                                  ceres::Solver::Options* sopts) {
  const int n = static_cast<int>(A.cols());
  ceres::Problem::Options popts;
  popts.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  auto problem = std::make_unique<ceres::Problem>(popts);
  problem->AddResidualBlock(new WrenchBalance(&A, &b), nullptr, alpha->data());
  for (int i = 0; i < n; ++i) {
    problem->SetParameterLowerBound(alpha->data(), i, 0.0);
    problem->SetParameterUpperBound(alpha->data(), i, o.force_limit);
  }
  sopts->linear_solver_type = ceres::DENSE_QR;
  sopts->max_num_iterations = o.solver_iterations;
  sopts->function_tolerance = 1e-12;
  sopts->gradient_tolerance = 1e-14;
  sopts->parameter_tolerance = 1e-12;
  sopts->use_nonmonotonic_steps = true;
  sopts->logging_type = ceres::SILENT;
  sopts->minimizer_progress_to_stdout = false;
  sopts->num_threads = 1;
  return problem;
}

// 4. The lift test: balances each case w with cone-edge forces, A α + w = 0 (A [6, N] the
// contact wrenches divided by the weight), in order until one's residual norm exceeds the
// tolerance. Sets result->outcome (kHeld or kSlipped with its detail), worst_residual, worst_case.
void run_lift_test(const Eigen::Matrix<double, 6, Eigen::Dynamic>& A, const std::vector<Wrench>& cases,
                   const SimulatorOptions& o, SimulationResult* result) {
  const int n = static_cast<int>(A.cols());
  Wrench b = cases[0];
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(n);
  std::unique_ptr<ceres::Problem> problem;
  ceres::Solver::Options sopts;
  if (o.lift_solver == LiftSolver::kCeres) problem = make_lift_problem(A, b, o, &alpha, &sopts);
  const Eigen::MatrixXd A_dyn = A;
  static const char* names[] = {"weight",     "lateral +x", "lateral -x", "lateral +y",
                                "lateral -y", "torsion +z", "torsion -z"};
  result->outcome = GraspOutcome::kHeld;
  result->worst_residual = 0.0;
  for (size_t c = 0; c < cases.size(); ++c) {
    b = cases[c];
    double res = 0.0;
    if (o.lift_solver == LiftSolver::kCeres) {
      alpha.setConstant(0.1 * o.force_limit);
      ceres::Solver::Summary summary;
      ceres::Solve(sopts, problem.get(), &summary);
      res = (A * alpha + b).norm();
    } else {
      alpha = bounded_least_squares(A_dyn, -Eigen::VectorXd(b), o.force_limit, &res);
    }
    if (res > result->worst_residual) {
      result->worst_residual = res;
      result->worst_case = static_cast<int>(c);
    }
    if (res > o.residual_tolerance) {
      result->outcome = GraspOutcome::kSlipped;
      std::ostringstream os;
      os << "cannot balance " << (c < 7 ? names[c] : "a disturbance") << ": residual " << res << " of the weight";
      result->detail = os.str();
      break;
    }
  }
}

}  // namespace

SimulationResult GraspSimulator::simulate(const SimObject& object, const Eigen::Isometry3d& world_from_mesh,
                                          const Eigen::Isometry3d& world_from_palm,
                                          const Eigen::VectorXd& joints) const {
  VG_CHECK(object.collider != nullptr, "simulate: object '" << object.name << "' has no collision mesh");
  VG_CHECK(joints.size() == hand_->num_joints(),
           "simulate: joint vector has " << joints.size() << " values, expected " << hand_->num_joints());
  VG_CHECK(joints.allFinite() && world_from_palm.matrix().allFinite(), "simulate: non-finite palm pose or joint angle");
  const HandModel& hand = *hand_;
  const SimulatorOptions& o = options_;
  const CollisionMesh& mesh = *object.collider;
  SimulationResult result;
  result.mass = o.mass > 0.0 ? o.mass : o.density * object.volume;

  const Eigen::Isometry3d mesh_from_world = world_from_mesh.inverse();
  const Eigen::Isometry3d mesh_from_palm = mesh_from_world * world_from_palm;
  const TablePlane table = table_in_mesh_frame(mesh_from_world);

  // 1. placement
  Eigen::VectorXd q = hand.clamp_to_limits(joints);
  result.preshape_joints = q;
  result.final_joints = q;
  Closer closer(hand, mesh, table, mesh_from_palm, o);
  hand.forward_kinematics(mesh_from_palm, q, &closer.workspace());
  HandCollision col = find_hand_collision(hand, closer.workspace(), mesh, table, o.penetration_tolerance);
  if (col) {
    result.outcome = GraspOutcome::kCollision;
    result.detail = hand.links()[col.link].name + (col.with_table ? " below the table" : " penetrates the object");
    return result;
  }

  // 2. closing, 3. contacts
  result.closing_steps = closer.close(&q, &result.push);
  result.final_joints = q;
  if (o.push_distance > 0.0 && result.push > o.push_distance) {
    result.outcome = GraspOutcome::kPushed;
    std::ostringstream os;
    os.precision(3);
    os << "the fingers shoved the object " << result.push * 100 << " cm along the table while closing";
    result.detail = os.str();
    return result;
  }
  result.contacts = closer.contacts(q);
  if (o.squeeze_slip && !result.contacts.empty()) {
    result.contacts = closer.without_upward_slides(q, result.contacts);
    if (result.contacts.empty()) {
      result.outcome = GraspOutcome::kSlipped;
      result.detail = "the squeeze slides every contact up and off the object";
      return result;
    }
  }
  if (result.contacts.empty()) {
    result.outcome = GraspOutcome::kNoContact;
    result.detail = "the closed hand touches nothing";
    return result;
  }
  const double scale = object.radius;
  result.epsilon = ferrari_canny_epsilon(result.contacts, object.center_of_mass, o.friction, o.cone_edges, scale,
                                         o.quality_directions);

  // 4. lift test: G α + w = 0, rows divided by the weight.
  const double weight = result.mass * o.gravity;
  const Eigen::Matrix<double, 6, Eigen::Dynamic> A =
      contact_wrenches(result.contacts, object.center_of_mass, o.friction, o.cone_edges, scale) / weight;
  run_lift_test(A, lift_cases(mesh_from_world.linear(), o.lateral_disturbance, o.torsional_disturbance), o, &result);
  return result;
}

SimulationResult GraspSimulator::simulate(const SimObject& object, const Eigen::Isometry3d& world_from_mesh,
                                          const Eigen::Isometry3d& world_from_object, const GraspConfig& grasp) const {
  return simulate(object, world_from_mesh, world_from_object * grasp.object_from_palm, grasp.joints);
}

}  // namespace voxgrasp
