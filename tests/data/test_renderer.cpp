// Renderer against analytic ray casts, back-projection accuracy, and sensor noise behaviour.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include "core/error.h"
#include "data/geometry/primitives.h"
#include "data/render/camera.h"
#include "data/render/renderer.h"
#include "data/render/sensor_noise.h"

using namespace voxgrasp;

namespace {

Camera make_camera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  Camera c;
  c.world_from_camera = look_at(eye, target);
  c.has_pose = true;
  return c;
}

// Camera-frame ray of pixel (u, v) with z = 1, in the world.
void world_ray(const Camera& cam, int u, int v, Eigen::Vector3d* o, Eigen::Vector3d* d) {
  const CameraIntrinsics& k = cam.intrinsics;
  *o = cam.world_from_camera.translation();
  *d = cam.world_from_camera.rotation() * Eigen::Vector3d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
}

double table_t(const Eigen::Vector3d& o, const Eigen::Vector3d& d) { return d.z() < 0 ? -o.z() / d.z() : INFINITY; }

}  // namespace

TEST(Renderer, SphereMatchesAnalyticDepth) {
  const double r = 0.05;
  const TriangleMesh sphere = make_sphere(r, 256, 128);
  DepthRenderer renderer(sphere);
  const Eigen::Vector3d c(0.02, -0.01, r);  // resting on the table
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  world_from_object.translation() = c;
  world_from_object.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (const Eigen::Vector3d& eye : {Eigen::Vector3d(0.4, 0.3, 0.5), Eigen::Vector3d(-0.2, 0.5, 0.35)}) {
    const Camera cam = make_camera(eye, c);
    const RenderOutput out = renderer.render_full(cam, world_from_object);
    int object_px = 0, table_px = 0;
    double max_err = 0;
    for (int v = 0; v < cam.intrinsics.height; v += 2)
      for (int u = 0; u < cam.intrinsics.width; u += 2) {
        Eigen::Vector3d o, d;
        world_ray(cam, u, v, &o, &d);
        // Ray-sphere: |o + t d - c|^2 = r^2.
        const Eigen::Vector3d oc = o - c;
        const double A = d.squaredNorm(), B = 2 * d.dot(oc), C = oc.squaredNorm() - r * r;
        const double disc = B * B - 4 * A * C;
        // Distance of the ray line from the centre; skip a 1 mm band at the silhouette and grazing hits.
        const double line_dist = (oc - d * (oc.dot(d) / A)).norm();
        if (std::abs(line_dist - r) < 1e-3) continue;
        double expected = table_t(o, d);
        bool on_sphere = false;
        if (disc > 0) {
          const double t = (-B - std::sqrt(disc)) / (2 * A);
          const Eigen::Vector3d n = (o + t * d - c).normalized();
          if (std::abs(n.dot(d.normalized())) < 0.3) continue;
          if (t > 0 && t < expected) expected = t, on_sphere = true;
        }
        if (!std::isfinite(expected) || expected > renderer.options().max_depth) {
          EXPECT_EQ(out.depth.at(u, v), 0.0f);
          continue;
        }
        const double got = out.depth.at(u, v);
        max_err = std::max(max_err, std::abs(got - expected));
        ASSERT_NEAR(got, expected, 1e-4) << "pixel " << u << "," << v << (on_sphere ? " sphere" : " table");
        EXPECT_EQ(out.labels[size_t(v) * cam.intrinsics.width + u],
                  std::uint8_t(on_sphere ? PixelLabel::kObject : PixelLabel::kTable));
        (on_sphere ? object_px : table_px)++;
      }
    EXPECT_GT(object_px, 500) << "sphere visible";
    EXPECT_GT(table_px, 5000);
    RecordProperty("sphere_max_depth_error_m", std::to_string(max_err));
  }
}

