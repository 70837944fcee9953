// Resting poses on the convex hull, random scenes, scene.yaml.
#include "data/render/scene.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "data/geometry/convex_hull.h"

namespace voxgrasp {

namespace {

constexpr double kPi = 3.14159265358979323846;

struct HullFace {
  int a, b, c;
  Eigen::Vector3d n;  // outward unit normal
  double d;           // n . x = d on the plane
  bool alive = true;
};

// The same faces from data/geometry's quickhull (convex_hull.h), indices into `p`.
std::vector<HullFace> quickhull_faces(const std::vector<Eigen::Vector3d>& p, const std::string& name) {
  const TriangleMesh h = voxgrasp::convex_hull(p);
  VG_CHECK(h.num_triangles() >= 4, "resting poses: mesh '" << name << "' spans no volume");
  std::map<std::array<double, 3>, int> index;  // the hull's vertices are input points, exactly
  for (int i = 0; i < static_cast<int>(p.size()); ++i)
    index.emplace(std::array<double, 3>{p[i].x(), p[i].y(), p[i].z()}, i);
  std::vector<HullFace> out;
  for (const Eigen::Vector3i& t : h.triangles) {
    int v[3];
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& x = h.vertices[static_cast<size_t>(t[k])];
      const auto it = index.find({x.x(), x.y(), x.z()});
      VG_CHECK(it != index.end(), "resting poses: convex hull of '" << name << "' has a vertex not in the mesh");
      v[k] = it->second;
    }
    HullFace f{v[0], v[1], v[2], Eigen::Vector3d::Zero(), 0.0};
    const Eigen::Vector3d n = (p[v[1]] - p[v[0]]).cross(p[v[2]] - p[v[0]]);
    if (n.norm() <= 0.0) continue;
    f.n = n.normalized();
    f.d = f.n.dot(p[v[0]]);
    out.push_back(f);
  }
  return out;
}

std::uint64_t dkey(int a, int b) { return (std::uint64_t(std::uint32_t(a)) << 32) | std::uint32_t(b); }

// Incremental 3-D convex hull (visible region grown by BFS from the most visible face, so it
// stays connected and the horizon is a simple loop). Returns outward-oriented triangles over `p`.
std::vector<HullFace> convex_hull(const std::vector<Eigen::Vector3d>& p, const std::string& name) {
  const int n = static_cast<int>(p.size());
  VG_CHECK(n >= 4, "resting poses: mesh '" << name << "' has " << n << " distinct vertices, need >= 4");
  Eigen::AlignedBox3d box;
  for (const auto& x : p) box.extend(x);
  const double eps = 1e-9 * std::max(box.diagonal().norm(), 1e-12) + 1e-15;
  // Initial tetrahedron from extreme points.
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (p[i].x() < p[i0].x()) i0 = i;
  int i1 = i0;
  for (int i = 0; i < n; ++i)
    if ((p[i] - p[i0]).squaredNorm() > (p[i1] - p[i0]).squaredNorm()) i1 = i;
  int i2 = -1;
  double best = 0;
  const Eigen::Vector3d axis = (p[i1] - p[i0]).normalized();
  for (int i = 0; i < n; ++i) {
    const double dd = (p[i] - p[i0]).cross(axis).norm();
    if (dd > best) best = dd, i2 = i;
  }
  VG_CHECK(i2 >= 0 && best > 1e3 * eps, "resting poses: mesh '" << name << "' is degenerate (all vertices on a line)");
  const Eigen::Vector3d pn = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  int i3 = -1;
  best = 0;
  for (int i = 0; i < n; ++i) {
    const double dd = std::abs(pn.dot(p[i] - p[i0]));
    if (dd > best) best = dd, i3 = i;
  }
  VG_CHECK(i3 >= 0 && best > 1e3 * eps, "resting poses: mesh '" << name << "' is flat (all vertices in a plane)");

  std::vector<HullFace> faces;
  std::unordered_map<std::uint64_t, int> edge_face;  // directed edge -> face
  const Eigen::Vector3d inner = (p[i0] + p[i1] + p[i2] + p[i3]) / 4.0;
  auto add_face = [&](int a, int b, int c) {
    HullFace f;
    f.a = a, f.b = b, f.c = c;
    Eigen::Vector3d nn = (p[b] - p[a]).cross(p[c] - p[a]);
    const double len = nn.norm();
    f.n = len > 0 ? Eigen::Vector3d(nn / len) : Eigen::Vector3d::Zero();
    f.d = f.n.dot(p[a]);
    const int id = static_cast<int>(faces.size());
    faces.push_back(f);
    edge_face[dkey(a, b)] = id;
    edge_face[dkey(b, c)] = id;
    edge_face[dkey(c, a)] = id;
  };
  auto add_oriented = [&](int a, int b, int c) {
    const Eigen::Vector3d nn = (p[b] - p[a]).cross(p[c] - p[a]);
    if (nn.dot(inner - p[a]) > 0) std::swap(b, c);
    add_face(a, b, c);
  };
  add_oriented(i0, i1, i2);
  add_oriented(i0, i1, i3);
  add_oriented(i0, i2, i3);
  add_oriented(i1, i2, i3);

  // Deterministic shuffled insertion order.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 shuffle_rng(12345);
  std::shuffle(order.begin(), order.end(), shuffle_rng);
  std::vector<int> alive_ids = {0, 1, 2, 3};
  std::vector<int> visited_stamp;
  int stamp = 0;
  for (int idx : order) {
    if (idx == i0 || idx == i1 || idx == i2 || idx == i3) continue;
    const Eigen::Vector3d& q = p[idx];
    int seed_face = -1;
    double seed_dist = eps;
    for (int f : alive_ids) {
      const double dist = faces[f].n.dot(q) - faces[f].d;
      if (dist > seed_dist) seed_dist = dist, seed_face = f;
    }
    if (seed_face < 0) continue;  // inside
    ++stamp;
    visited_stamp.resize(faces.size(), 0);
    std::vector<int> visible = {seed_face}, stack = {seed_face};
    visited_stamp[seed_face] = stamp;
    std::vector<std::pair<int, int>> horizon;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      const int vs[3] = {faces[f].a, faces[f].b, faces[f].c};
      for (int e = 0; e < 3; ++e) {
        const int a = vs[e], b = vs[(e + 1) % 3];
        auto it = edge_face.find(dkey(b, a));
        VG_CHECK(it != edge_face.end(), "resting poses: convex hull of '" << name << "' lost its topology");
        const int g = it->second;
        if (visited_stamp[g] == stamp) continue;
        if (faces[g].n.dot(q) - faces[g].d > eps) {
          visited_stamp[g] = stamp;
          visible.push_back(g);
          stack.push_back(g);
        }
      }
    }
    // Horizon: edges of visible faces whose neighbour is not visible.
    for (int f : visible) {
      const int vs[3] = {faces[f].a, faces[f].b, faces[f].c};
      for (int e = 0; e < 3; ++e) {
        const int a = vs[e], b = vs[(e + 1) % 3];
        const int g = edge_face.at(dkey(b, a));
        if (visited_stamp[g] != stamp) horizon.emplace_back(a, b);
      }
    }
    for (int f : visible) {
      faces[f].alive = false;
      edge_face.erase(dkey(faces[f].a, faces[f].b));
      edge_face.erase(dkey(faces[f].b, faces[f].c));
      edge_face.erase(dkey(faces[f].c, faces[f].a));
    }
    for (const auto& [a, b] : horizon) add_face(a, b, idx);
    alive_ids.erase(std::remove_if(alive_ids.begin(), alive_ids.end(), [&](int f) { return !faces[f].alive; }),
                    alive_ids.end());
    for (size_t f = faces.size() - horizon.size(); f < faces.size(); ++f) alive_ids.push_back(int(f));
  }
  std::vector<HullFace> out;
  for (int f : alive_ids) out.push_back(faces[f]);
  return out;
}

