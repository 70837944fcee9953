// Grasp configurations: the grasp vector θ (DESIGN.md, 14 values for the Allegro hand)
//   [x, y, z, roll, pitch, yaw, preshape joints...]   palm pose in the object frame, metres and
//   radians, R = Rz(yaw)·Ry(pitch)·Rx(roll) (static x-y-z Euler angles),
// its expansion into a palm pose plus all joint angles (the non-preshape joints are 0), and the
// grasp JSON file (DESIGN.md "Plans (JSON)").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>

#include "data/hand/hand_model.h"

namespace voxgrasp {

enum class GraspType { kSide = 0, kOverhead = 1 };
const char* grasp_type_name(GraspType type);  // "side", "overhead"
// "side" or "overhead"; otherwise throws "<what> '<name>' (expected side or overhead)".
GraspType grasp_type_from_string(const std::string& name, const char* what);

// R = Rz(yaw)·Ry(pitch)·Rx(roll).
Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw);
// Inverse of rotation_from_rpy: (roll, pitch, yaw) with pitch in [-π/2, π/2], roll, yaw in (-π, π].
Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R);

// A grasp: the palm pose and every joint angle.
struct GraspConfig {
  Eigen::Isometry3d object_from_palm = Eigen::Isometry3d::Identity();  // palm pose, object frame, m
  Eigen::VectorXd joints;                                              // [J] radians, in HandModel::joints() order
  GraspType type = GraspType::kSide;
};

// θ [hand.grasp_dims()] → palm pose + joints (non-preshape joints 0). Throws on a wrong size.
GraspConfig grasp_from_vector(const HandModel& hand, const Eigen::VectorXd& theta, GraspType type = GraspType::kSide);
// Palm pose + preshape joints → θ.
Eigen::VectorXd grasp_to_vector(const HandModel& hand, const GraspConfig& grasp);
// Names of θ's entries: x, y, z, roll, pitch, yaw, then the preshape names.
std::vector<std::string> grasp_vector_names(const HandModel& hand);

// What a grasp JSON holds. The config is authoritative; the object-frame palm pose and the joint
// angles written next to it are derived from it. Optional fields are written as null when unset.
struct GraspRecord {
  std::string hand;        // hand name
  Eigen::VectorXd config;  // θ, [grasp_dims]
  GraspType type = GraspType::kSide;
  Eigen::VectorXd joints;                             // [J] all joint angles (from config when read without them)
  std::optional<Eigen::Isometry3d> camera_from_palm;  // palm pose in the camera frame
  std::optional<Eigen::Isometry3d> world_from_palm;   // palm pose in the world frame
  std::optional<double> success_probability;
  std::optional<double> prior_log_density;
  std::optional<int> iterations;
  std::optional<double> time_s;
  std::optional<std::string> outcome;  // simulator verdict, when known
};

GraspRecord make_grasp_record(const HandModel& hand, const GraspConfig& grasp);
GraspConfig record_to_grasp(const HandModel& hand, const GraspRecord& record);

// JSON text / file. Layout:
// { "hand": "allegro_right", "type": 0, "type_name": "side",
//   "config": [14 numbers], "config_names": [...],
//   "palm_pose": { "object": {"position": [x, y, z], "quaternion": {"qx":.., "qy":.., "qz":.., "qw":..}},
//                  "camera": {...} | null, "world": {...} | null },
//   "joints": {"joint_0.0": 0.1, ...}, "success_probability": .. | null, ... }
std::string grasp_record_to_json(const HandModel& hand, const GraspRecord& record);
void write_grasp_json(const std::string& path, const HandModel& hand, const GraspRecord& record);
// Strict reader: throws "grasp JSON F: config has 13 values, expected 14" and the like, naming
// the file and the field. Joints named in "joints" must exist in the hand.
GraspRecord grasp_record_from_json(const std::string& text, const HandModel& hand,
                                   const std::string& source = "<text>");
GraspRecord read_grasp_json(const std::string& path, const HandModel& hand);

}  // namespace voxgrasp
