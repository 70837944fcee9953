// Pinhole camera helpers and ROS camera_info YAML.
#include "data/render/camera.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {

bool CameraIntrinsics::IsValid(std::string* why) const {
  std::ostringstream os;
  if (width <= 0 || height <= 0) os << "image size " << width << "x" << height << " must be positive";
  else if (!(std::isfinite(fx) && std::isfinite(fy) && fx > 0 && fy > 0))
    os << "focal lengths fx " << fx << ", fy " << fy << " must be finite and > 0";
  else if (!(std::isfinite(cx) && std::isfinite(cy)))
    os << "principal point (" << cx << ", " << cy << ") must be finite";
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

void CameraIntrinsics::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "camera intrinsics: " << why);
}

namespace {

YAML::Node require(const YAML::Node& node, const std::string& key, const std::string& path) {
  VG_CHECK(node.IsMap() && node[key], "camera YAML '" << path << "': missing key '" << key << "'");
  return node[key];
}

std::vector<double> require_list(const YAML::Node& node, const std::string& key, size_t n, const std::string& path) {
  YAML::Node v = require(node, key, path);
  VG_CHECK(v.IsSequence() && v.size() == n,
           "camera YAML '" << path << "': key '" << key << "' must be a list of " << n << " numbers");
  std::vector<double> out;
  try {
    for (const auto& x : v) out.push_back(x.as<double>());
  } catch (const YAML::Exception&) {
    VG_FAIL("camera YAML '" << path << "': key '" << key << "' must hold numbers");
  }
  return out;
}

template <typename T>
T scalar(const YAML::Node& node, const std::string& key, const std::string& path) {
  YAML::Node v = require(node, key, path);
  try {
    return v.as<T>();
  } catch (const YAML::Exception&) {
    VG_FAIL("camera YAML '" << path << "': key '" << key << "' has a malformed value");
  }
}

YAML::Node matrix_node(int rows, int cols, const std::vector<double>& data) {
  YAML::Node n;
  n["rows"] = rows;
  n["cols"] = cols;
  YAML::Node d;
  for (double x : data) d.push_back(x);
  d.SetStyle(YAML::EmitterStyle::Flow);
  n["data"] = d;
  return n;
}

}  // namespace

Camera load_camera_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    VG_FAIL("camera YAML '" << path << "': cannot open file");
  } catch (const YAML::Exception& e) {
    VG_FAIL("camera YAML '" << path << "': parse error: " << e.what());
  }
  VG_CHECK(root.IsMap(), "camera YAML '" << path << "': expected a mapping at the top level");
  Camera cam;
  cam.intrinsics.width = scalar<int>(root, "image_width", path);
  cam.intrinsics.height = scalar<int>(root, "image_height", path);
  YAML::Node k = require(root, "camera_matrix", path);
  std::vector<double> data = require_list(k, "data", 9, path);
  cam.intrinsics.fx = data[0];
  cam.intrinsics.cx = data[2];
  cam.intrinsics.fy = data[4];
  cam.intrinsics.cy = data[5];
  std::string why;
  VG_CHECK(cam.intrinsics.IsValid(&why), "camera YAML '" << path << "': " << why);
  if (root["world_from_camera"]) {
    YAML::Node pose = root["world_from_camera"];
    std::vector<double> p = require_list(pose, "position", 3, path);
    std::vector<double> q = require_list(pose, "quaternion_xyzw", 4, path);
    Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
    VG_CHECK(std::abs(quat.norm() - 1.0) < 1e-3, "camera YAML '" << path
                                                                 << "': world_from_camera.quaternion_xyzw has norm "
                                                                 << quat.norm() << ", expected 1");
    cam.world_from_camera = Eigen::Isometry3d::Identity();
    cam.world_from_camera.linear() = quat.normalized().toRotationMatrix();
    cam.world_from_camera.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    cam.has_pose = true;
  }
  return cam;
}

void save_camera_yaml(const Camera& camera, const std::string& path) {
  const CameraIntrinsics& k = camera.intrinsics;
  YAML::Node root;
  root["image_width"] = k.width;
  root["image_height"] = k.height;
  root["camera_name"] = "voxgrasp_depth";
  root["camera_matrix"] = matrix_node(3, 3, {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  root["distortion_model"] = "plumb_bob";
  root["distortion_coefficients"] = matrix_node(1, 5, {0, 0, 0, 0, 0});
  root["rectification_matrix"] = matrix_node(3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  root["projection_matrix"] = matrix_node(3, 4, {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  if (camera.has_pose) {
    YAML::Node pose;
    const Eigen::Vector3d t = camera.world_from_camera.translation();
    const Eigen::Quaterniond q(camera.world_from_camera.rotation());
    YAML::Node pn, qn;
    for (int i = 0; i < 3; ++i) pn.push_back(t[i]);
    for (double x : {q.x(), q.y(), q.z(), q.w()}) qn.push_back(x);
    pn.SetStyle(YAML::EmitterStyle::Flow);
    qn.SetStyle(YAML::EmitterStyle::Flow);
    pose["position"] = pn;
    pose["quaternion_xyzw"] = qn;
    root["world_from_camera"] = pose;
  }
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << root;
  std::ofstream os(path);
  VG_CHECK(os.good(), "save_camera_yaml: cannot write '" << path << "'");
  os << "# Depth camera, ROS camera_info layout; world_from_camera: camera pose in the world (z up, "
        "table z = 0), quaternion order qx, qy, qz, qw\n"
     << out.c_str() << "\n";
  VG_CHECK(os.good(), "save_camera_yaml: error while writing '" << path << "'");
}

Eigen::Vector3d backproject(const CameraIntrinsics& k, double u, double v, double depth) {
  return Eigen::Vector3d((u - k.cx) * depth / k.fx, (v - k.cy) * depth / k.fy, depth);
}

Eigen::Vector2d project(const CameraIntrinsics& k, const Eigen::Vector3d& p) {
  return Eigen::Vector2d(k.fx * p.x() / p.z() + k.cx, k.fy * p.y() / p.z() + k.cy);
}

Eigen::Isometry3d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  Eigen::Vector3d z = target - eye;
  VG_CHECK(z.norm() > 1e-12, "look_at: eye and target coincide");
  z.normalize();
  Eigen::Vector3d x = z.cross(up);  // image right (y down = -up projected)
  if (x.norm() < 1e-9)
    x = z.cross(Eigen::Vector3d::UnitX().cross(z).norm() > 1e-6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY());
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace voxgrasp
