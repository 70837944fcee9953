// Grasp configurations: the grasp vector θ (DESIGN.md, 14 values for the Allegro hand)
//   [x, y, z, roll, pitch, yaw, preshape joints...]   palm pose in the object frame, metres and
//   radians, R = C_type · Rz(yaw)·Ry(pitch)·Rx(roll) (static x-y-z Euler angles relative to the
//   grasp type's canonical palm rotation C_type, HandModel::canonical_rotation; identity in
//   version 1 of the grasp vector),
// its expansion into a palm pose plus all joint angles (the non-preshape joints are 0), and the
// grasp JSON file (DESIGN.md "Plans (JSON)").
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>

#include "data/hand/grasp_type.h"
#include "data/hand/hand_model.h"

namespace voxgrasp {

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

// θ [hand.grasp_dims()] of a grasp of `type` → palm pose + joints (non-preshape joints 0). Throws
// on a wrong size.
GraspConfig grasp_from_vector(const HandModel& hand, const Eigen::VectorXd& theta, GraspType type);
// Palm pose + preshape joints → θ (angles relative to grasp.type's canonical rotation).
Eigen::VectorXd grasp_to_vector(const HandModel& hand, const GraspConfig& grasp);
// θ's (roll, pitch, yaw) for the palm rotation `object_from_palm` of a grasp of `type`.
Eigen::Vector3d grasp_vector_angles(const HandModel& hand, const Eigen::Matrix3d& object_from_palm, GraspType type);
// θ of a grasp of `type` written in convention `from` → the same pose in convention `to` (only
// the angles change; e.g. a version-1 file's rows into version 2).
Eigen::VectorXd convert_grasp_vector(const Eigen::VectorXd& theta, GraspType type, const GraspVectorConvention& from,
                                     const GraspVectorConvention& to);
// The canonical rotations as files store them (grasps.h5 attribute canonical_rotations):
// "side: [r00, r01, ..., r22], overhead: [...]" (row-major object_from_palm at zero angles, 17
// significant digits); "" for version 1. The reader throws naming `source` for malformed text.
std::string canonical_rotations_text(const GraspVectorConvention& convention);
GraspVectorConvention grasp_vector_convention_from_text(int version, const std::string& text,
                                                        const std::string& source);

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
//   "grasp_vector_version": 2, "canonical_rotation": [9 numbers, row-major C_type],
//   "palm_pose": { "object": {"position": [x, y, z], "quaternion": {"qx":.., "qy":.., "qz":.., "qw":..}},
//                  "camera": {...} | null, "world": {...} | null },
//   "joints": {"joint_0.0": 0.1, ...}, "success_probability": .. | null, ... }
std::string grasp_record_to_json(const HandModel& hand, const GraspRecord& record);
void write_grasp_json(const std::string& path, const HandModel& hand, const GraspRecord& record);
// Strict reader: throws "grasp JSON F: config has 13 values, expected 14" and the like, naming
// the file and the field. A file without grasp_vector_version is version 1: its config's angles
// are converted to the hand's version. Joints named in "joints" must exist in the hand.
GraspRecord grasp_record_from_json(const std::string& text, const HandModel& hand,
                                   const std::string& source = "<text>");
GraspRecord read_grasp_json(const std::string& path, const HandModel& hand);

}  // namespace voxgrasp
