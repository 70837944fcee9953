// The physics judge in MuJoCo: the model written as MJCF in memory, compiled through a virtual
// file, and the closing / lift / shake protocol stepped on per-call data (MuJoCo stays here).
#include "data/sim/physics_judge.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <set>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool PhysicsOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = "physics options: " + m;
    return false;
  };
  auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
  if (!positive(timestep) || timestep > 0.01)
    return fail("timestep " + std::to_string(timestep) + " s must be in (0, 0.01]");
  if (!positive(gravity)) return fail("gravity must be > 0");
  if (!(friction >= 0.0) || !(table_friction >= 0.0) || !(torsional_friction >= 0.0))
    return fail("friction coefficients must be >= 0");
  if (mass <= 0.0 && !positive(density))
    return fail("mass " + std::to_string(mass) + " <= 0 needs density > 0 (got " + std::to_string(density) + ")");
  if (!(contact_time_constant >= 2.0 * timestep))
    return fail("contact_time_constant " + std::to_string(contact_time_constant) +
                " s must be at least twice the timestep (MuJoCo's stability rule)");
  if (!(weld_time_constant >= 2.0 * timestep)) return fail("weld_time_constant must be at least twice the timestep");
  if (!(impratio >= 1.0)) return fail("impratio must be >= 1");
  if (solver_iterations < 1) return fail("solver_iterations must be >= 1");
  if (solver != "Newton" && solver != "CG" && solver != "PGS")
    return fail("solver '" + solver + "' must be Newton, CG or PGS");
  if (cone != "elliptic" && cone != "pyramidal") return fail("cone '" + cone + "' must be elliptic or pyramidal");
  if (!positive(joint_stiffness) || !(joint_damping >= 0.0) || !(joint_armature >= 0.0))
    return fail("joint_stiffness must be > 0, joint_damping and joint_armature >= 0");
  if (!positive(torque_limit) || !positive(link_density) || !positive(palm_mass))
    return fail("torque_limit, link_density and palm_mass must be > 0");
  if (!(settle_time >= 0.0) || !(penetration_limit >= 0.0) || !(hold_time >= 0.0))
    return fail("settle_time, penetration_limit and hold_time must be >= 0");
  if (!positive(closing_speed) || !positive(max_closing_time) || !positive(stall_velocity) || !(stall_time >= 0.0))
    return fail("closing_speed, max_closing_time and stall_velocity must be > 0, stall_time >= 0");
  if (!positive(push_distance) || !positive(success_distance) || !positive(success_angle))
    return fail("push_distance, success_distance and success_angle must be > 0");
  if (!(lift_height >= 0.0) || !positive(lift_time) || !(shake_amplitude >= 0.0) || !positive(shake_period))
    return fail("lift_height and shake_amplitude must be >= 0, lift_time and shake_period > 0");
  return true;
}

void PhysicsOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

const char* physics_outcome_name(PhysicsOutcome outcome) {
  switch (outcome) {
    case PhysicsOutcome::kHeld: return "held";
    case PhysicsOutcome::kDropped: return "dropped";
    case PhysicsOutcome::kPushed: return "pushed";
    case PhysicsOutcome::kCollision: return "collision";
    case PhysicsOutcome::kNoContact: return "no_contact";
  }
  return "?";
}

std::string PhysicsResult::str() const {
  std::ostringstream os;
  os.precision(3);
  os << physics_outcome_name(outcome) << ": " << contacts << " contacts, push " << push * 100 << " cm, drift "
     << drift * 100 << " cm / " << drift_angle * 180 / M_PI << " deg, lift " << lift * 100 << " cm, mass " << mass
     << " kg, " << sim_time << " s simulated";
  if (!detail.empty()) os << " — " << detail;
  return os.str();
}

namespace {

// MuJoCo reports warnings through a global hook (default: stdout and a MUJOCO_LOG.TXT in the
// working directory); the judge reads them from mjData instead. Errors become exceptions.
void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = [](const char*) {};
    mju_user_error = [](const char* msg) { throw Error(std::string("MuJoCo: ") + msg); };
  });
}

