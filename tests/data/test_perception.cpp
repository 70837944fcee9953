// data/object_frame and data/perception: the table plane from noisy renders, the object frame of
// boxes at known yaws, cluster choice, partial/full grids lining up, and clear errors.
#include <gtest/gtest.h>

#include <omp.h>
#include "tests/expect_error.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/random.h"
#include "data/geometry/primitives.h"
#include "data/geometry/voxelize.h"
#include "data/perception/object_frame.h"
#include "data/perception/pcl_backend.h"
#include "data/perception/perception.h"
#include "data/perception/point_clusters.h"
#include "data/render/camera.h"
#include "data/render/renderer.h"
#include "data/render/sensor_noise.h"

using namespace voxgrasp;

namespace {

constexpr double kDeg = M_PI / 180.0;

using test::expect_error;

double angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)) / kDeg;
}

// A camera `distance` from `target`, `elevation_deg` above the table, at `azimuth_deg` about z.
Camera camera_at(const Eigen::Vector3d& target, double distance, double elevation_deg, double azimuth_deg) {
  const double e = elevation_deg * kDeg, a = azimuth_deg * kDeg;
  const Eigen::Vector3d eye =
      target + distance * Eigen::Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
  Camera cam;
  cam.world_from_camera = look_at(eye, target);
  cam.has_pose = true;
  return cam;
}

Eigen::Isometry3d box_on_table(const Eigen::Vector3d& size, double yaw_deg, const Eigen::Vector2d& xy) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(xy.x(), xy.y(), size.z() / 2);  // make_box is centred at its origin
  return T;
}

DepthImage noisy_render(const DepthRenderer& renderer, const Camera& cam, const Eigen::Isometry3d& world_from_object,
                        std::uint64_t seed) {
  RenderOutput out = renderer.render_full(cam, world_from_object);
  Rng rng(seed);
  apply_sensor_noise(out.depth, cam.intrinsics, SensorNoiseOptions{}, rng, &out.normals);
  return out.depth;
}

// Table plane (world z = 0) in the camera frame, normal up.
TablePlane true_table(const Camera& cam) {
  const Eigen::Isometry3d camera_from_world = cam.world_from_camera.inverse();
  TablePlane t;
  t.normal = camera_from_world.linear() * Eigen::Vector3d::UnitZ();
  t.offset = -t.normal.dot(camera_from_world.translation());
  return t;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Object frame on synthetic points.

TEST(ObjectFrame, BoxSurfacePointsGiveItsAxesSizeAndCentre) {
  // Points on the top and two sides of a 0.2 x 0.1 x 0.08 box resting on z = 0 at yaw 25°, as many
  // on each face whatever its area (a view-dependent density that tilts plain PCA by ~8°), seen from
  // a "camera" frame that is the world frame shifted so the camera (origin) is at (-0.6, -0.4, 0.5).
  const double yaw = 25 * kDeg;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d centre(0.0, 0.0, 0.04), half(0.1, 0.05, 0.04);
  const Eigen::Vector3d eye(-0.6, -0.4, 0.5);
  std::vector<Eigen::Vector3d> pts;
  Rng rng(3);
  for (int n = 0; n < 12000; ++n) {
    Eigen::Vector3d local(rng.uniform(-1, 1) * half.x(), rng.uniform(-1, 1) * half.y(), rng.uniform(-1, 1) * half.z());
    const int face = n % 3;  // top, -x side, -y side (those facing the eye)
    if (face == 0) local.z() = half.z();
    if (face == 1) local.x() = -half.x();
    if (face == 2) local.y() = -half.y();
    pts.push_back(centre + R * local - eye);
  }
  TablePlane table;
  table.normal = Eigen::Vector3d::UnitZ();
  table.offset = eye.z();  // world z = 0  <=>  p_cam.z = -eye.z
  const ObjectFrame f = compute_object_frame(pts, table);
  const Eigen::Matrix3d A = f.camera_from_object.linear();
  EXPECT_NEAR(A.determinant(), 1.0, 1e-9);
  EXPECT_LT(angle_deg(A.col(2), Eigen::Vector3d::UnitZ()), 1e-6);
  // x along the box's long side (up to sign), pointing away from the camera.
  EXPECT_LT(std::min(angle_deg(A.col(0), R.col(0)), angle_deg(A.col(0), -R.col(0))), 3.0);
  const Eigen::Vector3d horizontal_centroid(f.centroid.x(), f.centroid.y(), 0.0);
  EXPECT_GT(A.col(0).dot(horizontal_centroid), 0.0);
  EXPECT_TRUE(f.resting);
  EXPECT_NEAR(f.size.x(), 0.2, 0.01);
  EXPECT_NEAR(f.size.y(), 0.1, 0.01);
  EXPECT_NEAR(f.size.z(), 0.08, 1e-3);
  // Origin = box centre (not the centroid of the one-sided points).
  EXPECT_LT((f.camera_from_object.translation() - (centre - eye)).norm(), 0.005);
  EXPECT_GT((f.centroid - (centre - eye)).norm(), 0.01);
}

TEST(ObjectFrame, FloatingObjectUsesItsLowestPointAndRejectsTooFewPoints) {
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 5; ++j) pts.emplace_back(0.01 * i, 0.01 * j, 1.0 + 0.002 * (i + j));
  TablePlane table;
  table.normal = Eigen::Vector3d(0, 0, -1);  // camera at origin above the plane z = 1.5
  table.offset = 1.5;
  const ObjectFrame f = compute_object_frame(pts, table);
  EXPECT_FALSE(f.resting);
  EXPECT_NEAR(f.size.x(), 0.09, 1e-9);
  EXPECT_NEAR(f.size.y(), 0.04, 1e-9);
  EXPECT_NEAR(f.size.z(), 0.002 * 13, 1e-9);
  expect_error([&] { compute_object_frame({pts[0], pts[1]}, table); }, "2 points, need at least 3");
  table.normal = Eigen::Vector3d(0, 0, -2);
  expect_error([&] { compute_object_frame(pts, table); }, "table normal has length 2");
}

