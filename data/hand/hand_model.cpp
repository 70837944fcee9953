// HandModel: URDF (urdfdom) + hand YAML (yaml-cpp) → an immutable kinematic tree with primitive
// collision shapes. urdfdom stays inside this file.
#include "data/hand/hand_model.h"

#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <type_traits>

#include "core/error.h"

namespace voxgrasp {
namespace {

std::string read_text_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  VG_CHECK(in.good(), what << " '" << path << "': cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string directory_of(const std::string& path) {
  auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string(".") : path.substr(0, slash);
}

Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return t;
}

Eigen::Vector3d yaml_vec3(const YAML::Node& n, const std::string& key, const std::string& source) {
  VG_CHECK(n && n.IsSequence() && n.size() == 3,
           "hand YAML " << source << ": '" << key << "' must be a list of 3 numbers");
  Eigen::Vector3d v;
  try {
    v = Eigen::Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
  } catch (const YAML::Exception&) {
    VG_FAIL("hand YAML " << source << ": '" << key << "' must be a list of 3 numbers");
  }
  VG_CHECK(v.allFinite(), "hand YAML " << source << ": '" << key << "' must be finite");
  return v;
}

template <typename T>
T yaml_get(const YAML::Node& n, const std::string& key, const std::string& source) {
  VG_CHECK(n && !n.IsNull(), "hand YAML " << source << ": missing key '" << key << "'");
  T value;
  try {
    value = n.as<T>();
  } catch (const YAML::Exception&) {
    VG_FAIL("hand YAML " << source << ": key '" << key << "' has the wrong type");
  }
  if constexpr (std::is_floating_point_v<T>)
    VG_CHECK(std::isfinite(value), "hand YAML " << source << ": key '" << key << "' must be finite");
  return value;
}

// A unit direction from the 3-vector at `key` (which must not be zero).
Eigen::Vector3d yaml_direction(const YAML::Node& n, const std::string& key, const std::string& source) {
  const Eigen::Vector3d v = yaml_vec3(n, key, source);
  VG_CHECK(v.norm() > 1e-9, "hand YAML " << source << ": '" << key << "' must not be zero");
  return v.normalized();
}

// Throws naming the URDF element unless every number of pose p is finite.
void check_finite_pose(const urdf::Pose& p, const std::string& what, const std::string& source) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  VG_CHECK(std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
               std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w),
           "hand URDF of " << source << ": " << what << " has a non-finite origin");
}

// ---- parsing ----

// The URDF text as urdfdom's model; throws naming `source` when it does not parse.
urdf::ModelInterfaceSharedPtr parse_urdf(const std::string& urdf_xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    VG_FAIL("hand URDF of " << source << ": does not parse: " << e.what());
  }
  VG_CHECK(urdf_model && urdf_model->getRoot(), "hand URDF of " << source
                                                                << ": does not parse as a URDF robot (see the parser's "
                                                                   "message above)");
  return urdf_model;
}

// The hand YAML's top-level map; throws naming `source` when it does not parse or is no map.
YAML::Node parse_hand_yaml(const std::string& hand_yaml, const std::string& source) {
  YAML::Node y;
  try {
    y = YAML::Load(hand_yaml);
  } catch (const YAML::Exception& e) {
    VG_FAIL("hand YAML " << source << ": does not parse: " << e.what());
  }
  VG_CHECK(y.IsMap(), "hand YAML " << source << ": expected a map at the top level");
  return y;
}

// ---- links, breadth first from the root (parents before children) ----

// Names in the URDF tree, filled while its links are read.
struct UrdfIndex {
  std::map<std::string, int> link_of;                         // link name → index into links
  std::map<std::string, urdf::JointConstSharedPtr> revolute;  // joint name → revolute joint
};

