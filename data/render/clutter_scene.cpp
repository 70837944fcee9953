// Clutter scenes of several primitives on the table; see clutter_scene.h.
#include "data/render/clutter_scene.h"

#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "data/render/scene.h"

namespace voxgrasp {

bool ClutterOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (objects < 2 || objects > 5) os << "objects must be in 2..5 (got " << objects << ")";
  else if (!primitive.IsValid(&sub)) os << "primitive: " << sub;
  else if (!(gap >= 0.0)) os << "gap must be >= 0 (got " << gap << ")";
  else if (!(table_radius > 0.0)) os << "table_radius must be > 0 (got " << table_radius << ")";
  else if (!(camera_distance_min > 0.0 && camera_distance_max >= camera_distance_min))
    os << "need 0 < camera_distance_min <= camera_distance_max";
  else if (!(elevation_min_deg > 0.0 && elevation_max_deg <= 90.0 && elevation_min_deg <= elevation_max_deg))
    os << "need 0 < elevation_min_deg <= elevation_max_deg <= 90";
  else if (!intrinsics.IsValid(&sub)) os << "intrinsics: " << sub;
  if (why) *why = os.str();
  return os.str().empty();
}

std::vector<int> ClutterRender::object_pixels() const {
  std::vector<int> n;
  for (std::uint8_t o : object) {
    if (o == 0) continue;
    if (n.size() < o) n.resize(o, 0);
    ++n[o - 1u];
  }
  return n;
}

ClutterScene sample_clutter_scene(Rng& rng, const ClutterOptions& o) {
  std::string why;
  VG_CHECK(o.IsValid(&why), "clutter scene: " << why);
  constexpr PrimitiveKind kKinds[] = {PrimitiveKind::kBox, PrimitiveKind::kCylinder, PrimitiveKind::kSphere,
                                      PrimitiveKind::kEllipsoid, PrimitiveKind::kSuperquadric};
  const int first = static_cast<int>(rng.integer(0, 4));
  ClutterScene s;
  std::vector<Eigen::Vector2d> centres;
  std::vector<double> radii;
  for (int i = 0; i < o.objects; ++i) {
    TriangleMesh mesh = generate_primitive(kKinds[(first + i) % 5], rng, o.primitive);
    const Eigen::Isometry3d table_from_object = compute_resting_poses(mesh).front().table_from_object;
    double radius = 0.0;  // footprint circle about the vertical axis through the COM
    for (const auto& v : mesh.vertices) radius = std::max(radius, (table_from_object * v).head<2>().norm());
    bool placed = false;
    for (int attempt = 0; attempt < 1000 && !placed; ++attempt) {
      const double r = o.table_radius * std::sqrt(rng.uniform(0.0, 1.0)), a = rng.uniform(-M_PI, M_PI);
      const Eigen::Vector2d c(r * std::cos(a), r * std::sin(a));
      placed = true;
      for (size_t j = 0; j < centres.size() && placed; ++j)
        placed = (c - centres[j]).norm() >= radius + radii[j] + o.gap;
      if (!placed) continue;
      Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
      placement.linear() = Eigen::AngleAxisd(rng.uniform(-M_PI, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      placement.translation() = Eigen::Vector3d(c.x(), c.y(), 0.0);
      s.world_from_object.push_back(placement * table_from_object);
      centres.push_back(c);
      radii.push_back(radius);
    }
    VG_CHECK(placed, "clutter scene: " << o.objects << " objects do not fit within table_radius " << o.table_radius
                                       << " m with gap " << o.gap << " m");
    mesh.name = std::string(primitive_kind_name(kKinds[(first + i) % 5])) + "_" + std::to_string(i);
    s.meshes.push_back(std::move(mesh));
  }
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  for (const auto& c : centres) target.head<2>() += c;
  target /= static_cast<double>(centres.size());
  target.z() = 0.04;
  const double dist = rng.uniform(o.camera_distance_min, o.camera_distance_max);
  const double el = rng.uniform(o.elevation_min_deg, o.elevation_max_deg) * M_PI / 180.0;
  const double az = rng.uniform(-M_PI, M_PI);
  const Eigen::Vector3d eye =
      target + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  s.camera.intrinsics = o.intrinsics;
  s.camera.world_from_camera = look_at(eye, target);
  s.camera.has_pose = true;
  return s;
}

ClutterRender render_clutter(const ClutterScene& s, const RenderOptions& options) {
  VG_CHECK(!s.meshes.empty() && s.meshes.size() == s.world_from_object.size(),
           "render_clutter: " << s.meshes.size() << " meshes and " << s.world_from_object.size() << " poses");
  TriangleMesh all;
  for (size_t i = 0; i < s.meshes.size(); ++i) {
    const TriangleMesh m = transform_mesh(s.meshes[i], s.world_from_object[i]);
    const int base = all.num_vertices();
    all.vertices.insert(all.vertices.end(), m.vertices.begin(), m.vertices.end());
    for (const auto& t : m.triangles) all.triangles.push_back(t + Eigen::Vector3i::Constant(base));
  }
  const DepthRenderer renderer(all, options);
  RenderOutput full = renderer.render_full(s.camera, Eigen::Isometry3d::Identity());
  ClutterRender out;
  out.object.assign(full.depth.depth.size(), 0);
  RenderOptions alone = options;
  alone.table = false;
  for (size_t i = 0; i < s.meshes.size(); ++i) {
    const DepthImage d = DepthRenderer(s.meshes[i], alone).render(s.camera, s.world_from_object[i]);
    for (size_t p = 0; p < d.depth.size(); ++p)
      if (d.depth[p] > 0.0f && full.labels[p] == static_cast<std::uint8_t>(PixelLabel::kObject) &&
          std::abs(d.depth[p] - full.depth.depth[p]) < 1e-4f)
        out.object[p] = static_cast<std::uint8_t>(i + 1);
  }
  out.depth = std::move(full.depth);
  out.normals = std::move(full.normals);
  return out;
}

void write_object_labels_png(const ClutterRender& r, const std::string& path) {
  VG_CHECK(r.object.size() == r.depth.depth.size(), "write_object_labels_png: labels and depth differ in size");
  cv::Mat m(r.depth.height, r.depth.width, CV_8UC1, const_cast<std::uint8_t*>(r.object.data()));
  VG_CHECK(cv::imwrite(path, m), "write_object_labels_png: cannot write '" << path << "'");
}

void save_objects_yaml(const ClutterScene& s, const std::vector<std::string>& mesh_paths, const std::string& path) {
  VG_CHECK(mesh_paths.size() == s.meshes.size(),
           "save_objects_yaml: " << mesh_paths.size() << " paths for " << s.meshes.size() << " objects");
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (size_t i = 0; i < s.meshes.size(); ++i) {
    const Eigen::Vector3d t = s.world_from_object[i].translation();
    const Eigen::Quaterniond q(s.world_from_object[i].rotation());
    e << YAML::BeginMap << YAML::Key << "mesh" << YAML::Value << mesh_paths[i];
    e << YAML::Key << "label" << YAML::Value << static_cast<int>(i + 1);
    e << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << t.x() << t.y() << t.z()
      << YAML::EndSeq;
    e << YAML::Key << "quaternion_xyzw" << YAML::Value << YAML::Flow << YAML::BeginSeq << q.x() << q.y() << q.z()
      << q.w() << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  std::ofstream f(path);
  f << e.c_str() << "\n";
  VG_CHECK(f.good(), "save_objects_yaml: cannot write '" << path << "'");
}

}  // namespace voxgrasp