// ---------------------------------------------------------------------------------------------
// Hash-grid clustering and outlier removal against brute force (PCL's definitions).

namespace {

// Random blobs plus scattered points, in a 0.3 m cube.
std::vector<Eigen::Vector3d> blobs(std::uint64_t seed, int n) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> centres;
  for (int c = 0; c < 5; ++c) centres.emplace_back(rng.uniform(0, 0.3), rng.uniform(0, 0.3), rng.uniform(0, 0.3));
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    if (i % 10 == 9) {
      pts.emplace_back(rng.uniform(0, 0.3), rng.uniform(0, 0.3), rng.uniform(0, 0.3));
    } else {
      const Eigen::Vector3d& c = centres[static_cast<size_t>(i % 5)];
      pts.push_back(c + Eigen::Vector3d(rng.normal(0, 0.01), rng.normal(0, 0.01), rng.normal(0, 0.01)));
    }
  }
  return pts;
}

}  // namespace

TEST(PointClusters, EuclideanClustersEqualBruteForce) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto pts = blobs(seed, 1200);
    const double tol = 0.008 + 0.004 * static_cast<double>(seed);
    // Brute force: flood fill over all pairs.
    std::vector<int> label(pts.size(), -1);
    std::vector<std::vector<int>> expected;
    for (size_t s = 0; s < pts.size(); ++s) {
      if (label[s] >= 0) continue;
      std::vector<int> q{static_cast<int>(s)};
      label[s] = static_cast<int>(expected.size());
      for (size_t h = 0; h < q.size(); ++h)
        for (size_t j = 0; j < pts.size(); ++j)
          if (label[j] < 0 && (pts[j] - pts[static_cast<size_t>(q[h])]).norm() <= tol) {
            label[j] = label[s];
            q.push_back(static_cast<int>(j));
          }
      std::sort(q.begin(), q.end());
      if (q.size() >= 5 && q.size() <= 400) expected.push_back(q);
    }
    std::stable_sort(expected.begin(), expected.end(),
                     [](const auto& a, const auto& b) { return a.size() > b.size(); });
    const auto got = euclidean_clusters(pts, tol, 5, 400);
    ASSERT_EQ(got.size(), expected.size()) << "seed " << seed;
    for (size_t c = 0; c < got.size(); ++c) EXPECT_EQ(got[c], expected[c]) << "seed " << seed << " cluster " << c;
  }
}