// Where a geom belongs.
constexpr int kTableGeom = -2;
constexpr int kObjectGeom = -1;  // >= 0: a hand link index

// Collision bit masks (contype, conaffinity): hand–object, hand–table and object–table collide;
// hand–hand do not (the quasi-static simulator ignores self-contact too).
constexpr int kHandType = 2, kHandAffinity = 1;
constexpr int kObjectType = 1, kObjectAffinity = 6;
constexpr int kTableType = 4, kTableAffinity = 3;

std::string vec3(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os.precision(10);
  os << v.x() << ' ' << v.y() << ' ' << v.z();
  return os.str();
}

std::string quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  std::ostringstream os;
  os.precision(12);
  os << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return os.str();
}

std::string pose_attributes(const Eigen::Isometry3d& T) {
  return "pos=\"" + vec3(T.translation()) + "\" quat=\"" + quat(T.linear()) + "\"";
}

// Where the hand waits while the object settles: far above the table.
const Eigen::Vector3d kHandParking(0.0, 0.0, 5.0);

// The hand's links as nested bodies (parents before children in HandModel order): the palm a free
// body parked at kHandParking, the others at their URDF joint origins with their hinge joints,
// every link with its collision boxes and spheres.
void write_hand(const HandModel& hand, const PhysicsOptions& o, std::ostringstream& x) {
  std::vector<std::vector<int>> children(hand.num_links());
  for (int l = 1; l < hand.num_links(); ++l) children[hand.links()[l].parent].push_back(l);
  const Eigen::VectorXd lower = hand.lower_limits(), upper = hand.upper_limits();
  std::function<void(int, int)> write_link = [&](int l, int depth) {
    const HandLink& link = hand.links()[l];
    const std::string pad(2 * depth, ' ');
    if (l == 0) {
      x << pad << "<body name=\"" << link.name << "\" pos=\"" << vec3(kHandParking) << "\">\n"
        << pad << "  <freejoint name=\"palm\"/>\n"
        << pad << "  <inertial pos=\"0 0 0\" mass=\"" << o.palm_mass << "\" diaginertia=\"" << o.palm_mass * 2e-3 << ' '
        << o.palm_mass * 2e-3 << ' ' << o.palm_mass * 2e-3 << "\"/>\n";
    } else {
      x << pad << "<body name=\"" << link.name << "\" " << pose_attributes(link.parent_from_joint) << ">\n";
      if (link.joint >= 0) {
        const int j = link.joint;
        x << pad << "  <joint name=\"" << hand.joints()[j].name << "\" type=\"hinge\" axis=\"" << vec3(link.axis)
          << "\" limited=\"true\" range=\"" << lower[j] << ' ' << upper[j] << "\" damping=\"" << o.joint_damping
          << "\" armature=\"" << o.joint_armature << "\"/>\n";
      }
    }
    for (int s : link.shapes) {
      const HandShape& shape = hand.shapes()[s];
      x << pad << "  <geom name=\"shape" << s << "\" " << pose_attributes(shape.link_from_shape) << " contype=\""
        << kHandType << "\" conaffinity=\"" << kHandAffinity << "\" density=\"" << (l == 0 ? 0.0 : o.link_density)
        << "\" ";
      if (shape.kind == HandShape::Kind::kBox) x << "type=\"box\" size=\"" << vec3(shape.half_extents) << "\"/>\n";
      else x << "type=\"sphere\" size=\"" << shape.radius << "\"/>\n";
    }
    for (int c : children[l]) write_link(c, depth + 1);
    x << pad << "</body>\n";
  };
  write_link(0, 2);
}

