// Perception: the table plane (our RANSAC or PCL's SACSegmentation), Euclidean clusters and
// statistical outlier removal above it (our hash grid, data/perception/point_clusters.h, or PCL's, through
// data/perception/pcl_backend.h), the object frame. See perception.h for the steps.
#include "data/perception/perception.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <unordered_map>

#include "core/enum_names.h"
#include "core/error.h"
#include "core/random.h"
#include "data/geometry/voxelize.h"
#include "data/perception/pcl_backend.h"
#include "data/perception/point_clusters.h"
#include "data/perception/ransac_trials.h"

namespace voxgrasp {

namespace {

constexpr EnumName<PlaneMethod> kPlaneMethodNames[] = {{PlaneMethod::kRansac, "ransac"}, {PlaneMethod::kPcl, "pcl"}};
constexpr EnumName<ClusterMethod> kClusterMethodNames[] = {{ClusterMethod::kGrid, "grid"},
                                                           {ClusterMethod::kPcl, "pcl"}};
constexpr EnumName<ClusterChoice> kClusterChoiceNames[] = {{ClusterChoice::kLargest, "largest"},
                                                           {ClusterChoice::kNearestCenter, "nearest_center"}};

}  // namespace

const char* plane_method_name(PlaneMethod m) { return enum_name(m, kPlaneMethodNames); }
const char* cluster_method_name(ClusterMethod m) { return enum_name(m, kClusterMethodNames); }
const char* cluster_choice_name(ClusterChoice c) { return enum_name(c, kClusterChoiceNames); }

PlaneMethod plane_method_from_string(const std::string& name) {
  return enum_from_name(name, kPlaneMethodNames, "perception: unknown plane method");
}

ClusterMethod cluster_method_from_string(const std::string& name) {
  return enum_from_name(name, kClusterMethodNames, "perception: unknown cluster method");
}

ClusterChoice cluster_choice_from_string(const std::string& name) {
  return enum_from_name(name, kClusterChoiceNames, "perception: unknown cluster choice");
}

bool PerceptionOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string frame_why;
  if (!(min_depth >= 0.0 && max_depth > min_depth))
    os << "need 0 <= min_depth < max_depth (got " << min_depth << ", " << max_depth << ")";
  else if (plane_stride < 1) os << "plane_stride must be >= 1 (got " << plane_stride << ")";
  else if (!(ransac_distance > 0.0)) os << "ransac_distance must be > 0 (got " << ransac_distance << ")";
  else if (ransac_iterations < 1) os << "ransac_iterations must be >= 1 (got " << ransac_iterations << ")";
  else if (!(min_table_fraction >= 0.0 && min_table_fraction <= 1.0))
    os << "min_table_fraction must be in [0, 1] (got " << min_table_fraction << ")";
  else if (!(table_max_tilt_deg > 0.0 && table_max_tilt_deg < 90.0))
    os << "table_max_tilt_deg must be in (0, 90) (got " << table_max_tilt_deg << ")";
  else if (!(above_table_margin >= 0.0)) os << "above_table_margin must be >= 0 (got " << above_table_margin << ")";
  else if (!(max_object_height > above_table_margin))
    os << "max_object_height must exceed above_table_margin (got " << max_object_height << ")";
  else if (!(workspace_radius >= 0.0)) os << "workspace_radius must be >= 0 (got " << workspace_radius << ")";
  else if (!(voxel_leaf >= 0.0)) os << "voxel_leaf must be >= 0 (got " << voxel_leaf << ")";
  else if (!(cluster_tolerance > 0.0)) os << "cluster_tolerance must be > 0 (got " << cluster_tolerance << ")";
  else if (min_cluster_size < 1 || max_cluster_size < min_cluster_size)
    os << "need 1 <= min_cluster_size <= max_cluster_size (got " << min_cluster_size << ", " << max_cluster_size << ")";
  else if (outlier_mean_k < 0) os << "outlier_mean_k must be >= 0 (got " << outlier_mean_k << ")";
  else if (!(outlier_stddev > 0.0)) os << "outlier_stddev must be > 0 (got " << outlier_stddev << ")";
  else if (!frame.IsValid(&frame_why)) os << "frame: " << frame_why;
  if (why) *why = os.str();
  return os.str().empty();
}

void PerceptionOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "perception options: " << why);
}

TablePlane PerceptionResult::table_in_object_frame() const {
  // n·p + d = 0 in the camera; p = T x with T = camera_from_object: (Rᵀn)·x + (n·t + d) = 0.
  TablePlane t;
  t.normal = camera_from_object.linear().transpose() * table.normal;
  t.offset = table.offset + table.normal.dot(camera_from_object.translation());
  return t;
}

std::string PerceptionResult::str() const {
  std::ostringstream os;
  os.precision(3);
  os << "perception: " << valid_pixels << " readings, table " << table_inliers << "/" << plane_samples << " inliers, "
     << above_table << " points above, " << clusters << " clusters, object " << cluster_points << " pts ("
     << outliers_removed << " outliers) -> " << object_points.size() << " points, size [" << size.x() << ", "
     << size.y() << ", " << size.z() << "] m, " << seconds * 1e3 << " ms";
  return os.str();
}

void validate_depth_and_camera(const DepthView& depth, const Camera& camera) {
  camera.intrinsics.validate();
  const auto& K = camera.intrinsics;
  VG_CHECK(depth.width == K.width && depth.height == K.height,
           "perception: depth image is " << depth.width << "x" << depth.height << " but the camera is " << K.width
                                         << "x" << K.height);
  validate_depth(depth, "perception: depth image");
  VG_CHECK(depth.valid_count() > 0,
           "perception: depth image (" << depth.width << "x" << depth.height << ") has no readings (all zero)");
}

namespace {

// The plane through 3 points as (unit normal, offset); false when they are (nearly) collinear.
bool plane_through(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, Eigen::Vector3d* n,
                   double* d) {
  Eigen::Vector3d m = (b - a).cross(c - a);
  const double len = m.norm();
  if (len < 1e-12) return false;
  *n = m / len;
  *d = -n->dot(a);
  return true;
}

// Least-squares plane (smallest principal axis) through the points within `dist` of (n, d).
int refine_plane(const std::vector<Eigen::Vector3d>& pts, double dist, Eigen::Vector3d* n, double* d) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& p : pts)
    if (std::abs(n->dot(p) + *d) <= dist) mean += p, ++count;
  if (count < 3) return count;
  mean /= count;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts)
    if (std::abs(n->dot(p) + *d) <= dist) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
  eig.computeDirect(cov);
  Eigen::Vector3d m = eig.eigenvectors().col(0).normalized();
  if (m.dot(*n) < 0) m = -m;
  *n = m;
  *d = -m.dot(mean);
  return count;
}

// Our RANSAC: at most `iterations` minimal samples (3 points) from a fixed-seed stream, stopping
// early at 99% confidence; with a known up axis, planes tilted beyond the limit are rejected;
// the best plane is refined twice by least squares on its inliers (as PCL's
// setOptimizeCoefficients does). Returns the inlier count.
int ransac_plane(const std::vector<Eigen::Vector3d>& pts, const PerceptionOptions& o, const Eigen::Vector3d* up,
                 Eigen::Vector3d* best_n, double* best_d) {
  const int n = static_cast<int>(pts.size());
  const double cos_tilt = std::cos(o.table_max_tilt_deg * M_PI / 180.0);
  Rng rng(12345);
  int best = 0;
  double needed = o.ransac_iterations;
  for (int it = 0; it < o.ransac_iterations && it < needed; ++it) {
    const int i = static_cast<int>(rng.integer(0, n - 1));
    const int j = static_cast<int>(rng.integer(0, n - 1));
    const int k = static_cast<int>(rng.integer(0, n - 1));
    if (i == j || j == k || i == k) continue;
    Eigen::Vector3d nn;
    double dd;
    if (!plane_through(pts[static_cast<size_t>(i)], pts[static_cast<size_t>(j)], pts[static_cast<size_t>(k)], &nn, &dd))
      continue;
    if (up && std::abs(nn.dot(*up)) < cos_tilt) continue;
    int count = 0;
    for (const auto& p : pts) count += std::abs(nn.dot(p) + dd) <= o.ransac_distance;
    if (count > best) {
      best = count;
      *best_n = nn;
      *best_d = dd;
      needed = ransac_trials_needed(count, n);
    }
  }
  if (best < 3) return best;
  for (int pass = 0; pass < 2; ++pass) {
    Eigen::Vector3d nn = *best_n;
    double dd = *best_d;
    if (refine_plane(pts, o.ransac_distance, &nn, &dd) < 3) break;
    if (up && std::abs(nn.dot(*up)) < cos_tilt) break;  // keep the sampled plane
    *best_n = nn;
    *best_d = dd;
  }
  best = 0;
  for (const auto& p : pts) best += std::abs(best_n->dot(p) + *best_d) <= o.ransac_distance;
  return best;
}