TEST(Renderer, RotatedBoxMatchesAnalyticDepthAndBackprojectsOntoSurface) {
  const Eigen::Vector3d size(0.12, 0.07, 0.2);
  const TriangleMesh box = make_box(size, 2);
  DepthRenderer renderer(box);
  Eigen::Isometry3d world_from_object = Eigen::Isometry3d::Identity();
  world_from_object.linear() = Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world_from_object.translation() = Eigen::Vector3d(-0.03, 0.04, 0.1);
  const Eigen::Isometry3d object_from_world = world_from_object.inverse();
  const Camera cam = make_camera(Eigen::Vector3d(0.45, -0.35, 0.55), Eigen::Vector3d(-0.03, 0.04, 0.08));
  const DepthImage depth = renderer.render(cam, world_from_object);
  const Eigen::Vector3d half = 0.5 * size;
  int box_px = 0;
  double max_surface = 0;
  for (int v = 0; v < cam.intrinsics.height; ++v)
    for (int u = 0; u < cam.intrinsics.width; ++u) {
      Eigen::Vector3d o, d;
      world_ray(cam, u, v, &o, &d);
      // Slabs in the box frame.
      const Eigen::Vector3d ob = object_from_world * o, db = object_from_world.rotation() * d;
      double t0 = 0, t1 = INFINITY;
      for (int a = 0; a < 3; ++a) {
        double lo = (-half[a] - ob[a]) / db[a], hi = (half[a] - ob[a]) / db[a];
        if (lo > hi) std::swap(lo, hi);
        t0 = std::max(t0, lo), t1 = std::min(t1, hi);
      }
      double expected = table_t(o, d);
      bool on_box = false;
      if (t0 <= t1 && t0 < expected) expected = t0, on_box = true;
      ASSERT_NEAR(depth.at(u, v), expected, 1e-4) << "pixel " << u << "," << v;
      if (!on_box) continue;
      ++box_px;
      // Back-projection: distance to the box surface (max over axes of |p| - half, at a face = 0).
      const Eigen::Vector3d p =
          object_from_world * (cam.world_from_camera * backproject(cam.intrinsics, u, v, depth.at(u, v)));
      const double surface = std::abs(((p.cwiseAbs() - half)).maxCoeff());
      max_surface = std::max(max_surface, surface);
    }
  EXPECT_GT(box_px, 2000);
  EXPECT_LT(max_surface, 2e-3);
  EXPECT_LT(max_surface, 1e-5) << "noise-free renders are exact up to float precision";
}

TEST(Renderer, SpherePointsBackprojectOntoSurfaceAndPoseReuse) {
  const double r = 0.04;
  DepthRenderer renderer(make_sphere(r, 128, 64));
  for (int i = 0; i < 3; ++i) {  // one BVH, several poses
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.translation() = Eigen::Vector3d(0.05 * i, -0.03 * i, r);
    const Camera cam = make_camera(Eigen::Vector3d(0.3 + 0.1 * i, 0.4, 0.5), w.translation());
    const RenderOutput out = renderer.render_full(cam, w);
    std::vector<int> px;
    const auto pts = backproject_depth(out.depth, cam.intrinsics, &px);
    int n = 0;
    for (size_t j = 0; j < pts.size(); ++j) {
      if (out.labels[px[j]] != std::uint8_t(PixelLabel::kObject)) continue;
      const Eigen::Vector3d p = cam.world_from_camera * pts[j];
      EXPECT_LT(std::abs((p - w.translation()).norm() - r), 2e-3);
      ++n;
      // Normals face the camera and agree with the sphere's.
      const Eigen::Vector3f nc = out.normals[px[j]];
      const Eigen::Vector3d nw = cam.world_from_camera.rotation() * nc.cast<double>();
      EXPECT_GT(nw.dot((p - w.translation()).normalized()), 0.99);
    }
    EXPECT_GT(n, 1000);
  }
}

TEST(Renderer, FiniteTableEmptyMeshAndObjectBehindCamera) {
  RenderOptions o;
  o.table_half_extent = 0.1;
  DepthRenderer renderer(make_box(Eigen::Vector3d(0.05, 0.05, 0.05), 1), o);
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() = Eigen::Vector3d(0, 0, 0.025);
  const Camera cam = make_camera(Eigen::Vector3d(0, 0.001, 1.0), Eigen::Vector3d::Zero());
  const DepthImage d = renderer.render(cam, w);
  EXPECT_EQ(d.at(0, 0), 0.0f) << "beyond the table's edge";
  EXPECT_NEAR(d.at(256, 212), 1.0 - 0.05, 1e-4) << "box top";
  // Object behind the camera: only the table.
  Eigen::Isometry3d behind = Eigen::Isometry3d::Identity();
  behind.translation() = Eigen::Vector3d(0, 0, 2.0);
  const DepthImage t = renderer.render(cam, behind);
  EXPECT_NEAR(t.at(256, 212), 1.0, 1e-4);
  TriangleMesh empty;
  EXPECT_THROW(DepthRenderer{empty}, Error);
}