// Signed distance from q to the boundary of a CCW convex polygon (positive inside).
double polygon_margin(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& q) {
  if (poly.size() < 3) return -INFINITY;
  double m = INFINITY;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d a = poly[i], b = poly[(i + 1) % poly.size()];
    const Eigen::Vector2d e = (b - a).normalized();
    const double side = e.x() * (q - a).y() - e.y() * (q - a).x();  // > 0: left of the edge = inside
    m = std::min(m, side);
  }
  return m;
}

// Solid angle of triangle (a, b, c) seen from the origin (Van Oosterom & Strackee).
double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double num = std::abs(a.dot(b.cross(c)));
  const double den = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
  return 2.0 * std::atan2(num, den);
}

Eigen::Isometry3d resting_transform(const Eigen::Vector3d& n, double d, const Eigen::Vector3d& com) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond::FromTwoVectors(n, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d rc = T.linear() * com;
  T.translation() = Eigen::Vector3d(-rc.x(), -rc.y(), d);
  return T;
}

}  // namespace

std::vector<RestingPose> compute_resting_poses(const TriangleMesh& mesh, double merge_angle_deg, double min_margin) {
  VG_CHECK(!mesh.triangles.empty(), "resting poses: mesh '" << mesh.name << "' has no triangles");
  // Distinct vertices that triangles use.
  TriangleMesh welded = mesh;
  weld_vertices(welded, 0.0);
  std::vector<Eigen::Vector3d> pts;
  {
    std::vector<char> used(welded.vertices.size(), 0);
    for (const auto& t : welded.triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    for (size_t i = 0; i < used.size(); ++i)
      if (used[i]) pts.push_back(welded.vertices[i]);
  }
  const Eigen::Vector3d com = mesh_center_of_mass(mesh);
  std::vector<HullFace> hull;
  try {
    hull = convex_hull(pts, mesh.name);
  } catch (const Error&) {
    // The incremental hull loses its horizon on some surfaces of revolution (a generated bowl's
    // rim and foot: many cocircular, coplanar points); quickhull with its tolerance does not.
    hull = quickhull_faces(pts, mesh.name);
  }

  // Group hull triangles into planar faces (largest first).
  std::vector<double> area(hull.size());
  for (size_t f = 0; f < hull.size(); ++f)
    area[f] = 0.5 * (pts[hull[f].b] - pts[hull[f].a]).cross(pts[hull[f].c] - pts[hull[f].a]).norm();
  std::vector<int> by_area(hull.size());
  std::iota(by_area.begin(), by_area.end(), 0);
  std::sort(by_area.begin(), by_area.end(), [&](int a, int b) { return area[a] > area[b]; });
  const double cos_merge = std::cos(merge_angle_deg * kPi / 180.0);
  const double plane_tol = 1e-3;
  std::vector<int> group(hull.size(), -1);
  struct Group {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    double omega = 0.0;
  };
  std::vector<Group> groups;
  for (int f : by_area) {
    if (group[f] >= 0 || area[f] <= 0) continue;
    const int g = static_cast<int>(groups.size());
    groups.emplace_back();
    for (int h : by_area)
      if (group[h] < 0 && hull[h].n.dot(hull[f].n) > cos_merge && std::abs(hull[h].d - hull[f].d) < plane_tol)
        group[h] = g;
  }
  for (size_t f = 0; f < hull.size(); ++f) {
    if (group[f] < 0) continue;
    Group& g = groups[group[f]];
    g.n += area[f] * hull[f].n;
    g.omega += solid_angle(pts[hull[f].a] - com, pts[hull[f].b] - com, pts[hull[f].c] - com);
  }
  std::vector<RestingPose> stable;
  RestingPose best_unstable;
  best_unstable.margin = -INFINITY;
  for (const Group& g : groups) {
    if (g.n.norm() == 0) continue;
    const Eigen::Vector3d n = g.n.normalized();
    double d = -INFINITY;
    for (const auto& x : pts) d = std::max(d, n.dot(x));
    // Support polygon: hull vertices within plane_tol of the support plane, in plane coordinates.
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    std::vector<Eigen::Vector2d> contact;
    for (const auto& x : pts)
      if (d - n.dot(x) < plane_tol) contact.emplace_back(e1.dot(x), e2.dot(x));
    const std::vector<Eigen::Vector2d> poly = convex_hull_2d(contact);
    RestingPose pose;
    pose.face_normal_object = n;
    pose.margin = polygon_margin(poly, Eigen::Vector2d(e1.dot(com), e2.dot(com)));
    pose.probability = g.omega;
    pose.table_from_object = resting_transform(n, d, com);
    if (pose.margin > min_margin) stable.push_back(pose);
    else if (pose.margin > best_unstable.margin) best_unstable = pose;
  }
  if (stable.empty()) {
    VG_CHECK(std::isfinite(best_unstable.margin), "resting poses: mesh '" << mesh.name << "' has no usable hull face");
    stable.push_back(best_unstable);
  }
  double total = 0;
  for (const auto& s : stable) total += s.probability;
  for (auto& s : stable) s.probability = total > 0 ? s.probability / total : 1.0 / stable.size();
  // Index sort: std::stable_sort's temporary buffer ignores the alignment Eigen members need.
  std::vector<int> order(stable.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return stable[a].probability > stable[b].probability || (stable[a].probability == stable[b].probability && a < b);
  });
  std::vector<RestingPose> sorted;
  sorted.reserve(stable.size());
  for (int i : order) sorted.push_back(stable[i]);
  return sorted;
}