// Table plane on the strided pixels; normal towards the camera.
TablePlane fit_table(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& pixels, int width,
                     const Camera& camera, const PerceptionOptions& o, PerceptionResult& r) {
  std::vector<Eigen::Vector3d> samples;
  samples.reserve(points.size() / static_cast<size_t>(o.plane_stride * o.plane_stride) + 1);
  for (size_t n = 0; n < points.size(); ++n) {
    const int u = pixels[n] % width, v = pixels[n] / width;
    if (u % o.plane_stride == 0 && v % o.plane_stride == 0) samples.push_back(points[n]);
  }
  r.plane_samples = static_cast<int>(samples.size());
  VG_CHECK(samples.size() >= 3,
           "perception: only " << samples.size() << " depth readings to fit the table plane, need at least 3");
  const bool constrained = o.use_camera_pose && camera.has_pose;
  const Eigen::Vector3d up_camera = camera.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ();
  TablePlane t;
  r.table_inliers =
      o.plane_method == PlaneMethod::kPcl
          ? pcl_backend::fit_plane(samples, o.ransac_distance, o.ransac_iterations, constrained ? &up_camera : nullptr,
                                   o.table_max_tilt_deg * M_PI / 180.0, &t.normal, &t.offset)
          : ransac_plane(samples, o, constrained ? &up_camera : nullptr, &t.normal, &t.offset);
  const int needed = std::max(3, static_cast<int>(std::ceil(o.min_table_fraction * samples.size())));
  VG_CHECK(r.table_inliers >= needed, "perception: no table plane found ("
                                          << r.table_inliers << " of " << samples.size()
                                          << " sampled points on the best plane, need " << needed
                                          << (constrained ? ", normal within the tilt limit of world z" : "") << ")");
  if (t.offset < 0.0) {  // camera (origin) on the positive side: normal points up, towards it
    t.normal = -t.normal;
    t.offset = -t.offset;
  }
  return t;
}

// Voxel-grid downsampling by hashing: leaf index of every input point, leaf centroids in order of
// first occurrence (deterministic).
void downsample(const std::vector<Eigen::Vector3d>& pts, double leaf, std::vector<Eigen::Vector3d>& out,
                std::vector<int>& leaf_of) {
  leaf_of.resize(pts.size());
  out.clear();
  if (leaf <= 0.0) {
    out = pts;
    for (size_t n = 0; n < pts.size(); ++n) leaf_of[n] = static_cast<int>(n);
    return;
  }
  std::unordered_map<std::uint64_t, int> index;
  index.reserve(pts.size());
  std::vector<int> count;
  const double inv = 1.0 / leaf;
  const auto key_of = [&](double c) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c * inv)) + (1 << 20)) & 0x1FFFFF;
  };
  for (size_t n = 0; n < pts.size(); ++n) {
    const std::uint64_t key = (key_of(pts[n].x()) << 42) | (key_of(pts[n].y()) << 21) | key_of(pts[n].z());
    auto [it, inserted] = index.emplace(key, static_cast<int>(out.size()));
    if (inserted) {
      out.push_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    out[static_cast<size_t>(it->second)] += pts[n];
    ++count[static_cast<size_t>(it->second)];
    leaf_of[n] = it->second;
  }
  for (size_t l = 0; l < out.size(); ++l) out[l] /= count[l];
}

}  // namespace