// One position actuator per joint, kp joint_stiffness, torque-limited by the URDF's effort (or
// torque_limit where the URDF gives none).
void write_actuators(const HandModel& hand, const PhysicsOptions& o, std::ostringstream& x) {
  const Eigen::VectorXd lower = hand.lower_limits(), upper = hand.upper_limits();
  const Eigen::VectorXd effort = hand.effort_limits();
  x << "  <actuator>\n";
  for (int j = 0; j < hand.num_joints(); ++j) {
    const double limit = effort[j] > 0.0 ? effort[j] : o.torque_limit;
    x << "    <position name=\"" << hand.joints()[j].name << "\" joint=\"" << hand.joints()[j].name << "\" kp=\""
      << o.joint_stiffness << "\" ctrllimited=\"true\" ctrlrange=\"" << lower[j] << ' ' << upper[j]
      << "\" forcelimited=\"true\" forcerange=\"" << -limit << ' ' << limit << "\"/>\n";
  }
  x << "  </actuator>\n";
}

}  // namespace

// The compiled model and what the protocol needs to find in it.
class PhysicsScene {
 public:
  ~PhysicsScene() {
    if (model) mj_deleteModel(model);
  }
  mjModel* model = nullptr;
  std::vector<int> geom_owner;      // [ngeom] kTableGeom, kObjectGeom or a hand link index
  std::vector<int> joint_qpos;      // [J] qpos address of hand joint j
  std::vector<int> joint_dof;       // [J] dof address
  std::vector<int> joint_actuator;  // [J] actuator index
  int object_body = -1, palm_body = -1, mocap = -1;
  int object_qpos = -1, object_dof = -1, palm_qpos = -1, palm_dof = -1;
  double mass = 0.0;
  std::string name;
};

PhysicsJudge::PhysicsJudge(std::shared_ptr<const HandModel> hand, const PhysicsOptions& options)
    : hand_(std::move(hand)), options_(options) {
  VG_CHECK(hand_ != nullptr, "PhysicsJudge: no hand model");
  options_.validate();
  VG_CHECK(!hand_->shapes().empty(), "hand '" << hand_->name()
                                              << "' has no collision geometry (no <collision> in its URDF): the "
                                                 "physics judge needs the links' shapes");
  install_mujoco_handlers();
}

double PhysicsJudge::object_mass(const PhysicsObject& object) const {
  return options_.mass > 0.0 ? options_.mass : options_.density * object.volume;
}