TEST(PointClusters, StatisticalInliersEqualBruteForce) {
  for (int k : {4, 16}) {
    const auto pts = blobs(7 + static_cast<std::uint64_t>(k), 900);
    std::vector<double> mean_dist(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) {
      std::vector<double> d;
      for (size_t j = 0; j < pts.size(); ++j)
        if (j != i) d.push_back((pts[j] - pts[i]).norm());
      std::sort(d.begin(), d.end());
      double s = 0;
      for (int m = 0; m < k; ++m) s += d[static_cast<size_t>(m)];
      mean_dist[i] = s / k;
    }
    double mean = 0, sq = 0;
    for (double d : mean_dist) mean += d, sq += d * d;
    const double n = static_cast<double>(pts.size());
    mean /= n;
    const double limit = mean + 1.5 * std::sqrt((sq - n * mean * mean) / (n - 1));
    std::vector<int> expected;
    for (size_t i = 0; i < pts.size(); ++i)
      if (mean_dist[i] <= limit) expected.push_back(static_cast<int>(i));
    for (double cell : {0.004, 0.02}) {
      const auto got = statistical_inliers(pts, k, 1.5, cell);
      EXPECT_EQ(got, expected) << "k " << k << " cell " << cell;
    }
    EXPECT_LT(expected.size(), pts.size());  // the scattered points are removed
  }
}

#if EIGEN_MAX_ALIGN_BYTES <= 16
TEST(PointClusters, PclClustersAndInliersEqualTheHashGrid) {
  // pcl::EuclideanClusterExtraction / StatisticalOutlierRemoval against ours on the same clouds.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const auto pts = blobs(seed, 1500);
    const double tol = 0.008 + 0.004 * static_cast<double>(seed);
    const auto ours = euclidean_clusters(pts, tol, 5, 400);
    ASSERT_GE(ours.size(), 2u) << "seed " << seed;
    EXPECT_EQ(pcl_backend::euclidean_clusters(pts, tol, 5, 400), ours) << "seed " << seed;
  }
  for (int k : {4, 16}) {
    const auto pts = blobs(20 + static_cast<std::uint64_t>(k), 1100);
    const auto ours = statistical_inliers(pts, k, 1.5, 0.01);
    EXPECT_LT(ours.size(), pts.size());
    EXPECT_EQ(pcl_backend::statistical_inliers(pts, k, 1.5), ours) << "k " << k;
  }
  // Fewer than k + 1 points: all kept by both.
  const std::vector<Eigen::Vector3d> few(5, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(pcl_backend::statistical_inliers(few, 16, 1.0), statistical_inliers(few, 16, 1.0, 0.01));
  EXPECT_TRUE(pcl_backend::euclidean_clusters({}, 0.01, 1, 10).empty());
}
#endif

// ---------------------------------------------------------------------------------------------
// Perception on renders.

TEST(Perception, RansacRecoversTheTableFromNoisyRenders) {
  const Eigen::Vector3d box_size(0.16, 0.09, 0.12);
  DepthRenderer renderer(make_box(box_size));
  for (int trial = 0; trial < 4; ++trial) {
    const Camera cam = camera_at(Eigen::Vector3d(0, 0, 0.05), 0.6 + 0.1 * trial, 35 + 10 * trial, -120 + 70 * trial);
    const DepthImage depth = noisy_render(renderer, cam, box_on_table(box_size, 10 * trial, {0.0, 0.0}), 100 + trial);
    for (const char* method : {"pcl", "ransac"}) {
      for (bool use_pose : {true, false}) {
        PerceptionOptions opts;
        opts.use_camera_pose = use_pose;
        opts.plane_method = plane_method_from_string(method);
        const PerceptionResult r = perceive(depth, cam, opts);
        const TablePlane truth = true_table(cam);
        EXPECT_LT(angle_deg(r.table.normal, truth.normal), 1.0) << method << " trial " << trial << " pose " << use_pose;
        // Offset = distance of the camera from the plane.
        EXPECT_NEAR(r.table.offset, truth.offset, 0.005) << method << " trial " << trial << " pose " << use_pose;
        EXPECT_GT(r.table_inliers, r.plane_samples / 2) << method;
      }
    }
  }
}