namespace {

// The statistical outlier filter's grid cell: ~ 0.9 x the distance to the k-th neighbour on a
// surface sampled every voxel_leaf (fastest in a sweep: smaller cells need a second ring of hash
// lookups, larger ones hold more candidates).
double outlier_grid_cell(const PerceptionOptions& o) {
  const double spacing = o.voxel_leaf > 0.0 ? o.voxel_leaf : 0.003;
  return 0.9 * spacing * std::sqrt(std::max(1.0, o.outlier_mean_k / M_PI));
}

// Step 7: the full-resolution points [n] whose leaf (leaf_of [n]) was kept, the object frame on
// `table`, and the time since t0, into r. Throws when fewer than 3 points remain.
void finish_object(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& leaf_of,
                   const std::vector<char>& keep_leaf, const TablePlane& table, const PerceptionOptions& o,
                   std::chrono::steady_clock::time_point t0, PerceptionResult& r) {
  r.object_points.reserve(points.size());
  for (size_t n = 0; n < points.size(); ++n)
    if (keep_leaf[static_cast<size_t>(leaf_of[n])]) r.object_points.push_back(points[n]);
  VG_CHECK(r.object_points.size() >= 3,
           "perception: the object cluster kept " << r.object_points.size() << " points after outlier removal");
  r.frame = compute_object_frame(r.object_points, table, o.frame);
  r.camera_from_object = r.frame.camera_from_object;
  r.size = r.frame.size;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

PerceptionResult perceive(const DepthView& depth, const Camera& camera, const PerceptionOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  validate_depth_and_camera(depth, camera);
  PerceptionResult r;
  const auto& K = camera.intrinsics;

  // 2. Back-projection of the readings in range.
  std::vector<Eigen::Vector3d> points;
  std::vector<int> pixels;
  points.reserve(depth.size());
  pixels.reserve(depth.size());
  const double ifx = 1.0 / K.fx, ify = 1.0 / K.fy;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth.at(u, v);
      if (z <= 0.0 || z < o.min_depth || z > o.max_depth) continue;
      points.emplace_back((u - K.cx) * z * ifx, (v - K.cy) * z * ify, z);
      pixels.push_back(v * depth.width + u);
    }
  }
  r.valid_pixels = static_cast<int>(points.size());
  VG_CHECK(!points.empty(), "perception: no depth readings between min_depth " << o.min_depth << " m and max_depth "
                                                                               << o.max_depth << " m");

  // 3. Table plane.
  r.table = fit_table(points, pixels, depth.width, camera, o, r);
  const TablePlane& table = r.table;

  // 4. Points above the table, within the workspace.
  Eigen::Vector3d axis_point = Eigen::Vector3d::Zero();
  const bool use_workspace = o.workspace_radius > 0.0 && std::abs(table.normal.z()) > 1e-6;
  if (use_workspace) axis_point = Eigen::Vector3d(0, 0, -table.offset / table.normal.z());
  std::vector<Eigen::Vector3d> above;
  above.reserve(points.size() / 4);
  for (const auto& p : points) {
    const double h = table.height(p);
    if (h <= o.above_table_margin || h > o.max_object_height) continue;
    if (use_workspace) {
      const Eigen::Vector3d d = p - axis_point;
      if ((d - d.dot(table.normal) * table.normal).norm() > o.workspace_radius) continue;
    }
    above.push_back(p);
  }
  r.above_table = static_cast<int>(above.size());
  const auto nothing_above = [&]() {
    VG_FAIL("perception: no object above the table (" << r.above_table << " points above plane, min cluster size "
                                                      << o.min_cluster_size << ")");
  };
  if (static_cast<int>(above.size()) < o.min_cluster_size) nothing_above();

