// HandModel: URDF (urdfdom) + hand YAML (yaml-cpp) → an immutable kinematic tree with primitive
// collision shapes. urdfdom stays inside this file.
#include "data/hand_model.h"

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
  try {
    return Eigen::Vector3d(n[0].as<double>(), n[1].as<double>(), n[2].as<double>());
  } catch (const YAML::Exception&) {
    VG_FAIL("hand YAML " << source << ": '" << key << "' must be a list of 3 numbers");
  }
}

template <typename T>
T yaml_get(const YAML::Node& n, const std::string& key, const std::string& source) {
  VG_CHECK(n && !n.IsNull(), "hand YAML " << source << ": missing key '" << key << "'");
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    VG_FAIL("hand YAML " << source << ": key '" << key << "' has the wrong type");
  }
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
  std::string urdf_path = urdf_rel.empty() || urdf_rel[0] == '/'
                              ? urdf_rel
                              : directory_of(yaml_path) + "/" + urdf_rel;
  std::string urdf_text = read_text_file(urdf_path, "hand URDF");
  return from_strings(urdf_text, yaml_text, yaml_path + " (URDF " + urdf_path + ")");
}

std::shared_ptr<const HandModel> HandModel::from_strings(const std::string& urdf_xml,
                                                         const std::string& hand_yaml,
                                                         const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    VG_FAIL("hand URDF of " << source << ": does not parse: " << e.what());
  }
  VG_CHECK(urdf_model && urdf_model->getRoot(),
           "hand URDF of " << source << ": does not parse as a URDF robot (see the parser's "
                           "message above)");
  YAML::Node y;
  try {
    y = YAML::Load(hand_yaml);
  } catch (const YAML::Exception& e) {
    VG_FAIL("hand YAML " << source << ": does not parse: " << e.what());
  }
  VG_CHECK(y.IsMap(), "hand YAML " << source << ": expected a map at the top level");

  std::shared_ptr<HandModel> model(new HandModel());
  HandModel& m = *model;
  m.name_ = y["name"] ? y["name"].as<std::string>() : urdf_model->getName();

  // ---- links, breadth first from the root (parents before children) ----
  std::map<std::string, int> link_of;
  std::map<std::string, urdf::JointConstSharedPtr> revolute;  // joint name → joint
  std::deque<urdf::LinkConstSharedPtr> queue{urdf_model->getRoot()};
  while (!queue.empty()) {
    urdf::LinkConstSharedPtr l = queue.front();
    queue.pop_front();
    HandLink link;
    link.name = l->name;
    if (l->parent_joint) {
      const urdf::Joint& j = *l->parent_joint;
      VG_CHECK(link_of.count(j.parent_link_name),
               "hand URDF of " << source << ": link '" << l->name << "' has unknown parent");
      link.parent = link_of.at(j.parent_link_name);
      link.parent_from_joint = to_isometry(j.parent_to_joint_origin_transform);
      if (j.type == urdf::Joint::REVOLUTE || j.type == urdf::Joint::CONTINUOUS) {
        Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        VG_CHECK(axis.norm() > 1e-9, "hand URDF of " << source << ": joint '" << j.name
                                                    << "' has a zero axis");
        link.axis = axis.normalized();
        revolute[j.name] = l->parent_joint;
      } else {
        VG_CHECK(j.type == urdf::Joint::FIXED,
                 "hand URDF of " << source << ": joint '" << j.name
                                 << "' is neither revolute nor fixed (only those are supported)");
      }
    }
    int index = static_cast<int>(m.links_.size());
    link_of[l->name] = index;
    // collision shapes
    std::vector<urdf::CollisionSharedPtr> collisions = l->collision_array;
    if (collisions.empty() && l->collision) collisions.push_back(l->collision);
    for (const auto& c : collisions) {
      if (!c || !c->geometry) continue;
      HandShape s;
      s.link = index;
      s.link_from_shape = to_isometry(c->origin);
      if (c->geometry->type == urdf::Geometry::BOX) {
        const auto& b = static_cast<const urdf::Box&>(*c->geometry);
        s.kind = HandShape::Kind::kBox;
        s.half_extents = 0.5 * Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
        s.bounding_radius = s.half_extents.norm();
      } else if (c->geometry->type == urdf::Geometry::SPHERE) {
        const auto& sp = static_cast<const urdf::Sphere&>(*c->geometry);
        s.kind = HandShape::Kind::kSphere;
        s.radius = sp.radius;
        s.bounding_radius = sp.radius;
      } else {
        VG_FAIL("hand URDF of " << source << ": link '" << l->name
                                << "' has a collision geometry other than box or sphere");
      }
      link.shapes.push_back(static_cast<int>(m.shapes_.size()));
      m.shapes_.push_back(s);
    }
    m.links_.push_back(link);
    std::vector<urdf::LinkSharedPtr> children = l->child_links;
    std::sort(children.begin(), children.end(),
              [](const urdf::LinkSharedPtr& a, const urdf::LinkSharedPtr& b) { return a->name < b->name; });
    for (const auto& c : children) queue.push_back(c);
  }

  // ---- palm frame ----
  YAML::Node palm = y["palm"];
  VG_CHECK(palm && palm.IsMap(), "hand YAML " << source << ": missing map 'palm'");
  std::string palm_link = yaml_get<std::string>(palm["link"], "palm.link", source);
  VG_CHECK(link_of.count(palm_link), "hand YAML " << source << ": palm link '" << palm_link
                                                  << "' is not a link of the URDF");
  VG_CHECK(link_of.at(palm_link) == 0, "hand YAML " << source << ": palm link '" << palm_link
                                                    << "' must be the URDF's root link ('"
                                                    << m.links_[0].name << "')");
  m.palm_.link = 0;
  m.palm_.normal = yaml_vec3(palm["normal"], "palm.normal", source).normalized();
  m.palm_.fingers = yaml_vec3(palm["fingers"], "palm.fingers", source).normalized();
  m.palm_.thumb = yaml_vec3(palm["thumb"], "palm.thumb", source).normalized();
  m.palm_.center = palm["center"] ? yaml_vec3(palm["center"], "palm.center", source)
                                  : Eigen::Vector3d::Zero();
  VG_CHECK(std::abs(m.palm_.normal.dot(m.palm_.fingers)) < 1e-6,
           "hand YAML " << source << ": palm.normal and palm.fingers must be perpendicular");

  // ---- fingers and actuated joint order ----
  auto revolute_joint = [&](const std::string& jname, const std::string& where) {
    VG_CHECK(revolute.count(jname), "hand YAML " << source << ": " << where << " names joint '"
                                                 << jname << "', which the URDF lacks (or is not "
                                                 "revolute)");
    return revolute.at(jname);
  };
  std::map<std::string, int> joint_of;
  auto add_joint = [&](const std::string& jname) {
    if (joint_of.count(jname)) return joint_of.at(jname);
    const urdf::Joint& j = *revolute.at(jname);
    HandJoint hj;
    hj.name = jname;
    hj.link = link_of.at(j.child_link_name);
    if (j.type == urdf::Joint::CONTINUOUS || !j.limits) {
      hj.lower = -M_PI;
      hj.upper = M_PI;
    } else {
      hj.lower = j.limits->lower;
      hj.upper = j.limits->upper;
    }
    VG_CHECK(hj.lower <= hj.upper, "hand URDF of " << source << ": joint '" << jname
                                                   << "' has lower limit " << hj.lower
                                                   << " > upper " << hj.upper);
    int idx = static_cast<int>(m.joints_.size());
    joint_of[jname] = idx;
    m.links_[hj.link].joint = idx;
    m.joints_.push_back(hj);
    return idx;
  };
  YAML::Node fingers = y["fingers"];
  VG_CHECK(fingers && fingers.IsSequence() && fingers.size() > 0,
           "hand YAML " << source << ": missing list 'fingers'");
  for (const auto& fn : fingers) {
    Finger f;
    f.name = yaml_get<std::string>(fn["name"], "fingers[].name", source);
    YAML::Node js = fn["joints"];
    VG_CHECK(js && js.IsSequence() && js.size() > 0,
             "hand YAML " << source << ": finger '" << f.name << "' has no 'joints' list");
    for (const auto& jn : js) {
      std::string jname = jn.as<std::string>();
      revolute_joint(jname, "finger '" + f.name + "'");
      f.joints.push_back(add_joint(jname));
    }
    YAML::Node cl = fn["closing"];
    VG_CHECK(cl && cl.IsMap() && cl.size() > 0,
             "hand YAML " << source << ": finger '" << f.name << "' has no 'closing' map");
    for (int ji : f.joints) {  // keep palm-outwards order
      const std::string& jname = m.joints_[ji].name;
      if (cl[jname]) {
        f.closing.push_back(ji);
        f.speeds.push_back(cl[jname].as<double>());
        VG_CHECK(f.speeds.back() > 0, "hand YAML " << source << ": closing speed of '" << jname
                                                   << "' must be > 0");
      }
    }
    for (const auto& kv : cl) {
      std::string jname = kv.first.as<std::string>();
      revolute_joint(jname, "closing of finger '" + f.name + "'");
      VG_CHECK(std::find(f.joints.begin(), f.joints.end(), joint_of.at(jname)) != f.joints.end(),
               "hand YAML " << source << ": closing joint '" << jname << "' is not among finger '"
                            << f.name << "''s joints");
    }
    m.fingers_.push_back(f);
  }
  // Remaining revolute joints in link order.
  for (const HandLink& l : m.links_) {
    for (const auto& kv : revolute) {
      if (kv.second->child_link_name == l.name) add_joint(kv.first);
    }
  }

  // ---- ancestors and finger membership ----
  for (size_t i = 0; i < m.links_.size(); ++i) {
    HandLink& l = m.links_[i];
    if (l.parent >= 0) l.ancestors = m.links_[l.parent].ancestors;
    if (l.joint >= 0) l.ancestors.push_back(l.joint);
  }
  for (size_t fi = 0; fi < m.fingers_.size(); ++fi) {
    Finger& f = m.fingers_[fi];
    for (size_t k = 1; k < f.joints.size(); ++k) {
      const HandLink& l = m.links_[m.joints_[f.joints[k]].link];
      VG_CHECK(std::find(l.ancestors.begin(), l.ancestors.end(), f.joints[k - 1]) != l.ancestors.end(),
               "hand YAML " << source << ": joints of finger '" << f.name << "' do not form a chain ('"
                            << m.joints_[f.joints[k - 1]].name << "' does not move '"
                            << m.joints_[f.joints[k]].name << "')");
    }
    for (size_t li = 0; li < m.links_.size(); ++li) {
      HandLink& l = m.links_[li];
      if (std::find(l.ancestors.begin(), l.ancestors.end(), f.joints[0]) != l.ancestors.end()) {
        VG_CHECK(l.finger < 0, "hand YAML " << source << ": link '" << l.name
                                            << "' belongs to two fingers");
        l.finger = static_cast<int>(fi);
        f.links.push_back(static_cast<int>(li));
      }
    }
  }

  // ---- preshape joints ----
  YAML::Node pre = y["preshape"];
  VG_CHECK(pre && pre.IsSequence(), "hand YAML " << source << ": missing list 'preshape'");
  for (const auto& pn : pre) {
    PreshapeJoint p;
    p.name = yaml_get<std::string>(pn["name"], "preshape[].name", source);
    std::string jname = yaml_get<std::string>(pn["joint"], "preshape[].joint", source);
    revolute_joint(jname, "preshape joint '" + p.name + "'");
    p.joint = add_joint(jname);
    p.lower = yaml_get<double>(pn["lower"], "preshape[].lower", source);
    p.upper = yaml_get<double>(pn["upper"], "preshape[].upper", source);
    VG_CHECK(p.lower <= p.upper, "hand YAML " << source << ": preshape joint '" << p.name
                                              << "' has lower " << p.lower << " > upper " << p.upper);
    m.preshape_.push_back(p);
  }
  return model;
}

Eigen::VectorXd HandModel::lower_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].lower;
  return v;
}

Eigen::VectorXd HandModel::upper_limits() const {
  Eigen::VectorXd v(num_joints());
  for (int j = 0; j < num_joints(); ++j) v[j] = joints_[j].upper;
  return v;
}

Eigen::VectorXd HandModel::clamp_to_limits(const Eigen::VectorXd& q) const {
  VG_CHECK(q.size() == num_joints(), "hand " << name_ << ": joint vector has " << q.size()
                                             << " values, expected " << num_joints());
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

void HandModel::forward_kinematics(const Eigen::Isometry3d& frame_from_palm,
                                   const Eigen::VectorXd& q, HandWorkspace* ws) const {
  VG_CHECK(q.size() == num_joints(), "hand " << name_ << ": joint vector has " << q.size()
                                             << " values, expected " << num_joints());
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