TEST(Perception, BoxFrameMatchesItsAxesAtKnownYaws) {
  const Eigen::Vector3d box_size(0.20, 0.10, 0.07);
  DepthRenderer renderer(make_box(box_size));
  const double yaws[] = {0.0, 30.0, -55.0, 80.0, 135.0};
  for (int t = 0; t < 5; ++t) {
    const Eigen::Vector2d xy(0.03 * (t - 2), -0.02 * (t - 2));
    const Camera cam = camera_at(Eigen::Vector3d(xy.x(), xy.y(), 0.03), 0.7, 40 + 6 * t, 20 + 50 * t);
    const Eigen::Isometry3d world_from_box = box_on_table(box_size, yaws[t], xy);
    const DepthImage depth = noisy_render(renderer, cam, world_from_box, 7 + t);
    for (const char* variant : {"default", "own", "pcl"}) {
      PerceptionOptions opts;  // "default": what datagen and planning run
      if (std::string(variant) != "default") {
        const bool pcl = std::string(variant) == "pcl";
        opts.plane_method = pcl ? PlaneMethod::kPcl : PlaneMethod::kRansac;
        opts.cluster_method = pcl ? ClusterMethod::kPcl : ClusterMethod::kGrid;
      }
      const PerceptionResult r = perceive(depth, cam, opts);
      const Eigen::Isometry3d world_from_object = r.world_from_object(cam);
      const Eigen::Matrix3d A = world_from_object.linear();
      const Eigen::Matrix3d B = world_from_box.linear();
      SCOPED_TRACE(std::string(variant) + ", yaw " + std::to_string(yaws[t]) + ", " + r.str());
      // The table must be found within 1° and 5 mm as well.
      const TablePlane truth = true_table(cam);
      EXPECT_LT(angle_deg(r.table.normal, truth.normal), 1.0);
      EXPECT_NEAR(r.table.offset, truth.offset, 0.005);
      EXPECT_LT(angle_deg(A.col(2), Eigen::Vector3d::UnitZ()), 1.0);
      // The box is symmetric under 180° about each axis: compare up to sign.
      EXPECT_LT(std::min(angle_deg(A.col(0), B.col(0)), angle_deg(A.col(0), -B.col(0))), 3.0);
      EXPECT_LT(std::min(angle_deg(A.col(1), B.col(1)), angle_deg(A.col(1), -B.col(1))), 3.0);
      // Size and centre: the visible sides bound x and y (within noise), z runs from the table.
      EXPECT_NEAR(r.size.x(), box_size.x(), 0.012);
      EXPECT_NEAR(r.size.y(), box_size.y(), 0.012);
      EXPECT_NEAR(r.size.z(), box_size.z(), 0.006);
      EXPECT_LT((world_from_object.translation() - world_from_box.translation()).norm(), 0.012);
      EXPECT_TRUE(r.frame.resting);
      EXPECT_GT(r.object_points.size(), 1000u);
    }
  }
}

namespace {

// A random box on the table seen from a random viewpoint, with sensor noise (scene `index`).
struct StressScene {
  Camera camera;
  DepthImage depth;
};

StressScene stress_scene(std::uint64_t index) {
  Rng rng = Rng::stream(77, index);
  const Eigen::Vector3d size(rng.uniform(0.05, 0.22), rng.uniform(0.05, 0.15), rng.uniform(0.04, 0.2));
  DepthRenderer renderer(make_box(size));
  const Eigen::Vector2d xy(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05));
  StressScene s;
  s.camera = camera_at(Eigen::Vector3d(xy.x(), xy.y(), size.z() / 2), rng.uniform(0.55, 0.95), rng.uniform(30, 70),
                       rng.uniform(-180, 180));
  s.depth = noisy_render(renderer, s.camera, box_on_table(size, rng.uniform(-90, 90), xy), rng.next());
  return s;
}

}  // namespace