// Fills link's parent, joint origin (metres) and unit axis from l's joint to its parent, and
// records a revolute or continuous joint in index->revolute. Only revolute and fixed joints pass.
void read_parent_joint(const urdf::LinkConstSharedPtr& l, const std::string& source, UrdfIndex* index, HandLink* link) {
  const urdf::Joint& j = *l->parent_joint;
  VG_CHECK(index->link_of.count(j.parent_link_name),
           "hand URDF of " << source << ": link '" << l->name << "' has unknown parent");
  link->parent = index->link_of.at(j.parent_link_name);
  check_finite_pose(j.parent_to_joint_origin_transform, "joint '" + j.name + "'", source);
  link->parent_from_joint = to_isometry(j.parent_to_joint_origin_transform);
  if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
    Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
    VG_CHECK(axis.allFinite() && axis.norm() > 1e-9,
             "hand URDF of " << source << ": joint '" << j.name << "' has a zero axis");
    link->axis = axis.normalized();
    index->revolute[j.name] = l->parent_joint;
  } else {
    VG_CHECK(j.type == urdf::Joint::FIXED, "hand URDF of "
                                               << source << ": joint '" << j.name
                                               << "' is neither revolute nor fixed (only those are supported)");
  }
}

// Appends the collision boxes and spheres of URDF link l (link index `index`) to shapes and their
// indices to link->shapes; sizes in metres, poses in the link frame. Other geometry throws.
void read_collision_shapes(const urdf::Link& l, int index, const std::string& source, HandLink* link,
                           std::vector<HandShape>* shapes) {
  std::vector<urdf::CollisionSharedPtr> collisions = l.collision_array;
  if (collisions.empty() && l.collision) collisions.push_back(l.collision);
  for (const auto& c : collisions) {
    if (!c || !c->geometry) continue;
    HandShape s;
    s.link = index;
    check_finite_pose(c->origin, "a collision of link '" + l.name + "'", source);
    s.link_from_shape = to_isometry(c->origin);
    if (c->geometry->type == urdf::Geometry::BOX) {
      const auto& b = static_cast<const urdf::Box&>(*c->geometry);
      s.kind = HandShape::Kind::kBox;
      s.half_extents = 0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
      VG_CHECK(s.half_extents.allFinite() && (s.half_extents.array() >= 0).all(),
               "hand URDF of " << source << ": link '" << l.name << "' has a box of size " << b.dim.x << " " << b.dim.y
                               << " " << b.dim.z << ", expected finite sizes >= 0");
      s.bounding_radius = s.half_extents.norm();
    } else if (c->geometry->type == urdf::Geometry::SPHERE) {
      const auto& sp = static_cast<const urdf::Sphere&>(*c->geometry);
      s.kind = HandShape::Kind::kSphere;
      s.radius = sp.radius;
      VG_CHECK(std::isfinite(s.radius) && s.radius >= 0, "hand URDF of " << source << ": link '" << l.name
                                                                         << "' has a sphere of radius " << sp.radius
                                                                         << ", expected a finite radius >= 0");
      s.bounding_radius = sp.radius;
    } else {
      VG_FAIL("hand URDF of " << source << ": link '" << l.name
                              << "' has a collision geometry other than box or sphere");
    }
    link->shapes.push_back(static_cast<int>(shapes->size()));
    shapes->push_back(s);
  }
}

// Every link of the URDF, breadth first from the root with children by name (parents before
// children, links[0] = root), with their collision shapes; fills index with the names.
void read_links(const urdf::ModelInterface& urdf_model, const std::string& source, UrdfIndex* index,
                std::vector<HandLink>* links, std::vector<HandShape>* shapes) {
  std::deque<urdf::LinkConstSharedPtr> queue{urdf_model.getRoot()};
  while (!queue.empty()) {
    urdf::LinkConstSharedPtr l = queue.front();
    queue.pop_front();
    HandLink link;
    link.name = l->name;
    if (l->parent_joint) read_parent_joint(l, source, index, &link);
    int link_index = static_cast<int>(links->size());
    index->link_of[l->name] = link_index;
    read_collision_shapes(*l, link_index, source, &link, shapes);
    links->push_back(link);
    std::vector<urdf::LinkSharedPtr> children = l->child_links;
    std::sort(children.begin(), children.end(),
              [](const urdf::LinkSharedPtr& a, const urdf::LinkSharedPtr& b) { return a->name < b->name; });
    for (const auto& c : children) queue.push_back(c);
  }
}

// ---- palm frame ----