bool SceneSamplerOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string iw;
  if (!intrinsics.IsValid(&iw)) os << "scene: " << iw;
  else if (!(camera_distance_min > 0 && camera_distance_max >= camera_distance_min))
    os << "scene: camera distance [" << camera_distance_min << ", " << camera_distance_max
       << "] must satisfy 0 < min <= max";
  else if (!(elevation_min_deg > 0 && elevation_max_deg >= elevation_min_deg && elevation_max_deg < 90))
    os << "scene: elevation [" << elevation_min_deg << ", " << elevation_max_deg
       << "] deg must satisfy 0 < min <= max < 90";
  else if (!(azimuth_max_deg >= azimuth_min_deg)) os << "scene: azimuth range is empty";
  else if (!(object_yaw_max_deg >= object_yaw_min_deg)) os << "scene: object yaw range is empty";
  else if (!(table_x_max >= table_x_min && table_y_max >= table_y_min)) os << "scene: table position range is empty";
  else if (!(look_at_jitter >= 0)) os << "scene: look_at_jitter " << look_at_jitter << " must be >= 0";
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

void SceneSamplerOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

SceneSampler::SceneSampler(const TriangleMesh& mesh, const SceneSamplerOptions& options) : options_(options) {
  options_.validate();
  VG_CHECK(!mesh.triangles.empty(), "SceneSampler: mesh '" << mesh.name << "' has no triangles");
  vertices_ = mesh.vertices;
  com_ = mesh_center_of_mass(mesh);
  poses_ = compute_resting_poses(mesh);
  double c = 0;
  for (const auto& p : poses_) cumulative_.push_back(c += p.probability);
}

