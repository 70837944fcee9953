// Grasp vector ↔ palm pose and joints; grasp JSON written by hand and read with yaml-cpp (JSON is
// YAML flow style), checked field by field.
#include "data/hand/grasp_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

Eigen::Matrix3d rotation_from_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d rpy_from_rotation(const Eigen::Matrix3d& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  double sp = std::clamp(-R(2, 0), -1.0, 1.0);
  double pitch = std::asin(sp);
  double roll, yaw;
  if (std::abs(sp) < 1.0 - 1e-10) {
    roll = std::atan2(R(2, 1), R(2, 2));
    yaw = std::atan2(R(1, 0), R(0, 0));
  } else {  // gimbal lock: put everything into yaw
    roll = 0.0;
    yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return Eigen::Vector3d(roll, pitch, yaw);
}

GraspConfig grasp_from_vector(const HandModel& hand, const Eigen::VectorXd& theta, GraspType type) {
  VG_CHECK(theta.size() == hand.grasp_dims(),
           "grasp vector has " << theta.size() << " values, expected " << hand.grasp_dims());
  VG_CHECK(theta.allFinite(), "grasp vector has a non-finite value");
  GraspConfig g;
  g.object_from_palm = Eigen::Isometry3d::Identity();
  g.object_from_palm.translation() = theta.head<3>();
  g.object_from_palm.linear() = hand.canonical_rotation(type) * rotation_from_rpy(theta[3], theta[4], theta[5]);
  g.joints = Eigen::VectorXd::Zero(hand.num_joints());
  for (int k = 0; k < hand.num_preshape(); ++k) g.joints[hand.preshape()[k].joint] = theta[6 + k];
  g.type = type;
  return g;
}

Eigen::VectorXd grasp_to_vector(const HandModel& hand, const GraspConfig& grasp) {
  VG_CHECK(grasp.joints.size() == hand.num_joints(),
           "grasp has " << grasp.joints.size() << " joint angles, expected " << hand.num_joints());
  Eigen::VectorXd theta(hand.grasp_dims());
  theta.head<3>() = grasp.object_from_palm.translation();
  theta.segment<3>(3) = grasp_vector_angles(hand, grasp.object_from_palm.linear(), grasp.type);
  for (int k = 0; k < hand.num_preshape(); ++k) theta[6 + k] = grasp.joints[hand.preshape()[k].joint];
  return theta;
}

Eigen::Vector3d grasp_vector_angles(const HandModel& hand, const Eigen::Matrix3d& object_from_palm, GraspType type) {
  return rpy_from_rotation(hand.canonical_rotation(type).transpose() * object_from_palm);
}

Eigen::VectorXd convert_grasp_vector(const Eigen::VectorXd& theta, GraspType type, const GraspVectorConvention& from,
                                     const GraspVectorConvention& to) {
  VG_CHECK(theta.size() >= 6, "grasp vector has " << theta.size() << " values, expected at least 6");
  const auto t = static_cast<size_t>(type);
  const Eigen::Matrix3d R = from.canonical[t] * rotation_from_rpy(theta[3], theta[4], theta[5]);
  Eigen::VectorXd out = theta;
  out.segment<3>(3) = rpy_from_rotation(to.canonical[t].transpose() * R);
  return out;
}

std::string canonical_rotations_text(const GraspVectorConvention& convention) {
  if (convention.version < 2) return "";
  std::ostringstream os;
  os << std::setprecision(17);
  for (int t = 0; t < kNumGraspTypes; ++t) {
    os << (t ? ", " : "") << grasp_type_name(static_cast<GraspType>(t)) << ": [";
    const Eigen::Matrix3d& c = convention.canonical[static_cast<size_t>(t)];
    for (int i = 0; i < 9; ++i) os << (i ? ", " : "") << c(i / 3, i % 3);
    os << "]";
  }
  return os.str();
}

GraspVectorConvention grasp_vector_convention_from_text(int version, const std::string& text,
                                                        const std::string& source) {
  GraspVectorConvention c;
  c.version = version;
  VG_CHECK(version == 1 || version == 2, source << ": grasp vector version " << version << ", expected 1 or 2");
  if (version == 1) return c;
  YAML::Node n;
  try {
    n = YAML::Load("{" + text + "}");
  } catch (const YAML::Exception& e) {
    VG_FAIL(source << ": canonical_rotations '" << text << "' does not parse: " << e.what());
  }
  for (int t = 0; t < kNumGraspTypes; ++t) {
    const char* name = grasp_type_name(static_cast<GraspType>(t));
    const YAML::Node r = n[name];
    VG_CHECK(r && r.IsSequence() && r.size() == 9,
             source << ": canonical_rotations has no list of 9 numbers '" << name << "' (got '" << text << "')");
    Eigen::Matrix3d m;
    try {
      for (int i = 0; i < 9; ++i) m(i / 3, i % 3) = r[i].as<double>();
    } catch (const YAML::Exception&) {
      VG_FAIL(source << ": canonical_rotations." << name << " must hold numbers (got '" << text << "')");
    }
    VG_CHECK((m.transpose() * m - Eigen::Matrix3d::Identity()).norm() < 1e-6 && m.determinant() > 0.0,
             source << ": canonical_rotations." << name << " is not a rotation matrix");
    c.canonical[static_cast<size_t>(t)] = m;
  }
  return c;
}

std::vector<std::string> grasp_vector_names(const HandModel& hand) {
  std::vector<std::string> names = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (const auto& p : hand.preshape()) names.push_back(p.name);
  return names;
}

GraspRecord make_grasp_record(const HandModel& hand, const GraspConfig& grasp) {
  GraspRecord r;
  r.hand = hand.name();
  r.config = grasp_to_vector(hand, grasp);
  r.type = grasp.type;
  r.joints = grasp.joints;
  return r;
}

GraspConfig record_to_grasp(const HandModel& hand, const GraspRecord& record) {
  GraspConfig g = grasp_from_vector(hand, record.config, record.type);
  if (record.joints.size() == hand.num_joints()) {
    // Non-preshape joints from the record; preshape joints from the config.
    Eigen::VectorXd q = record.joints;
    for (int k = 0; k < hand.num_preshape(); ++k) q[hand.preshape()[k].joint] = record.config[6 + k];
    g.joints = q;
  }
  return g;
}

// ---- JSON writing ----
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string pose_json(const std::optional<Eigen::Isometry3d>& pose) {
  if (!pose) return "null";
  Eigen::Quaterniond q(pose->linear());
  q.normalize();
  const Eigen::Vector3d t = pose->translation();
  std::ostringstream os;
  os << "{\"position\": [" << num(t.x()) << ", " << num(t.y()) << ", " << num(t.z())
     << "], \"quaternion\": {\"qx\": " << num(q.x()) << ", \"qy\": " << num(q.y()) << ", \"qz\": " << num(q.z())
     << ", \"qw\": " << num(q.w()) << "}}";
  return os.str();
}

template <typename T>
std::string opt_json(const std::optional<T>& v) {
  if (!v) return "null";
  if constexpr (std::is_same_v<T, std::string>) return quoted(*v);
  else return num(static_cast<double>(*v));
}

}  // namespace