// A round object meets the table where the camera cannot see: the lowest visible point of a sphere
// seen from 35-59° above the table is centimetres up. With the default resting tolerance (1 cm)
// its box floats above the table; with frame.resting_tolerance 0.1 the box starts at the table and
// holds the whole sphere (docs/perception.md, "Object frame").
TEST(Perception, RoundObjectsBoxFloatsByDefaultAndReachesTheTableWithAWiderTolerance) {
  const double r = 0.05;
  DepthRenderer renderer(make_sphere(r, 96, 48));
  for (int t = 0; t < 3; ++t) {
    const Camera cam = camera_at(Eigen::Vector3d(0, 0, r), 0.6, 35 + 12 * t, 30 + 100 * t);
    Eigen::Isometry3d world_from_sphere = Eigen::Isometry3d::Identity();
    world_from_sphere.translation() = Eigen::Vector3d(0, 0, r);
    const DepthImage depth = noisy_render(renderer, cam, world_from_sphere, 40 + t);
    const PerceptionResult floating = perceive(depth, cam, {});
    EXPECT_FALSE(floating.frame.resting);
    EXPECT_LT(floating.size.z(), 2 * r - 0.01);
    PerceptionOptions wide;
    wide.frame.resting_tolerance = 0.1;
    const PerceptionResult p = perceive(depth, cam, wide);
    SCOPED_TRACE("elevation " + std::to_string(35 + 12 * t) + "°, " + p.str());
    const Eigen::Isometry3d world_from_object = p.world_from_object(cam);
    double lowest_visible = 1e9;
    for (const Eigen::Vector3d& q : p.object_points) lowest_visible = std::min(lowest_visible, p.table.height(q));
    EXPECT_GT(lowest_visible, 0.01) << "the camera sees the contact: the case is not exercised";
    EXPECT_TRUE(p.frame.resting);
    EXPECT_NEAR(p.size.z(), 2 * r, 0.006);
    // The box bottom lies on the table, and the true sphere's bottom is inside the box.
    const Eigen::Vector3d bottom = world_from_object * Eigen::Vector3d(0, 0, -0.5 * p.size.z());
    EXPECT_NEAR(bottom.z(), 0.0, 0.004);
  }
}

TEST(Perception, ParallelCallsMatchSerialAndPclMatchesTheGrid) {
  // Every plane x cluster method on varied noisy renders, first one by one, then all at once on
  // >= 2 OpenMP threads: the same results (thread safety), and PCL's clusters and outlier removal
  // keep exactly our points. VOXGRASP_PERCEPTION_STRESS=N sets the scene count (4 calls each;
  // the ASan run in docs/perception.md used 75, i.e. 300 parallel calls).
  int scenes = 12;
  if (const char* env = std::getenv("VOXGRASP_PERCEPTION_STRESS")) scenes = std::max(1, std::atoi(env));
  std::vector<StressScene> input;
  for (int s = 0; s < scenes; ++s) input.push_back(stress_scene(static_cast<std::uint64_t>(s)));
  const int combos = 4;  // bit 0: PCL plane, bit 1: PCL clusters
  const auto options = [](int combo) {
    PerceptionOptions o;
    o.plane_method = (combo & 1) ? PlaneMethod::kPcl : PlaneMethod::kRansac;
    o.cluster_method = (combo & 2) ? ClusterMethod::kPcl : ClusterMethod::kGrid;
    return o;
  };
  struct Outcome {
    std::string error;
    PerceptionResult r;
  };
  const auto run = [&](int item) {
    Outcome out;
    const StressScene& sc = input[static_cast<size_t>(item / combos)];
    try {
      out.r = perceive(sc.depth, sc.camera, options(item % combos));
    } catch (const Error& e) {
      out.error = e.what();
    }
    return out;
  };
  const int items = scenes * combos;
  std::vector<Outcome> serial(static_cast<size_t>(items)), parallel(static_cast<size_t>(items));
  for (int i = 0; i < items; ++i) serial[static_cast<size_t>(i)] = run(i);
  int threads_seen = 0;
#pragma omp parallel for schedule(dynamic) num_threads(std::max(2, omp_get_max_threads()))
  for (int i = 0; i < items; ++i) {
    parallel[static_cast<size_t>(i)] = run(i);
#pragma omp critical
    threads_seen = std::max(threads_seen, omp_get_num_threads());
  }
  EXPECT_GE(threads_seen, 2);
  int perceived = 0;
  for (int i = 0; i < items; ++i) {
    const Outcome& a = serial[static_cast<size_t>(i)];
    const Outcome& b = parallel[static_cast<size_t>(i)];
    SCOPED_TRACE("scene " + std::to_string(i / combos) + " combo " + std::to_string(i % combos));
    EXPECT_EQ(a.error, b.error);
    if (!a.error.empty() || !b.error.empty()) continue;
    ++perceived;
    EXPECT_EQ(a.r.table.normal, b.r.table.normal);
    EXPECT_EQ(a.r.table.offset, b.r.table.offset);
    EXPECT_EQ(a.r.object_points, b.r.object_points);
    EXPECT_EQ(a.r.size, b.r.size);
    if (i % combos >= 2) {  // PCL clusters: the same as the grid's with the same plane
      const Outcome& grid = serial[static_cast<size_t>(i - 2)];
      ASSERT_TRUE(grid.error.empty()) << grid.error;
      EXPECT_EQ(a.r.clusters, grid.r.clusters);
      EXPECT_EQ(a.r.cluster_points, grid.r.cluster_points);
      EXPECT_EQ(a.r.outliers_removed, grid.r.outliers_removed);
      EXPECT_EQ(a.r.object_points, grid.r.object_points);
    }
  }
  EXPECT_GE(perceived, items * 9 / 10) << "most random box scenes should be perceived";
}

