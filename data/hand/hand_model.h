// A multi-fingered hand: kinematic tree, joint limits and primitive collision geometry from a URDF,
// plus the grasp-specific facts (palm frame, preshape joints, fingers, closing joints and speeds)
// from a small YAML next to it. The model is immutable and shared (std::shared_ptr<const
// HandModel>); per-query buffers live in a HandWorkspace, so queries are thread-safe.
//
// The hand YAML's optional 'grasp_vector' map sets the grasp vector's version and, for version 2,
// each grasp type's canonical palm rotation by the object-frame directions of the palm's normal
// and thumb (configs/hands/allegro.yaml).
//
// Nothing here is specific to one hand: configs/hands/allegro_right.urdf and
// configs/hands/allegro.yaml describe the default right Allegro hand.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "data/hand/grasp_type.h"

namespace voxgrasp {

// One primitive collision shape attached to a link (URDF <collision>).
struct HandShape {
  enum class Kind { kBox, kSphere };
  Kind kind = Kind::kBox;
  int link = -1;  // index into HandModel::links()
  Eigen::Isometry3d link_from_shape = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // box half sizes, metres
  double radius = 0.0;                                     // sphere radius, metres
  double bounding_radius = 0.0;  // radius of a sphere about the shape centre holding the shape
};

struct HandLink {
  std::string name;
  int parent = -1;  // parent link index, -1 for the root (the palm)
  int joint = -1;   // actuated joint index between parent and this link, -1 if fixed/root
  Eigen::Isometry3d parent_from_joint = Eigen::Isometry3d::Identity();  // URDF joint origin
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                      // unit joint axis in the joint (= link) frame
  std::vector<int> shapes;                                              // indices into HandModel::shapes()
  std::vector<int> ancestors;  // actuated joints between the root and this link, root first
  int finger = -1;             // index into HandModel::fingers(), -1 for links on no finger
};

struct HandJoint {
  std::string name;     // URDF joint name
  int link = -1;        // the child link this joint moves
  double lower = 0.0;   // radians
  double upper = 0.0;   // radians
  double effort = 0.0;  // N·m, the URDF's <limit effort>; 0 when the URDF gives none
};

// A preshape joint: entry 6 + k of the grasp vector.
struct PreshapeJoint {
  std::string name;    // short name from the YAML (e.g. "index0")
  int joint = -1;      // actuated joint index
  double lower = 0.0;  // sampling / planning range, radians (may exceed the URDF limits)
  double upper = 0.0;
};

struct Finger {
  std::string name;
  std::vector<int> joints;     // actuated joints, palm outwards
  std::vector<int> closing;    // the joints that move when closing, palm outwards
  std::vector<double> speeds;  // closing speed per closing joint, rad per unit closing time
  std::vector<int> links;      // links moved by the finger's joints
};

// The palm frame: the 14-D grasp vector's pose is the pose of `link` in the object frame.
struct PalmFrame {
  int link = 0;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();   // out of the palm (link frame)
  Eigen::Vector3d fingers = Eigen::Vector3d::UnitZ();  // palm towards finger tips
  Eigen::Vector3d thumb = Eigen::Vector3d::UnitY();    // towards the thumb side
  Eigen::Vector3d center = Eigen::Vector3d::Zero();    // centre of the palm surface, metres
};

// How θ's angles give the palm rotation (DESIGN.md "Grasp vector version 2"): R = C_type ·
// Rz(yaw)·Ry(pitch)·Rx(roll), C_type = canonical[type] (object_from_palm at zero angles). A hand
// YAML without 'grasp_vector' is version 1: both canonical rotations are the identity.
struct GraspVectorConvention {
  int version = 1;
  std::array<Eigen::Matrix3d, kNumGraspTypes> canonical{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity()};
};

// Per-query buffers (one per thread). Poses are in whatever frame the palm pose was given in.
struct HandWorkspace {
  std::vector<Eigen::Isometry3d> link_poses;   // [L] frame_from_link
  std::vector<Eigen::Isometry3d> shape_poses;  // [S] frame_from_shape
};

class HandModel {
 public:
  // Loads the hand YAML at `yaml_path`; its `urdf` key names the URDF (relative to the YAML).
  // Throws voxgrasp::Error naming the file for a URDF that does not parse, a YAML naming a joint
  // or link the URDF lacks, or a malformed YAML.
  static std::shared_ptr<const HandModel> load(const std::string& yaml_path);
  // The same from texts (`source` names them in errors).
  static std::shared_ptr<const HandModel> from_strings(const std::string& urdf_xml, const std::string& hand_yaml,
                                                       const std::string& source = "<hand>");

  const std::string& name() const { return name_; }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_preshape() const { return static_cast<int>(preshape_.size()); }
  // Size of the grasp vector: 6 (palm position, roll-pitch-yaw) + preshape joints (14 for Allegro).
  int grasp_dims() const { return 6 + num_preshape(); }

  const std::vector<HandJoint>& joints() const { return joints_; }
  const std::vector<HandLink>& links() const { return links_; }
  const std::vector<HandShape>& shapes() const { return shapes_; }
  const std::vector<PreshapeJoint>& preshape() const { return preshape_; }
  const std::vector<Finger>& fingers() const { return fingers_; }
  const PalmFrame& palm() const { return palm_; }
  const GraspVectorConvention& grasp_vector() const { return grasp_vector_; }
  int grasp_vector_version() const { return grasp_vector_.version; }
  const Eigen::Matrix3d& canonical_rotation(GraspType type) const {
    return grasp_vector_.canonical[static_cast<size_t>(type)];
  }

  // URDF joint limits as vectors [J] (radians).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  // URDF effort limits [J] (N·m; 0 where the URDF gives none).
  Eigen::VectorXd effort_limits() const;
  // Joint angles clamped to the URDF limits.
  Eigen::VectorXd clamp_to_limits(const Eigen::VectorXd& q) const;
  // Index of a joint / link by URDF name; throws naming the name when absent.
  int joint_index(const std::string& name) const;
  int link_index(const std::string& name) const;
  std::vector<std::string> joint_names() const;

  // Forward kinematics: `frame_from_palm` is the palm link's pose (metres) in any frame (object,
  // world); `q` [J] the joint angles (radians). Fills ws->link_poses and ws->shape_poses in that
  // frame. Throws if q has the wrong size.
  void forward_kinematics(const Eigen::Isometry3d& frame_from_palm, const Eigen::VectorXd& q, HandWorkspace* ws) const;
  // Pose of every link (convenience over forward_kinematics).
  std::vector<Eigen::Isometry3d> link_poses(const Eigen::Isometry3d& frame_from_palm, const Eigen::VectorXd& q) const;

 private:
  HandModel() = default;

  std::string name_;
  std::vector<HandLink> links_;    // parents before children, links_[0] = root
  std::vector<HandJoint> joints_;  // actuated (revolute) joints: fingers in YAML order, then others
  std::vector<HandShape> shapes_;
  std::vector<PreshapeJoint> preshape_;
  std::vector<Finger> fingers_;
  PalmFrame palm_;
  GraspVectorConvention grasp_vector_;
};

}  // namespace voxgrasp