std::string grasp_record_to_json(const HandModel& hand, const GraspRecord& record) {
  VG_CHECK(record.config.size() == hand.grasp_dims(),
           "grasp JSON: config has " << record.config.size() << " values, expected " << hand.grasp_dims());
  GraspConfig g = record_to_grasp(hand, record);
  std::vector<std::string> names = grasp_vector_names(hand);
  std::ostringstream os;
  os << "{\n";
  os << "  \"hand\": " << quoted(record.hand.empty() ? hand.name() : record.hand) << ",\n";
  os << "  \"type\": " << static_cast<int>(record.type) << ",\n";
  os << "  \"type_name\": " << quoted(grasp_type_name(record.type)) << ",\n";
  os << "  \"config\": [";
  for (int i = 0; i < record.config.size(); ++i) os << (i ? ", " : "") << num(record.config[i]);
  os << "],\n  \"config_names\": [";
  for (size_t i = 0; i < names.size(); ++i) os << (i ? ", " : "") << quoted(names[i]);
  os << "],\n";
  // How the config's angles read: R = C · Rz(yaw)·Ry(pitch)·Rx(roll), C the type's canonical
  // rotation (row-major).
  os << "  \"grasp_vector_version\": " << hand.grasp_vector_version() << ",\n";
  const Eigen::Matrix3d& c = hand.canonical_rotation(record.type);
  os << "  \"canonical_rotation\": [";
  for (int i = 0; i < 9; ++i) os << (i ? ", " : "") << num(c(i / 3, i % 3));
  os << "],\n";
  os << "  \"palm_pose\": {\n";
  os << "    \"object\": " << pose_json(g.object_from_palm) << ",\n";
  os << "    \"camera\": " << pose_json(record.camera_from_palm) << ",\n";
  os << "    \"world\": " << pose_json(record.world_from_palm) << "\n  },\n";
  os << "  \"joints\": {";
  for (int j = 0; j < hand.num_joints(); ++j)
    os << (j ? ", " : "") << quoted(hand.joints()[j].name) << ": " << num(g.joints[j]);
  os << "},\n";
  os << "  \"success_probability\": " << opt_json(record.success_probability) << ",\n";
  os << "  \"prior_log_density\": " << opt_json(record.prior_log_density) << ",\n";
  os << "  \"iterations\": " << opt_json(record.iterations) << ",\n";
  os << "  \"time_s\": " << opt_json(record.time_s) << ",\n";
  os << "  \"outcome\": " << opt_json(record.outcome) << "\n";
  os << "}\n";
  return os.str();
}