TEST(SensorNoise, DisabledIsIdentityAndEnabledMatchesAxialModel) {
  DepthRenderer renderer(make_sphere(0.01, 16, 8));
  // Looking straight down at the table from 0.8 m, the sphere far away (off-image).
  Camera cam = make_camera(Eigen::Vector3d(0, 0, 0.8), Eigen::Vector3d(0, 0.0001, 0));
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(5, 5, 0.01);
  const RenderOutput clean = renderer.render_full(cam, far);
  DepthImage d = clean.depth;
  SensorNoiseOptions off;
  off.enabled = false;
  Rng rng(3);
  apply_sensor_noise(d, cam.intrinsics, off, rng, &clean.normals);
  EXPECT_EQ(d.depth, clean.depth.depth);

  SensorNoiseOptions on;
  on.random_dropout = 0.0;
  apply_sensor_noise(d, cam.intrinsics, on, rng, &clean.normals);
  double sum = 0, sum2 = 0;
  int n = 0, off_grid = 0;
  for (size_t i = 0; i < d.depth.size(); ++i) {
    if (d.depth[i] <= 0) continue;
    const double e = d.depth[i] - clean.depth.depth[i];
    sum += e, sum2 += e * e, ++n;
    off_grid += std::abs(d.depth[i] * 1000.0 - std::round(d.depth[i] * 1000.0)) > 1e-3;
  }
  ASSERT_GT(n, 100000);
  EXPECT_EQ(off_grid, 0) << "millimetre quantisation";
  // Residuals on the plane are axial noise + quantisation; the plane's depth varies across the
  // image only through its slight tilt, so the expected sigma is sigma_z(~0.8).
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  const double expected = std::sqrt(std::pow(axial_sigma(on, 0.8), 2) + 1e-6 / 12.0);
  EXPECT_NEAR(mean, 0.0, 2e-4);
  EXPECT_NEAR(sd, expected, 0.15 * expected);
  EXPECT_NEAR(axial_sigma(on, 0.4), 0.0015, 1e-12);
  EXPECT_GT(axial_sigma(on, 2.0), axial_sigma(on, 1.0));
}

TEST(SensorNoise, GrazingAnglesAndEdgesLoseReadingsDeterministically) {
  DepthRenderer renderer(make_box(Eigen::Vector3d(0.1, 0.1, 0.1), 2));
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() = Eigen::Vector3d(0, 0, 0.05);
  // Low camera: the table far away is seen at grazing incidence.
  const Camera cam = make_camera(Eigen::Vector3d(0.6, 0.0, 0.15), Eigen::Vector3d(0, 0, 0.05));
  const RenderOutput clean = renderer.render_full(cam, w);
  SensorNoiseOptions o;
  o.random_dropout = 0;
  o.lateral_sigma_px = 0;
  DepthImage a = clean.depth;
  Rng r1(11);
  apply_sensor_noise(a, cam.intrinsics, o, r1, &clean.normals);
  int grazing = 0, grazing_kept = 0, moderate = 0, moderate_kept = 0;
  const int W = cam.intrinsics.width;
  for (int v = 0; v < cam.intrinsics.height; ++v)
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(v) * W + u;
      if (clean.labels[i] != std::uint8_t(PixelLabel::kTable)) continue;
      const Eigen::Vector3d ray = backproject(cam.intrinsics, u, v, 1.0).normalized();
      const double inc = std::acos(std::abs(ray.dot(clean.normals[i].cast<double>()))) * 180 / M_PI;
      if (inc > o.max_incidence_deg + 1) ++grazing, grazing_kept += a.depth[i] > 0;
      if (inc < o.max_incidence_deg - 10 && clean.depth.depth[i] < o.max_range - 0.1 &&
          clean.depth.depth[i] > o.min_range + 0.05) {
        ++moderate;
        moderate_kept += a.depth[i] > 0;
      }
    }
  ASSERT_GT(grazing, 1000);
  ASSERT_GT(moderate, 1000);
  EXPECT_EQ(grazing_kept, 0);
  EXPECT_GT(moderate_kept, 0.95 * moderate);
  // Depth edges: pixels of the box silhouette (a table/object neighbour pair) mostly vanish.
  int edge = 0, edge_kept = 0;
  for (int v = 1; v + 1 < cam.intrinsics.height; ++v)
    for (int u = 1; u + 1 < W; ++u) {
      const size_t i = size_t(v) * W + u;
      if (clean.labels[i] != std::uint8_t(PixelLabel::kObject)) continue;
      if (std::abs(clean.depth.depth[i + 1] - clean.depth.depth[i]) > 0.05 ||
          std::abs(clean.depth.depth[i - 1] - clean.depth.depth[i]) > 0.05) {
        ++edge;
        edge_kept += a.depth[i] > 0;
      }
    }
  ASSERT_GT(edge, 50);
  EXPECT_LT(edge_kept, 0.5 * edge);
  // Deterministic for a seed, whatever the thread count; normals estimated when not given.
  const int threads = omp_get_max_threads();
  DepthImage b = clean.depth, c = clean.depth;
  Rng r2(11), r3(11);
  omp_set_num_threads(1);
  apply_sensor_noise(b, cam.intrinsics, o, r2, &clean.normals);
  omp_set_num_threads(std::max(2, threads));
  apply_sensor_noise(c, cam.intrinsics, o, r3, &clean.normals);
  omp_set_num_threads(threads);
  EXPECT_EQ(a.depth, b.depth);
  EXPECT_EQ(a.depth, c.depth);
  DepthImage e = clean.depth;
  Rng r4(11);
  apply_sensor_noise(e, cam.intrinsics, o, r4);  // normals from depth
  int e_grazing_kept = 0;
  for (int v = 0; v < cam.intrinsics.height; ++v)
    for (int u = 0; u < W; ++u) {
      const size_t i = size_t(v) * W + u;
      if (clean.labels[i] != std::uint8_t(PixelLabel::kTable)) continue;
      const Eigen::Vector3d ray = backproject(cam.intrinsics, u, v, 1.0).normalized();
      const double inc = std::acos(std::abs(ray.dot(clean.normals[i].cast<double>()))) * 180 / M_PI;
      if (inc > o.max_incidence_deg + 3) e_grazing_kept += e.depth[i] > 0;
    }
  EXPECT_LT(e_grazing_kept, 0.05 * grazing) << "estimated normals find grazing pixels too";
  // Invalid options and mismatched sizes.
  SensorNoiseOptions bad;
  bad.edge_dropout = 1.5;
  EXPECT_THROW(apply_sensor_noise(e, cam.intrinsics, bad, r4), Error);
  CameraIntrinsics small = cam.intrinsics;
  small.width = 100;
  EXPECT_THROW(apply_sensor_noise(e, small, o, r4), Error);
}