Scene SceneSampler::sample(Rng& rng) const {
  const SceneSamplerOptions& o = options_;
  Scene scene;
  Eigen::Isometry3d table_from_object = Eigen::Isometry3d::Identity();
  if (o.random_orientation) {
    Eigen::Quaterniond q(rng.normal(), rng.normal(), rng.normal(), rng.normal());
    q.normalize();
    table_from_object.linear() = q.toRotationMatrix();
    double zmin = INFINITY;
    for (const auto& v : vertices_) zmin = std::min(zmin, (table_from_object.linear() * v).z());
    const Eigen::Vector3d rc = table_from_object.linear() * com_;
    table_from_object.translation() = Eigen::Vector3d(-rc.x(), -rc.y(), -zmin);
  } else {
    const double r = rng.uniform(0.0, cumulative_.back());
    int i = int(std::lower_bound(cumulative_.begin(), cumulative_.end(), r) - cumulative_.begin());
    i = std::min(i, int(poses_.size()) - 1);
    scene.resting_pose = i;
    table_from_object = poses_[i].table_from_object;
  }
  const double yaw = rng.uniform(o.object_yaw_min_deg, o.object_yaw_max_deg) * kPi / 180.0;
  Eigen::Isometry3d placement = Eigen::Isometry3d::Identity();
  placement.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  placement.translation() =
      Eigen::Vector3d(rng.uniform(o.table_x_min, o.table_x_max), rng.uniform(o.table_y_min, o.table_y_max), 0.0);
  scene.world_from_object = placement * table_from_object;

  const Eigen::Vector3d jitter(rng.uniform(-o.look_at_jitter, o.look_at_jitter),
                               rng.uniform(-o.look_at_jitter, o.look_at_jitter),
                               rng.uniform(-o.look_at_jitter, o.look_at_jitter));
  const Eigen::Vector3d target = scene.world_from_object * com_ + jitter;
  const double dist = rng.uniform(o.camera_distance_min, o.camera_distance_max);
  const double el = rng.uniform(o.elevation_min_deg, o.elevation_max_deg) * kPi / 180.0;
  const double az = rng.uniform(o.azimuth_min_deg, o.azimuth_max_deg) * kPi / 180.0;
  const Eigen::Vector3d eye =
      target + dist * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
  scene.camera.intrinsics = o.intrinsics;
  scene.camera.world_from_camera = look_at(eye, target);
  scene.camera.has_pose = true;
  return scene;
}