std::string PhysicsJudge::mjcf(const PhysicsObject& object) const {
  const HandModel& hand = *hand_;
  const PhysicsOptions& o = options_;
  VG_CHECK(!object.parts.empty(), "physics object '" << object.name << "' has no convex parts");
  const double mass = object_mass(object);
  VG_CHECK(mass > 0.0 && std::isfinite(mass), "physics object '" << object.name << "' has no volume (mass " << mass
                                                                 << " kg from volume " << object.volume << " m^3)");
  std::ostringstream x;
  x.precision(10);
  x << "<mujoco model=\"voxgrasp_physics\">\n"
    << "  <compiler angle=\"radian\" boundmass=\"1e-4\" boundinertia=\"1e-9\"/>\n"
    << "  <option timestep=\"" << o.timestep << "\" gravity=\"0 0 " << -o.gravity << "\" cone=\"" << o.cone
    << "\" solver=\"" << o.solver << "\" impratio=\"" << o.impratio << "\" iterations=\"" << o.solver_iterations
    << "\"/>\n"
    << "  <size nconmax=\"200\" njmax=\"800\"/>\n"
    << "  <default><geom condim=\"4\" friction=\"" << o.friction << ' ' << o.torsional_friction << " 0.0001\" solref=\""
    << o.contact_time_constant << " 1\" solimp=\"0.95 0.99 0.001\"/></default>\n";
  x << "  <asset>\n";
  for (size_t p = 0; p < object.parts.size(); ++p) {
    x << "    <mesh name=\"part" << p << "\" vertex=\"";
    for (const auto& v : object.parts[p]) x << vec3(v) << ' ';
    x << "\"/>\n";
  }
  x << "  </asset>\n  <worldbody>\n";
  // MuJoCo takes the larger friction of two geoms: the object's is 0, so hand–object contacts
  // get the hand's μ and object–table contacts the table's.
  x << "    <geom name=\"table\" type=\"box\" size=\"1 1 0.025\" pos=\"0 0 -0.025\" friction=\"" << o.table_friction
    << ' ' << o.torsional_friction << " 0.0001\" contype=\"" << kTableType << "\" conaffinity=\"" << kTableAffinity
    << "\"/>\n";
  // The object: body frame = mesh frame; explicit mass properties from the mesh.
  const Eigen::Matrix3d I = object.inertia_per_density * (mass / std::max(object.volume, 1e-12));
  x << "    <body name=\"object\">\n      <freejoint name=\"object\"/>\n"
    << "      <inertial pos=\"" << vec3(object.center_of_mass) << "\" mass=\"" << mass << "\" fullinertia=\"" << I(0, 0)
    << ' ' << I(1, 1) << ' ' << I(2, 2) << ' ' << I(0, 1) << ' ' << I(0, 2) << ' ' << I(1, 2) << "\"/>\n";
  for (size_t p = 0; p < object.parts.size(); ++p)
    x << "      <geom name=\"object" << p << "\" type=\"mesh\" mesh=\"part" << p
      << "\" density=\"0\" friction=\"0 0 0\" contype=\"" << kObjectType << "\" conaffinity=\"" << kObjectAffinity
      << "\"/>\n";
  x << "    </body>\n";
  x << "    <body name=\"palm_target\" mocap=\"true\" pos=\"" << vec3(kHandParking) << "\"/>\n";

  write_hand(hand, o, x);
  x << "  </worldbody>\n";
  x << "  <equality><weld body1=\"" << hand.links()[0].name << "\" body2=\"palm_target\" solref=\""
    << o.weld_time_constant << " 1\"/></equality>\n";
  write_actuators(hand, o, x);
  x << "</mujoco>\n";
  return x.str();
}

std::shared_ptr<const PhysicsScene> PhysicsJudge::prepare(const PhysicsObject& object) const {
  const HandModel& hand = *hand_;
  const std::string xml = mjcf(object);
  auto scene = std::make_shared<PhysicsScene>();
  scene->name = object.name;
  scene->mass = object_mass(object);
  {
    // MuJoCo's XML loader keeps global state (the last loaded model); one compile at a time.
    static std::mutex compile_mutex;
    std::lock_guard<std::mutex> lock(compile_mutex);
    auto vfs = std::make_unique<mjVFS>();
    mj_defaultVFS(vfs.get());
    const char* file = "voxgrasp_physics.xml";
    VG_CHECK(mj_makeEmptyFileVFS(vfs.get(), file, static_cast<int>(xml.size())) == 0,
             "physics judge: cannot make MuJoCo's in-memory file");
    const int index = mj_findFileVFS(vfs.get(), file);
    std::memcpy(vfs->filedata[index], xml.data(), xml.size());
    char error[1000] = {0};
    scene->model = mj_loadXML(file, vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    VG_CHECK(scene->model != nullptr,
             "physics judge: MuJoCo rejects the model of object '" << object.name << "': " << error);
  }
  mjModel* m = scene->model;
  scene->object_body = mj_name2id(m, mjOBJ_BODY, "object");
  scene->palm_body = mj_name2id(m, mjOBJ_BODY, hand.links()[0].name.c_str());
  scene->mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "palm_target")];
  const int object_joint = mj_name2id(m, mjOBJ_JOINT, "object");
  const int palm_joint = mj_name2id(m, mjOBJ_JOINT, "palm");
  scene->object_qpos = m->jnt_qposadr[object_joint];
  scene->object_dof = m->jnt_dofadr[object_joint];
  scene->palm_qpos = m->jnt_qposadr[palm_joint];
  scene->palm_dof = m->jnt_dofadr[palm_joint];
  // Body → hand link by name.
  std::vector<int> body_link(m->nbody, kObjectGeom);
  for (int l = 0; l < hand.num_links(); ++l) body_link[mj_name2id(m, mjOBJ_BODY, hand.links()[l].name.c_str())] = l;
  scene->geom_owner.resize(m->ngeom);
  for (int g = 0; g < m->ngeom; ++g) {
    const int b = m->geom_bodyid[g];
    scene->geom_owner[g] = b == 0 ? kTableGeom : b == scene->object_body ? kObjectGeom : body_link[b];
  }
  for (int j = 0; j < hand.num_joints(); ++j) {
    const int id = mj_name2id(m, mjOBJ_JOINT, hand.joints()[j].name.c_str());
    scene->joint_qpos.push_back(m->jnt_qposadr[id]);
    scene->joint_dof.push_back(m->jnt_dofadr[id]);
    scene->joint_actuator.push_back(mj_name2id(m, mjOBJ_ACTUATOR, hand.joints()[j].name.c_str()));
  }
  return scene;
}