// The YAML's 'palm' map: the root link, unit normal / fingers / thumb directions and the centre
// (metres, default 0), all in the palm link's frame.
PalmFrame read_palm(YAML::Node palm, const UrdfIndex& index, const std::vector<HandLink>& links,
                    const std::string& source) {
  VG_CHECK(palm && palm.IsMap(), "hand YAML " << source << ": missing map 'palm'");
  std::string palm_link = yaml_get<std::string>(palm["link"], "palm.link", source);
  VG_CHECK(index.link_of.count(palm_link),
           "hand YAML " << source << ": palm link '" << palm_link << "' is not a link of the URDF");
  VG_CHECK(index.link_of.at(palm_link) == 0, "hand YAML " << source << ": palm link '" << palm_link
                                                          << "' must be the URDF's root link ('" << links[0].name
                                                          << "')");
  PalmFrame p;
  p.link = 0;
  p.normal = yaml_direction(palm["normal"], "palm.normal", source);
  p.fingers = yaml_direction(palm["fingers"], "palm.fingers", source);
  p.thumb = yaml_direction(palm["thumb"], "palm.thumb", source);
  p.center = palm["center"] ? yaml_vec3(palm["center"], "palm.center", source) : Eigen::Vector3d::Zero();
  VG_CHECK(std::abs(p.normal.dot(p.fingers)) < 1e-6,
           "hand YAML " << source << ": palm.normal and palm.fingers must be perpendicular");
  return p;
}

// ---- grasp vector convention ----

// Orthonormal right-handed basis [normal, thumb', normal × thumb'] with thumb' the thumb direction
// made perpendicular to the normal.
Eigen::Matrix3d direction_basis(const Eigen::Vector3d& normal, const Eigen::Vector3d& thumb, const std::string& what,
                                const std::string& source) {
  const Eigen::Vector3d n = normal.normalized();
  Eigen::Vector3d t = thumb - thumb.dot(n) * n;
  VG_CHECK(t.norm() > 1e-6, "hand YAML " << source << ": " << what << ": normal and thumb must not be parallel");
  t.normalize();
  Eigen::Matrix3d b;
  b << n, t, n.cross(t);
  return b;
}

// The YAML's optional 'grasp_vector' map: {version: 1} or {version: 2, side: {normal, thumb},
// overhead: {normal, thumb}}, directions in the object frame at zero angles.
GraspVectorConvention read_grasp_vector(YAML::Node gv, const PalmFrame& palm, const std::string& source) {
  GraspVectorConvention c;
  if (!gv) return c;
  VG_CHECK(gv.IsMap(), "hand YAML " << source << ": 'grasp_vector' must be a map {version, side, overhead}");
  for (const auto& kv : gv) {
    const std::string key = kv.first.as<std::string>();
    VG_CHECK(key == "version" || key == "side" || key == "overhead",
             "hand YAML " << source << ": unknown key 'grasp_vector." << key << "' (expected version, side, overhead)");
  }
  c.version = yaml_get<int>(gv["version"], "grasp_vector.version", source);
  VG_CHECK(c.version == 1 || c.version == 2,
           "hand YAML " << source << ": grasp_vector.version is " << c.version << ", expected 1 or 2");
  if (c.version == 1) {
    VG_CHECK(!gv["side"] && !gv["overhead"],
             "hand YAML " << source << ": grasp vector version 1 has no canonical rotations (side, overhead)");
    return c;
  }
  const Eigen::Matrix3d palm_basis = direction_basis(palm.normal, palm.thumb, "palm", source);
  for (int t = 0; t < kNumGraspTypes; ++t) {
    const std::string name = grasp_type_name(static_cast<GraspType>(t));
    YAML::Node d = gv[name];
    VG_CHECK(d && d.IsMap(),
             "hand YAML " << source << ": grasp vector version 2 needs 'grasp_vector." << name << ": {normal, thumb}'");
    const std::string key = "grasp_vector." + name;
    const Eigen::Matrix3d object_basis =
        direction_basis(yaml_direction(d["normal"], key + ".normal", source),
                        yaml_direction(d["thumb"], key + ".thumb", source), key, source);
    c.canonical[static_cast<size_t>(t)] = object_basis * palm_basis.transpose();
  }
  return c;
}

// ---- fingers and actuated joint order ----

// The actuated joints in the order the YAML first names them (HandModel::joints_): each revolute
// joint of the URDF is added once, with its limits (radians), and marks its child link.
class JointOrder {
 public:
  JointOrder(const UrdfIndex& index, const std::string& source, std::vector<HandJoint>* joints,
             std::vector<HandLink>* links)
      : index_(index), source_(source), joints_(*joints), links_(*links) {}