  // 5. Downsample, cluster, choose.
  std::vector<Eigen::Vector3d> cloud;
  std::vector<int> leaf_of;
  downsample(above, o.voxel_leaf, cloud, leaf_of);
  r.downsampled = static_cast<int>(cloud.size());
  const bool pcl_clusters = o.cluster_method == ClusterMethod::kPcl;
  const std::vector<std::vector<int>> clusters =
      pcl_clusters ? pcl_backend::euclidean_clusters(cloud, o.cluster_tolerance, o.min_cluster_size, o.max_cluster_size)
                   : euclidean_clusters(cloud, o.cluster_tolerance, o.min_cluster_size, o.max_cluster_size);
  r.clusters = static_cast<int>(clusters.size());
  if (clusters.empty()) nothing_above();
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < clusters.size(); ++c) {
    double score = 0.0;
    if (o.choice == ClusterChoice::kLargest) {
      score = static_cast<double>(clusters[c].size());
    } else {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (int i : clusters[c]) m += cloud[static_cast<size_t>(i)];
      m /= static_cast<double>(clusters[c].size());
      const Eigen::Vector2d uv(K.fx * m.x() / m.z() + K.cx, K.fy * m.y() / m.z() + K.cy);
      score = -(uv - Eigen::Vector2d(K.cx, K.cy)).norm();
    }
    if (score > best_score) {
      best_score = score;
      best = c;
    }
  }
  const std::vector<int>& chosen = clusters[best];
  r.cluster_points = static_cast<int>(chosen.size());

  // 6. Statistical outlier removal on the chosen cluster (indices into `cloud`).
  std::vector<char> keep_leaf(cloud.size(), 0);
  if (o.outlier_mean_k > 0) {
    std::vector<Eigen::Vector3d> sub;
    sub.reserve(chosen.size());
    for (int i : chosen) sub.push_back(cloud[static_cast<size_t>(i)]);
    const std::vector<int> kept =
        pcl_clusters ? pcl_backend::statistical_inliers(sub, o.outlier_mean_k, o.outlier_stddev)
                     : statistical_inliers(sub, o.outlier_mean_k, o.outlier_stddev, outlier_grid_cell(o));
    for (int k : kept) keep_leaf[static_cast<size_t>(chosen[static_cast<size_t>(k)])] = 1;
    r.outliers_removed = static_cast<int>(chosen.size() - kept.size());
  } else {
    for (int i : chosen) keep_leaf[static_cast<size_t>(i)] = 1;
  }

  // 7. Full-resolution object points and the object frame.
  finish_object(above, leaf_of, keep_leaf, table, o, t0, r);
  return r;
}

PerceptionResult perceive_cluster(const std::vector<Eigen::Vector3d>& points, const TablePlane& table,
                                  const PerceptionOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  o.validate();
  PerceptionResult r;
  r.table = table;
  r.above_table = static_cast<int>(points.size());
  std::vector<Eigen::Vector3d> cloud;
  std::vector<int> leaf_of;
  downsample(points, o.voxel_leaf, cloud, leaf_of);
  r.downsampled = r.cluster_points = static_cast<int>(cloud.size());
  r.clusters = 1;
  std::vector<char> keep_leaf(cloud.size(), 1);
  if (o.outlier_mean_k > 0) {
    std::fill(keep_leaf.begin(), keep_leaf.end(), 0);
    const std::vector<int> kept =
        o.cluster_method == ClusterMethod::kPcl
            ? pcl_backend::statistical_inliers(cloud, o.outlier_mean_k, o.outlier_stddev)
            : statistical_inliers(cloud, o.outlier_mean_k, o.outlier_stddev, outlier_grid_cell(o));
    for (int k : kept) keep_leaf[static_cast<size_t>(k)] = 1;
    r.outliers_removed = static_cast<int>(cloud.size() - kept.size());
  }
  finish_object(points, leaf_of, keep_leaf, table, o, t0, r);
  return r;
}

std::vector<Eigen::Vector3d> object_points_in_object_frame(const PerceptionResult& result) {
  return transform_points(result.camera_from_object.inverse(), result.object_points);
}

VoxelGrid perceive_and_voxelize(const DepthView& depth, const Camera& camera, const PerceptionOptions& options,
                                PerceptionResult* result) {
  PerceptionResult r = perceive(depth, camera, options);
  VoxelGrid grid = voxelize_points(object_points_in_object_frame(r), r.size);
  if (result) *result = std::move(r);
  return grid;
}

}  // namespace voxgrasp