namespace {

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

// Pose of a body in the world from mjData (xpos, xquat).
Eigen::Isometry3d body_pose(const mjData* d, int body) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  Eigen::Quaterniond q(d->xquat[4 * body], d->xquat[4 * body + 1], d->xquat[4 * body + 2], d->xquat[4 * body + 3]);
  T.linear() = q.normalized().toRotationMatrix();
  return T;
}

void set_free_pose(mjData* d, int qpos, const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  for (int k = 0; k < 3; ++k) d->qpos[qpos + k] = T.translation()[k];
  d->qpos[qpos + 3] = q.w();
  d->qpos[qpos + 4] = q.x();
  d->qpos[qpos + 5] = q.y();
  d->qpos[qpos + 6] = q.z();
}

void set_mocap(mjData* d, int mocap, const Eigen::Isometry3d& T) {
  Eigen::Quaterniond q(T.linear());
  q.normalize();
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap + k] = T.translation()[k];
  d->mocap_quat[4 * mocap] = q.w();
  d->mocap_quat[4 * mocap + 1] = q.x();
  d->mocap_quat[4 * mocap + 2] = q.y();
  d->mocap_quat[4 * mocap + 3] = q.z();
}

// The protocol on one mjData.
class Trial {
 public:
  Trial(const HandModel& hand, const PhysicsScene& scene, const PhysicsOptions& o)
      : hand_(hand), s_(scene), o_(o), m_(scene.model), d_(mj_makeData(scene.model)) {
    VG_CHECK(d_ != nullptr, "physics judge: MuJoCo cannot allocate its data");
  }