  // Throws, naming `where` in the YAML, unless the URDF has a revolute joint `jname`.
  void require_revolute(const std::string& jname, const std::string& where) const {
    VG_CHECK(index_.revolute.count(jname), "hand YAML " << source_ << ": " << where << " names joint '" << jname
                                                        << "', which the URDF lacks (or is not "
                                                           "revolute)");
  }

  // Index of revolute joint `jname` among the actuated joints, adding it when it is new.
  int add(const std::string& jname) {
    if (joint_of_.count(jname)) return joint_of_.at(jname);
    const urdf::Joint& j = *index_.revolute.at(jname);
    HandJoint hj;
    hj.name = jname;
    hj.link = index_.link_of.at(j.child_link_name);
    if (j.type == urdf::Joint::CONTINUOUS || !j.limits) {
      hj.lower = -M_PI;
      hj.upper = M_PI;
    } else {
      hj.lower = j.limits->lower;
      hj.upper = j.limits->upper;
      hj.effort = j.limits->effort;
    }
    VG_CHECK(std::isfinite(hj.lower) && std::isfinite(hj.upper) && std::isfinite(hj.effort) && hj.effort >= 0,
             "hand URDF of " << source_ << ": joint '" << jname << "' has limits " << hj.lower << ".." << hj.upper
                             << " and effort " << hj.effort << ", expected finite numbers and effort >= 0");
    VG_CHECK(hj.lower <= hj.upper, "hand URDF of " << source_ << ": joint '" << jname << "' has lower limit "
                                                   << hj.lower << " > upper " << hj.upper);
    int idx = static_cast<int>(joints_.size());
    joint_of_[jname] = idx;
    links_[hj.link].joint = idx;
    joints_.push_back(hj);
    return idx;
  }

  // Index of joint `jname` among the actuated joints, -1 when it has not been added.
  int index(const std::string& jname) const {
    const auto it = joint_of_.find(jname);
    return it == joint_of_.end() ? -1 : it->second;
  }
  const std::vector<HandJoint>& joints() const { return joints_; }

 private:
  const UrdfIndex& index_;
  const std::string& source_;
  std::vector<HandJoint>& joints_;
  std::vector<HandLink>& links_;
  std::map<std::string, int> joint_of_;  // joint name → index into joints_
};

// Finger f's closing joints and speeds (rad per unit closing time) from its 'closing' map, in
// the finger's palm-outwards joint order; every key must be one of f's joints.
void read_closing(YAML::Node cl, const std::string& source, const JointOrder& joints, Finger* f) {
  VG_CHECK(cl && cl.IsMap() && cl.size() > 0,
           "hand YAML " << source << ": finger '" << f->name << "' has no 'closing' map");
  for (int ji : f->joints) {  // keep palm-outwards order
    const std::string& jname = joints.joints()[ji].name;
    if (cl[jname]) {
      f->closing.push_back(ji);
      f->speeds.push_back(yaml_get<double>(cl[jname], "closing speed of '" + jname + "'", source));
      VG_CHECK(f->speeds.back() > 0, "hand YAML " << source << ": closing speed of '" << jname << "' must be > 0");
    }
  }
  for (const auto& kv : cl) {
    const std::string jname = yaml_get<std::string>(kv.first, "closing of finger '" + f->name + "'", source);
    joints.require_revolute(jname, "closing of finger '" + f->name + "'");
    VG_CHECK(
        std::find(f->joints.begin(), f->joints.end(), joints.index(jname)) != f->joints.end(),
        "hand YAML " << source << ": closing joint '" << jname << "' is not among finger '" << f->name << "''s joints");
  }
}

// The YAML's 'fingers' list: names, joints (adding them to the actuated order), closing joints
// and speeds. The fingers' links are filled later (assign_finger_links).
std::vector<Finger> read_fingers(YAML::Node fingers, const std::string& source, JointOrder* joints) {
  VG_CHECK(fingers && fingers.IsSequence() && fingers.size() > 0, "hand YAML " << source << ": missing list 'fingers'");
  std::vector<Finger> out;
  for (const auto& fn : fingers) {
    Finger f;
    f.name = yaml_get<std::string>(fn["name"], "fingers[].name", source);
    YAML::Node js = fn["joints"];
    VG_CHECK(js && js.IsSequence() && js.size() > 0,
             "hand YAML " << source << ": finger '" << f.name << "' has no 'joints' list");
    for (const auto& jn : js) {
      const std::string jname = yaml_get<std::string>(jn, "fingers[].joints[]", source);
      joints->require_revolute(jname, "finger '" + f.name + "'");
      f.joints.push_back(joints->add(jname));
    }
    read_closing(fn["closing"], source, *joints, &f);
    out.push_back(f);
  }
  return out;
}