namespace {

YAML::Node flow_list(std::initializer_list<double> xs) {
  YAML::Node n;
  for (double x : xs) n.push_back(x);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

void save_scene_yaml(const SceneFile& s, const std::string& path) {
  YAML::Node root;
  root["mesh"] = s.mesh;
  const Eigen::Vector3d t = s.world_from_object.translation();
  const Eigen::Quaterniond q(s.world_from_object.rotation());
  root["world_from_object"]["position"] = flow_list({t.x(), t.y(), t.z()});
  root["world_from_object"]["quaternion_xyzw"] = flow_list({q.x(), q.y(), q.z(), q.w()});
  root["resting_pose"] = s.resting_pose;
  root["seed"] = s.seed;
  YAML::Emitter out;
  out.SetDoublePrecision(12);
  out << root;
  std::ofstream os(path);
  VG_CHECK(os.good(), "save_scene_yaml: cannot write '" << path << "'");
  os << "# voxgrasp scene: true object (mesh frame) pose in the world (z up, table top z = 0), metres;\n"
        "# quaternion order qx, qy, qz, qw. resting_pose: index of the stable pose, -1 = random orientation.\n"
     << out.c_str() << "\n";
  VG_CHECK(os.good(), "save_scene_yaml: error while writing '" << path << "'");
}

SceneFile load_scene_yaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    VG_FAIL("scene YAML '" << path << "': cannot open file");
  } catch (const YAML::Exception& e) {
    VG_FAIL("scene YAML '" << path << "': parse error: " << e.what());
  }
  auto need = [&](const YAML::Node& n, const char* key, const char* full) {
    VG_CHECK(n.IsMap() && n[key], "scene YAML '" << path << "': missing key '" << full << "'");
    return n[key];
  };
  SceneFile s;
  try {
    s.mesh = need(root, "mesh", "mesh").as<std::string>();
    // A relative mesh path is relative to the scene YAML's folder (render writes absolute ones).
    if (std::filesystem::path(s.mesh).is_relative())
      s.mesh = (std::filesystem::path(path).parent_path() / s.mesh).lexically_normal().string();
    YAML::Node pose = need(root, "world_from_object", "world_from_object");
    YAML::Node p = need(pose, "position", "world_from_object.position");
    YAML::Node q = need(pose, "quaternion_xyzw", "world_from_object.quaternion_xyzw");
    VG_CHECK(p.IsSequence() && p.size() == 3,
             "scene YAML '" << path << "': world_from_object.position needs 3 numbers");
    VG_CHECK(q.IsSequence() && q.size() == 4,
             "scene YAML '" << path << "': world_from_object.quaternion_xyzw needs 4 numbers");
    Eigen::Quaterniond quat(q[3].as<double>(), q[0].as<double>(), q[1].as<double>(), q[2].as<double>());
    VG_CHECK(std::abs(quat.norm() - 1.0) < 1e-3, "scene YAML '" << path << "': quaternion norm " << quat.norm());
    s.world_from_object = Eigen::Isometry3d::Identity();
    s.world_from_object.linear() = quat.normalized().toRotationMatrix();
    s.world_from_object.translation() = Eigen::Vector3d(p[0].as<double>(), p[1].as<double>(), p[2].as<double>());
    if (root["resting_pose"]) s.resting_pose = root["resting_pose"].as<int>();
    if (root["seed"]) s.seed = root["seed"].as<long long>();
  } catch (const YAML::Exception& e) {
    VG_FAIL("scene YAML '" << path << "': malformed value: " << e.what());
  }
  return s;
}

}  // namespace voxgrasp