  PhysicsResult run(const Eigen::Isometry3d& world_from_mesh, const Eigen::Isometry3d& world_from_palm,
                    const Eigen::VectorXd& joints) {
    PhysicsResult r;
    r.mass = s_.mass;
    const Eigen::VectorXd q = hand_.clamp_to_limits(joints);
    r.final_joints = q;
    // 0. settle: the hand parked far above, holding the preshape.
    mjData* d = d_.get();
    mj_resetData(m_, d);
    set_free_pose(d, s_.object_qpos, world_from_mesh);
    for (int j = 0; j < hand_.num_joints(); ++j) {
      d->qpos[s_.joint_qpos[j]] = q[j];
      d->ctrl[s_.joint_actuator[j]] = q[j];
    }
    mj_forward(m_, d);
    advance(o_.settle_time);
    if (unstable()) return finish(r, PhysicsOutcome::kDropped, "the simulation became unstable while settling");
    const double settled_z = object_position().z();

    // 1. placement.
    set_free_pose(d, s_.palm_qpos, world_from_palm);
    set_mocap(d, s_.mocap, world_from_palm);
    for (int k = 0; k < 6; ++k) d->qvel[s_.palm_dof + k] = 0.0;
    for (int j = 0; j < hand_.num_joints(); ++j) {
      d->qpos[s_.joint_qpos[j]] = q[j];
      d->qvel[s_.joint_dof[j]] = 0.0;
    }
    mj_forward(m_, d);
    if (std::string why = penetration(); !why.empty()) return finish(r, PhysicsOutcome::kCollision, why);

    const Eigen::Vector3d placed_at = object_position();

    // 2. closing.
    close(q);
    r.final_joints = joint_angles();
    const Eigen::Vector3d pushed_by = object_position() - placed_at;
    r.push = pushed_by.norm();
    r.push_horizontal = pushed_by.head<2>().norm();
    touching(&r.contacts, &r.contact_links);
    if (unstable()) return finish(r, PhysicsOutcome::kDropped, "the simulation became unstable while closing");
    if (r.push > o_.push_distance) {
      std::ostringstream os;
      os.precision(3);
      os << "the fingers pushed the object " << r.push * 100 << " cm while closing";
      return finish(r, PhysicsOutcome::kPushed, os.str());
    }
    if (r.contacts == 0) return finish(r, PhysicsOutcome::kNoContact, "the closed hand touches nothing");
    const Eigen::Isometry3d palm_from_object = palm_pose().inverse() * object_pose();

    // 3. lift, 4. shake, hold.
    const char* phase = lift_and_shake(world_from_palm, palm_from_object);
    const bool lost = phase != nullptr;
    const auto [dist, angle] = drift(palm_from_object);
    r.drift = dist;
    r.drift_angle = angle;
    r.lift = object_position().z() - settled_z;
    if (unstable()) return finish(r, PhysicsOutcome::kDropped, "the simulation became unstable while lifting");
    std::ostringstream os;
    os.precision(3);
    if (lost) {
      os << "dropped during the " << phase << ": the object drifted " << dist * 100 << " cm from the palm";
      return finish(r, PhysicsOutcome::kDropped, os.str());
    }
    if (touches_table()) return finish(r, PhysicsOutcome::kDropped, "the object still touches the table");
    if (dist > o_.success_distance || angle > o_.success_angle) {
      os << "the object slipped " << dist * 100 << " cm / " << angle * 180 / M_PI << " deg in the hand";
      return finish(r, PhysicsOutcome::kDropped, os.str());
    }
    return finish(r, PhysicsOutcome::kHeld, "");
  }

 private:
  // 3. Lift, 4. shake, hold, the palm starting at `start`. Returns the phase in which the object
  // drifted more than twice success_distance from palm_from_object ("lift", "shake", "hold"), or
  // nullptr when it stayed.
  const char* lift_and_shake(const Eigen::Isometry3d& start, const Eigen::Isometry3d& palm_from_object) {
    auto drifted = [&]() { return drift(palm_from_object).first > 2.0 * o_.success_distance; };
    if (move_palm(o_.lift_time, drifted, [&](double u) {
          Eigen::Isometry3d T = start;
          T.translation().z() += o_.lift_height * (3 * u * u - 2 * u * u * u);  // smoothstep
          return T;
        }))
      return "lift";
    Eigen::Isometry3d lifted = start;
    lifted.translation().z() += o_.lift_height;
    for (int axis = 0; axis < 3 && o_.shake_amplitude > 0.0; ++axis)
      if (move_palm(o_.shake_period, drifted, [&](double u) {
            Eigen::Isometry3d T = lifted;
            T.translation()[axis] += o_.shake_amplitude * std::sin(2.0 * M_PI * u);
            return T;
          }))
        return "shake";
    if (move_palm(o_.hold_time, drifted, [&](double) { return lifted; })) return "hold";
    return nullptr;
  }

  PhysicsResult& finish(PhysicsResult& r, PhysicsOutcome outcome, const std::string& detail) {
    r.outcome = outcome;
    r.detail = detail;
    r.sim_time = d_->time;
    r.steps = steps_;
    return r;
  }