void write_grasp_json(const std::string& path, const HandModel& hand, const GraspRecord& record) {
  std::string text = grasp_record_to_json(hand, record);
  std::ofstream out(path);
  VG_CHECK(out.good(), "grasp JSON " << path << ": cannot open for writing");
  out << text;
  VG_CHECK(out.good(), "grasp JSON " << path << ": write failed");
}

// ---- JSON reading ----
namespace {

double read_number(const YAML::Node& n, const std::string& field, const std::string& source) {
  VG_CHECK(n && n.IsScalar(), "grasp JSON " << source << ": '" << field << "' must be a number");
  try {
    double v = n.as<double>();
    VG_CHECK(std::isfinite(v), "grasp JSON " << source << ": '" << field << "' is not finite");
    return v;
  } catch (const YAML::Exception&) {
    VG_FAIL("grasp JSON " << source << ": '" << field << "' must be a number (got '" << n.Scalar() << "')");
  }
}

bool is_null(const YAML::Node& n) { return !n || n.IsNull(); }

std::optional<Eigen::Isometry3d> read_pose(const YAML::Node& n, const std::string& field, const std::string& source) {
  if (is_null(n)) return std::nullopt;
  VG_CHECK(n.IsMap(), "grasp JSON " << source << ": '" << field << "' must be an object");
  YAML::Node p = n["position"], q = n["quaternion"];
  VG_CHECK(p && p.IsSequence() && p.size() == 3,
           "grasp JSON " << source << ": '" << field << ".position' must hold 3 numbers");
  VG_CHECK(q && q.IsMap(),
           "grasp JSON " << source << ": '" << field << ".quaternion' must be an object {qx, qy, qz, qw}");
  Eigen::Vector3d t;
  for (int k = 0; k < 3; ++k) t[k] = read_number(p[k], field + ".position", source);
  double qx = read_number(q["qx"], field + ".quaternion.qx", source);
  double qy = read_number(q["qy"], field + ".quaternion.qy", source);
  double qz = read_number(q["qz"], field + ".quaternion.qz", source);
  double qw = read_number(q["qw"], field + ".quaternion.qw", source);
  Eigen::Quaterniond quat(qw, qx, qy, qz);
  VG_CHECK(std::abs(quat.norm() - 1.0) < 1e-3,
           "grasp JSON " << source << ": '" << field << ".quaternion' has norm " << quat.norm() << ", expected 1");
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = quat.normalized().toRotationMatrix();
  pose.translation() = t;
  return pose;
}

}  // namespace