// Adds the revolute joints no finger named, in link order.
void add_remaining_joints(const std::vector<HandLink>& links, const UrdfIndex& index, JointOrder* joints) {
  for (const HandLink& l : links) {
    for (const auto& kv : index.revolute) {
      if (kv.second->child_link_name == l.name) joints->add(kv.first);
    }
  }
}

// ---- ancestors and finger membership ----

// Each link's actuated ancestor joints, root first (links are parents before children).
void set_ancestors(std::vector<HandLink>* links) {
  for (size_t i = 0; i < links->size(); ++i) {
    HandLink& l = (*links)[i];
    if (l.parent >= 0) l.ancestors = (*links)[l.parent].ancestors;
    if (l.joint >= 0) l.ancestors.push_back(l.joint);
  }
}

// Checks that each finger's joints form a chain, and gives it the links its first joint moves
// (Finger::links, HandLink::finger); a link on two fingers throws.
void assign_finger_links(const std::vector<HandJoint>& joints, const std::string& source, std::vector<Finger>* fingers,
                         std::vector<HandLink>* links) {
  for (size_t fi = 0; fi < fingers->size(); ++fi) {
    Finger& f = (*fingers)[fi];
    for (size_t k = 1; k < f.joints.size(); ++k) {
      const HandLink& l = (*links)[joints[f.joints[k]].link];
      VG_CHECK(std::find(l.ancestors.begin(), l.ancestors.end(), f.joints[k - 1]) != l.ancestors.end(),
               "hand YAML " << source << ": joints of finger '" << f.name << "' do not form a chain ('"
                            << joints[f.joints[k - 1]].name << "' does not move '" << joints[f.joints[k]].name << "')");
    }
    for (size_t li = 0; li < links->size(); ++li) {
      HandLink& l = (*links)[li];
      if (std::find(l.ancestors.begin(), l.ancestors.end(), f.joints[0]) != l.ancestors.end()) {
        VG_CHECK(l.finger < 0, "hand YAML " << source << ": link '" << l.name << "' belongs to two fingers");
        l.finger = static_cast<int>(fi);
        f.links.push_back(static_cast<int>(li));
      }
    }
  }
}

// ---- preshape joints ----

// The YAML's 'preshape' list: grasp-vector entries 6 + k, each a joint (added to the actuated
// order) with its planning range in radians.
std::vector<PreshapeJoint> read_preshape(YAML::Node pre, const std::string& source, JointOrder* joints) {
  VG_CHECK(pre && pre.IsSequence(), "hand YAML " << source << ": missing list 'preshape'");
  std::vector<PreshapeJoint> out;
  for (const auto& pn : pre) {
    PreshapeJoint p;
    p.name = yaml_get<std::string>(pn["name"], "preshape[].name", source);
    std::string jname = yaml_get<std::string>(pn["joint"], "preshape[].joint", source);
    joints->require_revolute(jname, "preshape joint '" + p.name + "'");
    p.joint = joints->add(jname);
    p.lower = yaml_get<double>(pn["lower"], "preshape[].lower", source);
    p.upper = yaml_get<double>(pn["upper"], "preshape[].upper", source);
    VG_CHECK(p.lower <= p.upper, "hand YAML " << source << ": preshape joint '" << p.name << "' has lower " << p.lower
                                              << " > upper " << p.upper);
    out.push_back(p);
  }
  return out;
}

}  // namespace

std::shared_ptr<const HandModel> HandModel::load(const std::string& yaml_path) {
  std::string yaml_text = read_text_file(yaml_path, "hand YAML");
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    VG_FAIL("hand YAML " << yaml_path << ": does not parse: " << e.what());
  }
  std::string urdf_rel = yaml_get<std::string>(root["urdf"], "urdf", yaml_path);
  std::string urdf_path = urdf_rel.empty() || urdf_rel[0] == '/' ? urdf_rel : directory_of(yaml_path) + "/" + urdf_rel;
  std::string urdf_text = read_text_file(urdf_path, "hand URDF");
  return from_strings(urdf_text, yaml_text, yaml_path + " (URDF " + urdf_path + ")");
}