TEST(Perception, PartialGridLiesInsideTheFullGridOfTheSameFrame) {
  const Eigen::Vector3d box_size(0.12, 0.08, 0.15);
  const TriangleMesh mesh = make_box(box_size);
  DepthRenderer renderer(mesh);
  const Camera cam = camera_at(Eigen::Vector3d(0, 0, 0.07), 0.65, 50, 60);
  const Eigen::Isometry3d world_from_box = box_on_table(box_size, 20, {0.0, 0.0});
  const DepthImage depth = noisy_render(renderer, cam, world_from_box, 11);
  PerceptionResult r;
  const VoxelGrid partial = perceive_and_voxelize(depth, cam, {}, &r);
  const Eigen::Isometry3d object_from_mesh =
      r.camera_from_object.inverse() * cam.world_from_camera.inverse() * world_from_box;
  const VoxelGrid full = voxelize_mesh_solid(mesh, object_from_mesh, r.size);
  const VoxelGrid full_dilated = dilate(full, 1);
  ASSERT_GT(partial.count(), 100);
  int outside = 0;
  for (int c = 0; c < VoxelGrid::kCells; ++c) outside += partial.cells[c] && !full_dilated.cells[c];
  EXPECT_LT(outside, partial.count() / 50)
      << outside << " of " << partial.count() << " partial cells outside the full grid";
  // The object spans the central 26 voxels along its largest extent.
  EXPECT_GT(full.count(), 26 * 10 * 10);
}

TEST(Perception, ClusterChoiceLargestOrNearestTheImageCentre) {
  // Two boxes in one mesh: a large one off to the side, a small one at the look-at point.
  TriangleMesh big =
      transform_mesh(make_box({0.22, 0.14, 0.12}), Eigen::Isometry3d(Eigen::Translation3d(0.0, 0.25, 0.06)));
  const TriangleMesh small =
      transform_mesh(make_box({0.06, 0.05, 0.05}), Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.025)));
  const int offset = big.num_vertices();
  big.vertices.insert(big.vertices.end(), small.vertices.begin(), small.vertices.end());
  for (const auto& t : small.triangles) big.triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  DepthRenderer renderer(big);
  const Camera cam = camera_at(Eigen::Vector3d(0, 0, 0.02), 0.8, 60, 0);
  const DepthImage depth = noisy_render(renderer, cam, Eigen::Isometry3d::Identity(), 5);
  PerceptionOptions opts;
  opts.choice = ClusterChoice::kLargest;
  const PerceptionResult largest = perceive(depth, cam, opts);
  EXPECT_EQ(largest.clusters, 2);
  EXPECT_NEAR(largest.size.z(), 0.12, 0.008);
  opts.choice = ClusterChoice::kNearestCenter;
  const PerceptionResult centre = perceive(depth, cam, opts);
  EXPECT_NEAR(centre.size.z(), 0.05, 0.006);
  EXPECT_LT(centre.size.x(), 0.09);
  // A workspace around the optical axis leaves only the small box.
  opts.choice = ClusterChoice::kLargest;
  opts.workspace_radius = 0.12;
  EXPECT_NEAR(perceive(depth, cam, opts).size.z(), 0.05, 0.006);
  EXPECT_EQ(cluster_choice_from_string("nearest_center"), ClusterChoice::kNearestCenter);
  expect_error([] { cluster_choice_from_string("biggest"); }, "unknown cluster choice 'biggest'");
}