GraspRecord grasp_record_from_json(const std::string& text, const HandModel& hand, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    VG_FAIL("grasp JSON " << source << ": does not parse: " << e.what());
  }
  VG_CHECK(root.IsMap(), "grasp JSON " << source << ": expected an object at the top level");
  GraspRecord r;
  r.hand = root["hand"] && root["hand"].IsScalar() ? root["hand"].as<std::string>() : hand.name();
  VG_CHECK(r.hand == hand.name(),
           "grasp JSON " << source << ": written for hand '" << r.hand << "', but the hand is '" << hand.name() << "'");
  YAML::Node cfg = root["config"];
  VG_CHECK(cfg && cfg.IsSequence(), "grasp JSON " << source << ": missing list 'config'");
  VG_CHECK(static_cast<int>(cfg.size()) == hand.grasp_dims(),
           "grasp JSON " << source << ": config has " << cfg.size() << " values, expected " << hand.grasp_dims());
  r.config.resize(hand.grasp_dims());
  for (int i = 0; i < hand.grasp_dims(); ++i)
    r.config[i] = read_number(cfg[i], "config[" + std::to_string(i) + "]", source);
  if (!is_null(root["type"])) {
    double t = read_number(root["type"], "type", source);
    VG_CHECK(t == 0.0 || t == 1.0,
             "grasp JSON " << source << ": type is " << t << ", expected 0 (side) or 1 (overhead)");
    r.type = t == 1.0 ? GraspType::kOverhead : GraspType::kSide;
  }
  // Files from before the version was written hold version 1; their angles are converted.
  int version = 1;
  if (!is_null(root["grasp_vector_version"])) {
    const double v = read_number(root["grasp_vector_version"], "grasp_vector_version", source);
    VG_CHECK(v == 1.0 || v == 2.0, "grasp JSON " << source << ": grasp_vector_version is " << v << ", expected 1 or 2");
    version = static_cast<int>(v);
  }
  if (version != hand.grasp_vector_version()) {
    VG_CHECK(version == 1, "grasp JSON " << source << ": written with grasp vector version " << version << ", hand '"
                                         << hand.name() << "' uses version " << hand.grasp_vector_version());
    r.config = convert_grasp_vector(r.config, r.type, GraspVectorConvention{}, hand.grasp_vector());
  }
  // Joints: all zero but the preshape ones unless given.
  r.joints = grasp_from_vector(hand, r.config, r.type).joints;
  YAML::Node joints = root["joints"];
  if (!is_null(joints)) {
    VG_CHECK(joints.IsMap(), "grasp JSON " << source << ": 'joints' must be an object name → angle");
    for (const auto& kv : joints) {
      std::string name = kv.first.as<std::string>();
      int j = -1;
      for (int k = 0; k < hand.num_joints(); ++k)
        if (hand.joints()[k].name == name) j = k;
      VG_CHECK(j >= 0,
               "grasp JSON " << source << ": joint '" << name << "' is not a joint of hand '" << hand.name() << "'");
      r.joints[j] = read_number(kv.second, "joints." + name, source);
    }
    for (int k = 0; k < hand.num_preshape(); ++k) r.joints[hand.preshape()[k].joint] = r.config[6 + k];
  }
  YAML::Node poses = root["palm_pose"];
  if (!is_null(poses)) {
    VG_CHECK(poses.IsMap(), "grasp JSON " << source << ": 'palm_pose' must be an object");
    r.camera_from_palm = read_pose(poses["camera"], "palm_pose.camera", source);
    r.world_from_palm = read_pose(poses["world"], "palm_pose.world", source);
    read_pose(poses["object"], "palm_pose.object", source);  // validated; derived from config
  }
  if (!is_null(root["success_probability"]))
    r.success_probability = read_number(root["success_probability"], "success_probability", source);
  if (!is_null(root["prior_log_density"]))
    r.prior_log_density = read_number(root["prior_log_density"], "prior_log_density", source);
  if (!is_null(root["iterations"]))
    r.iterations = static_cast<int>(read_number(root["iterations"], "iterations", source));
  if (!is_null(root["time_s"])) r.time_s = read_number(root["time_s"], "time_s", source);
  if (!is_null(root["outcome"])) r.outcome = root["outcome"].as<std::string>();
  return r;
}

GraspRecord read_grasp_json(const std::string& path, const HandModel& hand) {
  std::ifstream in(path);
  VG_CHECK(in.good(), "grasp JSON " << path << ": cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return grasp_record_from_json(ss.str(), hand, path);
}

}  // namespace voxgrasp