TEST(Renderer, PacketsAndSingleRaysAgree) {
  const TriangleMesh m = make_superquadric(Eigen::Vector3d(0.05, 0.04, 0.07), 0.6, 0.8, 48, 24);
  RenderOptions single;
  single.ray_packets = false;
  DepthRenderer a(m), b(m, single);
  Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
  w.translation() = Eigen::Vector3d(0.01, 0.02, 0.07);
  const Camera cam = make_camera(Eigen::Vector3d(0.3, -0.4, 0.5), w.translation());
  const RenderOutput ra = a.render_full(cam, w), rb = b.render_full(cam, w);
  int diff = 0;
  for (size_t i = 0; i < ra.depth.depth.size(); ++i) diff += std::abs(ra.depth.depth[i] - rb.depth.depth[i]) > 1e-6f;
  EXPECT_EQ(diff, 0);
  EXPECT_EQ(ra.labels, rb.labels);
}

// A job keeps one renderer per object alive (data/datagen/scene_objects.h). With an Embree device per
// renderer, about a thousand objects exhausted Embree ("cannot create an Embree device"); the
// renderers now share one device. 3,000 renderers built on 2 threads, all alive, each still draws
// its own box.
TEST(Renderer, ThousandsOfRenderersBuiltInParallelShareOneDevice) {
  const int n = 3000;
  std::vector<std::unique_ptr<DepthRenderer>> renderers(n);
#pragma omp parallel for num_threads(2) schedule(dynamic, 16)
  for (int i = 0; i < n; ++i) {
    const double side = 0.04 + 0.00002 * i;  // 4 cm .. 10 cm
    renderers[static_cast<size_t>(i)] = std::make_unique<DepthRenderer>(make_box(Eigen::Vector3d(side, side, side), 1));
  }
  const Camera cam = make_camera(Eigen::Vector3d(0, 0.001, 1.0), Eigen::Vector3d::Zero());
  for (int i : {0, 1234, n - 1}) {
    const double side = 0.04 + 0.00002 * i;
    Eigen::Isometry3d w = Eigen::Isometry3d::Identity();
    w.translation() = Eigen::Vector3d(0, 0, side / 2);
    const DepthImage d = renderers[static_cast<size_t>(i)]->render(cam, w);
    EXPECT_NEAR(d.at(256, 212), 1.0 - side, 1e-4) << "renderer " << i;
  }
}