  void advance(double seconds) {
    const int n = static_cast<int>(std::lround(seconds / o_.timestep));
    for (int i = 0; i < n; ++i) step();
  }
  void step() {
    mj_step(m_, d_.get());
    ++steps_;
  }
  bool unstable() const { return d_->warning[mjWARN_BADQACC].number > 0; }

  Eigen::Vector3d object_position() const {
    const double* p = d_->xipos + 3 * s_.object_body;  // centre of mass
    return Eigen::Vector3d(p[0], p[1], p[2]);
  }
  Eigen::Isometry3d object_pose() const { return body_pose(d_.get(), s_.object_body); }
  Eigen::Isometry3d palm_pose() const { return body_pose(d_.get(), s_.palm_body); }
  Eigen::VectorXd joint_angles() const {
    Eigen::VectorXd q(hand_.num_joints());
    for (int j = 0; j < hand_.num_joints(); ++j) q[j] = d_->qpos[s_.joint_qpos[j]];
    return q;
  }

  // The deepest hand penetration beyond the limit, in words ("" if none).
  std::string penetration() const {
    double deepest = o_.penetration_limit;
    std::string why;
    for (int c = 0; c < d_->ncon; ++c) {
      const mjContact& con = d_->contact[c];
      int a = s_.geom_owner[con.geom1], b = s_.geom_owner[con.geom2];
      if (a < 0) std::swap(a, b);
      if (a < 0 || -con.dist <= deepest) continue;  // not a hand contact, or shallow
      deepest = -con.dist;
      std::ostringstream os;
      os.precision(3);
      os << hand_.links()[a].name << (b == kTableGeom ? " is " : " penetrates the object ") << deepest * 100
         << (b == kTableGeom ? " cm below the table" : " cm deep");
      why = os.str();
    }
    return why;
  }

  void touching(int* count, std::vector<std::string>* links) const {
    std::set<std::string> names;
    *count = 0;
    for (int c = 0; c < d_->ncon; ++c) {
      int a = s_.geom_owner[d_->contact[c].geom1], b = s_.geom_owner[d_->contact[c].geom2];
      if (a < 0) std::swap(a, b);
      if (a >= 0 && b == kObjectGeom && d_->contact[c].dist < 1e-3) {
        ++*count;
        names.insert(hand_.links()[a].name);
      }
    }
    links->assign(names.begin(), names.end());
  }

  // touched[l] = 1 for every hand link l in contact with the object.
  void touching_links(std::vector<char>* touched) const {
    std::fill(touched->begin(), touched->end(), 0);
    for (int c = 0; c < d_->ncon; ++c) {
      int a = s_.geom_owner[d_->contact[c].geom1], b = s_.geom_owner[d_->contact[c].geom2];
      if (a < 0) std::swap(a, b);
      if (a >= 0 && b == kObjectGeom && d_->contact[c].dist < 1e-3) (*touched)[a] = 1;
    }
  }

  bool touches_table() const {
    for (int c = 0; c < d_->ncon; ++c) {
      int a = s_.geom_owner[d_->contact[c].geom1], b = s_.geom_owner[d_->contact[c].geom2];
      if ((a == kObjectGeom && b == kTableGeom) || (a == kTableGeom && b == kObjectGeom))
        if (d_->contact[c].dist < 1e-3) return true;
    }
    return false;
  }