TEST(Perception, BadInputGivesOneClearError) {
  const Eigen::Vector3d box_size(0.1, 0.1, 0.1);
  DepthRenderer renderer(make_box(box_size));
  const Camera cam = camera_at(Eigen::Vector3d(0, 0, 0.05), 0.7, 45, 30);
  const DepthImage good = noisy_render(renderer, cam, box_on_table(box_size, 0, {0, 0}), 1);
  ASSERT_NO_THROW(perceive(good, cam));

  DepthImage small(640, 480, 1.0f);
  expect_error([&] { perceive(small, cam); }, "depth image is 640x480 but the camera is 512x424");

  DepthImage nan = good;
  nan.at(100, 50) = std::numeric_limits<float>::quiet_NaN();
  expect_error([&] { perceive(nan, cam); }, "pixel (u 100, v 50) has depth nan");
  DepthImage inf = good;
  inf.at(3, 4) = std::numeric_limits<float>::infinity();
  EXPECT_THROW(perceive(inf, cam), Error);

  DepthImage zero(cam.intrinsics.width, cam.intrinsics.height, 0.0f);
  expect_error([&] { perceive(zero, cam); }, "no readings");

  // The object far outside the view: only the table is seen.
  const DepthImage table_only = noisy_render(renderer, cam, box_on_table(box_size, 0, {5.0, 5.0}), 2);
  expect_error([&] { perceive(table_only, cam); }, "perception: no object above the table (");

  // Random depths: no plane has the support of a table.
  DepthImage scatter(cam.intrinsics.width, cam.intrinsics.height);
  Rng rng(9);
  for (auto& d : scatter.depth) d = static_cast<float>(rng.uniform(0.5, 2.5));
  expect_error([&] { perceive(scatter, cam); }, "perception: no table plane found (");

  PerceptionOptions opts;
  opts.cluster_tolerance = -1;
  expect_error([&] { perceive(good, cam, opts); }, "perception options: cluster_tolerance must be > 0");
}

TEST(Perception, PclPlaneMethodAgreesOrIsRefusedInNativeBuilds) {
  const Eigen::Vector3d box_size(0.1, 0.12, 0.08);
  DepthRenderer renderer(make_box(box_size));
  const Camera cam = camera_at(Eigen::Vector3d(0, 0, 0.04), 0.75, 50, -40);
  const DepthImage depth = noisy_render(renderer, cam, box_on_table(box_size, 15, {0, 0}), 4);
  PerceptionOptions opts;
  opts.plane_method = plane_method_from_string("pcl");
#if EIGEN_MAX_ALIGN_BYTES > 16
  // Debian's PCL is built for 16-byte Eigen alignment; mixing it with this build corrupts the heap.
  expect_error([&] { perceive(depth, cam, opts); }, "plane_method 'pcl' is disabled in this build");
#else
  const PerceptionResult pcl = perceive(depth, cam, opts);
  PerceptionOptions own;
  own.plane_method = plane_method_from_string("ransac");
  const PerceptionResult ours = perceive(depth, cam, own);
  EXPECT_LT(angle_deg(pcl.table.normal, ours.table.normal), 0.5);
  EXPECT_NEAR(pcl.table.offset, ours.table.offset, 0.002);
#endif
  expect_error([] { plane_method_from_string("lmeds"); }, "unknown plane method 'lmeds'");
  EXPECT_EQ(cluster_method_from_string("pcl"), ClusterMethod::kPcl);
  EXPECT_STREQ(cluster_method_name(ClusterMethod::kGrid), "grid");
  expect_error([] { cluster_method_from_string("flann"); }, "unknown cluster method 'flann'");
}