std::shared_ptr<const HandModel> HandModel::from_strings(const std::string& urdf_xml, const std::string& hand_yaml,
                                                         const std::string& source) {
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_urdf(urdf_xml, source);
  YAML::Node y = parse_hand_yaml(hand_yaml, source);

  std::shared_ptr<HandModel> model(new HandModel());
  HandModel& m = *model;
  try {  // yaml-cpp's own errors where the YAML's shape is not the expected one (a scalar indexed)
    m.name_ = y["name"] ? yaml_get<std::string>(y["name"], "name", source) : urdf_model->getName();
    UrdfIndex urdf_index;
    read_links(*urdf_model, source, &urdf_index, &m.links_, &m.shapes_);
    m.palm_ = read_palm(y["palm"], urdf_index, m.links_, source);
    m.grasp_vector_ = read_grasp_vector(y["grasp_vector"], m.palm_, source);
    JointOrder joints(urdf_index, source, &m.joints_, &m.links_);
    m.fingers_ = read_fingers(y["fingers"], source, &joints);
    add_remaining_joints(m.links_, urdf_index, &joints);
    set_ancestors(&m.links_);
    assign_finger_links(m.joints_, source, &m.fingers_, &m.links_);
    m.preshape_ = read_preshape(y["preshape"], source, &joints);
  } catch (const YAML::Exception& e) {
    VG_FAIL("hand YAML " << source << ": " << e.what());
  }
  return model;
}

Eigen::VectorXd HandModel::lower_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].lower;
  return v;
}

Eigen::VectorXd HandModel::effort_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].effort;
  return v;
}

Eigen::VectorXd HandModel::upper_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].upper;
  return v;
}

Eigen::VectorXd HandModel::clamp_to_limits(const Eigen::VectorXd& q) const {
  VG_CHECK(q.size() == num_joints(),
           "hand " << name_ << ": joint vector has " << q.size() << " values, expected " << num_joints());
  return q.cwiseMax(lower_limits()).cwiseMin(upper_limits());
}

int HandModel::joint_index(const std::string& name) const {
  for (int j = 0; j < num_joints(); ++j)
    if (joints_[j].name == name) return j;
  VG_FAIL("hand " << name_ << ": no joint named '" << name << "'");
}

int HandModel::link_index(const std::string& name) const {
  for (int l = 0; l < num_links(); ++l)
    if (links_[l].name == name) return l;
  VG_FAIL("hand " << name_ << ": no link named '" << name << "'");
}

std::vector<std::string> HandModel::joint_names() const {
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  return names;
}

void HandModel::forward_kinematics(const Eigen::Isometry3d& frame_from_palm, const Eigen::VectorXd& q,
                                   HandWorkspace* ws) const {
  VG_CHECK(q.size() == num_joints(),
           "hand " << name_ << ": joint vector has " << q.size() << " values, expected " << num_joints());
  ws->link_poses.resize(links_.size());
  ws->shape_poses.resize(shapes_.size());
  for (size_t i = 0; i < links_.size(); ++i) {
    const HandLink& l = links_[i];
    if (l.parent < 0) {
      ws->link_poses[i] = frame_from_palm;
    } else {
      Eigen::Isometry3d t = ws->link_poses[l.parent] * l.parent_from_joint;
      if (l.joint >= 0) t.linear() = t.linear() * Eigen::AngleAxisd(q[l.joint], l.axis).toRotationMatrix();
      ws->link_poses[i] = t;
    }
  }
  for (size_t s = 0; s < shapes_.size(); ++s)
    ws->shape_poses[s] = ws->link_poses[shapes_[s].link] * shapes_[s].link_from_shape;
}

std::vector<Eigen::Isometry3d> HandModel::link_poses(const Eigen::Isometry3d& frame_from_palm,
                                                     const Eigen::VectorXd& q) const {
  HandWorkspace ws;
  forward_kinematics(frame_from_palm, q, &ws);
  return ws.link_poses;
}

}  // namespace voxgrasp