  // Closing: each closing joint's target rises at its speed towards the upper limit; when a link
  // after it touches the object, the joint holds its angle then (the quasi-static stopping rule).
  // Once every joint holds or is at its limit, all squeeze together: each holding joint's target
  // rises at its speed to `squeeze` past its angle at contact (about joint_stiffness × squeeze of
  // torque, capped by the torque limit). Done when every target is at its goal and every finger
  // joint has been slower than stall_velocity for stall_time, or at max_closing_time.
  // squeeze < 0: no holding, every target runs to its limit.
  void close(const Eigen::VectorXd& q0) {
    const Eigen::VectorXd upper = hand_.upper_limits();
    struct Closing {
      int joint;
      double speed;    // rad/s
      double target;   // rad
      bool held;       // a link after the joint has touched the object
      double contact;  // rad, the joint's angle then
    };
    std::vector<Closing> closing;
    for (const Finger& f : hand_.fingers())
      for (size_t i = 0; i < f.closing.size(); ++i)
        closing.push_back({f.closing[i], f.speeds[i] * o_.closing_speed, q0[f.closing[i]], false, 0.0});
    const int stall_steps = static_cast<int>(std::lround(o_.stall_time / o_.timestep));
    const double t0 = d_->time;
    bool squeezing = false;
    int still = 0;
    std::vector<char> touched(hand_.num_links());
    while (d_->time - t0 < o_.max_closing_time) {
      bool all_there = true;
      for (Closing& c : closing) {
        const double goal =
            !c.held ? upper[c.joint] : std::min(c.contact + (squeezing ? o_.squeeze : 0.0), upper[c.joint]);
        c.target = std::min(c.target + c.speed * o_.timestep, goal);
        all_there = all_there && c.target >= goal;
        d_->ctrl[s_.joint_actuator[c.joint]] = c.target;
      }
      squeezing = squeezing || all_there;
      step();
      if (o_.squeeze >= 0.0 && !squeezing) {
        touching_links(&touched);
        for (int l = 0; l < hand_.num_links(); ++l) {
          if (!touched[l]) continue;
          for (int j : hand_.links()[l].ancestors)
            for (Closing& c : closing)
              if (c.joint == j && !c.held) {
                c.held = true;
                c.contact = d_->qpos[s_.joint_qpos[j]];
                c.target = c.contact;
              }
        }
      }
      bool slow = true;
      for (int j = 0; j < hand_.num_joints() && slow; ++j)
        slow = std::abs(d_->qvel[s_.joint_dof[j]]) < o_.stall_velocity;
      still = slow ? still + 1 : 0;
      if (squeezing && all_there && still >= stall_steps) break;
    }
  }

  // Moves the mocap target along path(u), u in [0, 1], over `seconds`; true if stop() fired.
  template <class Path, class Stop>
  bool move_palm(double seconds, Stop stop, Path path) {
    const int n = std::max(1, static_cast<int>(std::lround(seconds / o_.timestep)));
    for (int i = 1; i <= n; ++i) {
      set_mocap(d_.get(), s_.mocap, path(static_cast<double>(i) / n));
      step();
      if (i % 10 == 0 && stop()) return true;
    }
    return stop();
  }

  // Drift of the object from its grasped pose relative to the palm: (metres, radians).
  std::pair<double, double> drift(const Eigen::Isometry3d& palm_from_object) const {
    const Eigen::Isometry3d now = palm_pose().inverse() * object_pose();
    const Eigen::Isometry3d delta = palm_from_object.inverse() * now;
    const Eigen::Vector3d moved = palm_pose().linear() * (now.translation() - palm_from_object.translation());
    return {moved.norm(), Eigen::AngleAxisd(delta.linear()).angle()};
  }

  const HandModel& hand_;
  const PhysicsScene& s_;
  const PhysicsOptions& o_;
  const mjModel* m_;
  std::unique_ptr<mjData, DataDeleter> d_;
  int steps_ = 0;
};

}  // namespace

PhysicsResult PhysicsJudge::judge(const PhysicsScene& scene, const Eigen::Isometry3d& world_from_mesh,
                                  const Eigen::Isometry3d& world_from_palm, const Eigen::VectorXd& joints) const {
  VG_CHECK(joints.size() == hand_->num_joints(),
           "physics judge: joint vector has " << joints.size() << " values, expected " << hand_->num_joints());
  VG_CHECK(joints.allFinite() && world_from_palm.matrix().allFinite() && world_from_mesh.matrix().allFinite(),
           "physics judge: non-finite pose or joint angle");
  Trial trial(*hand_, scene, options_);
  return trial.run(world_from_mesh, world_from_palm, joints);
}

}  // namespace voxgrasp
