// data/perception scene perception: depth filters, the supporting-plane rule, objects and their
// verdicts, the choice of one, on real captures (tests/data/real_depth) and synthetic clutter.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/random.h"
#include "data/perception/depth_filters.h"
#include "data/perception/pcd_input.h"
#include "data/perception/scene_perception.h"
#include "data/perception/supporting_plane.h"
#include "data/render/camera.h"
#include "data/render/clutter_scene.h"
#include "data/render/depth_image.h"
#include "data/render/sensor_noise.h"
#include "tests/expect_error.h"

using namespace voxgrasp;
using test::error_message_of;
using test::expect_error;

namespace {

std::string real(const std::string& name) {
  return std::string(VOXGRASP_SOURCE_DIR) + "/tests/data/real_depth/" + name;
}

// Fraction of object `id`'s pixels inside the box [u0, u1] x [v0, v1].
double fraction_inside(const ScenePerception& s, int id, int u0, int v0, int u1, int v1) {
  int in = 0;
  const auto& px = s.object_pixels[static_cast<size_t>(id)];
  for (int i : px) {
    const int u = i % s.depth.width, v = i / s.depth.width;
    in += u >= u0 && u <= u1 && v >= v0 && v <= v1;
  }
  return px.empty() ? 0.0 : static_cast<double>(in) / px.size();
}

}  // namespace

TEST(DepthFilters, RemoveFlyingPixelsAndSpeckleKeepSurfaces) {
  // Foreground 0.8 m on the left, background 1.6 m on the right, one mixed pixel per row between.
  DepthImage d(40, 30, 1.6f);
  for (int v = 0; v < 30; ++v) {
    for (int u = 0; u < 20; ++u) d.at(u, v) = 0.8f;
    d.at(20, v) = 1.2f;
  }
  // A 3x3 island of readings 0.3 m in front of the background: speckle.
  for (int v = 5; v < 8; ++v)
    for (int u = 30; u < 33; ++u) d.at(u, v) = 1.3f;
  DepthImage out;
  DepthFilterOptions on;
  on.speckle_max_pixels = 30;
  const DepthFilterStats st = filter_depth(d, out, on);
  EXPECT_EQ(st.flying_pixels, 28);  // rows 1..28 (the first and last rows have no column neighbours)
  EXPECT_EQ(out.at(20, 10), 0.0f);
  EXPECT_EQ(out.at(19, 10), 0.8f);  // both surfaces keep their edge pixels
  EXPECT_EQ(out.at(21, 10), 1.6f);
  EXPECT_EQ(st.speckle_pixels, 9 + 2);  // the island, and the two mixed pixels of rows 0 and 29
  EXPECT_EQ(out.at(31, 6), 0.0f);
  EXPECT_EQ(out.at(35, 6), 1.6f);
  DepthFilterOptions off;
  off.flying_pixel_ratio = 0.0;
  off.speckle_max_pixels = 0;
  const DepthFilterStats none = filter_depth(d, out, off);
  EXPECT_EQ(none.flying_pixels + none.speckle_pixels, 0);
  EXPECT_EQ(out.depth, d.depth);
  off.speckle_step_ratio = 0.0;
  expect_error([&] { filter_depth(d, out, off); }, "depth filters: speckle_step_ratio must be > 0");
}

TEST(SupportingPlane, TheLevelObjectsStandOnNotTheLargestPlane) {
  // Camera frame, looking 45 degrees down: world up = (0, -cos45, -sin45) in the camera frame.
  const Eigen::Vector3d up = Eigen::Vector3d(0, -1, -1).normalized();
  const Eigen::Vector3d fwd = Eigen::Vector3d(0, -1, 1).normalized();  // horizontal, away from the camera
  const Eigen::Vector3d side = Eigen::Vector3d::UnitX();
  Rng rng(3);
  std::vector<Eigen::Vector3d> pts;
  // A floor 1.0 m below the camera (300 points), a table top 0.7 m below (150), a wall 2.5 m ahead
  // (600 points: the largest plane).
  for (int i = 0; i < 300; ++i) pts.push_back(-1.0 * up + rng.uniform(0.8, 2.0) * fwd + rng.uniform(-0.8, 0.8) * side);
  for (int i = 0; i < 150; ++i) pts.push_back(-0.7 * up + rng.uniform(0.5, 1.0) * fwd + rng.uniform(-0.3, 0.3) * side);
  for (int i = 0; i < 600; ++i) pts.push_back(2.5 * fwd + rng.uniform(-1.0, 1.5) * up + rng.uniform(-1.5, 1.5) * side);
  SupportingPlaneOptions o;
  const SupportingPlane sp = find_supporting_plane(pts, nullptr, o);
  ASSERT_EQ(sp.candidates.size(), 3u);
  EXPECT_EQ(sp.candidates[0].inliers, 600);  // the wall first: the largest
  EXPECT_FALSE(sp.candidates[0].rejected.empty());
  EXPECT_NEAR(sp.plane.normal.dot(up), 1.0, 1e-6);
  EXPECT_NEAR(sp.plane.offset, 0.7, 1e-6);  // the table, above the floor
  // The same with the camera's pose known.
  const SupportingPlane known = find_supporting_plane(pts, &up, o);
  EXPECT_NEAR(known.plane.offset, 0.7, 1e-6);
  // Without the table the floor; beyond reach, none.
  pts.erase(pts.begin() + 300, pts.begin() + 450);
  EXPECT_NEAR(find_supporting_plane(pts, nullptr, o).plane.offset, 1.0, 1e-6);
  o.max_distance = 0.9;
  expect_error([&] { find_supporting_plane(pts, nullptr, o); }, "out of reach (1 m from the camera > 0.9)");
  // The wall alone: no supporting plane, and the error says why.
  pts.erase(pts.begin(), pts.begin() + 300);
  expect_error([&] { find_supporting_plane(pts, nullptr, SupportingPlaneOptions{}); },
               "perception: no supporting plane (1 plane with at least");
}

TEST(SceneObjects, LaptopBoxFloorCaptureGivesTheBoxByDefault) {
  const Camera cam = load_camera_yaml(real("laptop_box_floor_camera.yaml"));
  const DepthImage depth = read_depth(real("laptop_box_floor_depth.png"));
  const ScenePerception s = perceive_scene(depth, cam);
  // The floor: the camera 0.71 m above it, looking down; the wall behind is a candidate too.
  EXPECT_GE(s.support.candidates.size(), 2u);
  EXPECT_GT(s.plane().normal.dot(Eigen::Vector3d(0, -1, 0)), 0.5);
  EXPECT_NEAR(s.plane().offset, 0.71, 0.03);
  // The box: marked by hand on the colour image, columns 360-500, rows 160-310.
  const int box = choose_object(s, ObjectQuery{});
  EXPECT_TRUE(s.objects[static_cast<size_t>(box)].graspable());
  EXPECT_GE(fraction_inside(s, box, 360, 160, 500, 310), 0.98) << s.table();
  EXPECT_GE(s.objects[static_cast<size_t>(box)].pixels, 8000);
  // The laptop (its lid's centre, column 240, row 220) is too large.
  ObjectQuery at_laptop;
  at_laptop.kind = ObjectQuery::Kind::kPixel;
  at_laptop.u = 240, at_laptop.v = 220;
  const int laptop = choose_object(s, at_laptop);
  EXPECT_NE(laptop, box);
  EXPECT_EQ(s.objects[static_cast<size_t>(laptop)].verdict, ObjectVerdict::kTooLarge) << s.table();
  EXPECT_GE(fraction_inside(s, laptop, 120, 130, 365, 312), 0.98);
  // The cabinet at the top right reaches the edge of the sensor's field.
  ObjectQuery at_cabinet = at_laptop;
  at_cabinet.u = 520, at_cabinet.v = 60;
  EXPECT_EQ(s.objects[static_cast<size_t>(choose_object(s, at_cabinet))].verdict, ObjectVerdict::kTouchesBorder);
  // The box's points, frame and size after outlier removal: a box of about 25 x 17 x 9 cm.
  const PerceptionResult r = object_perception(s, box, SceneOptions{});
  EXPECT_GT(r.object_points.size(), 8000u);
  EXPECT_TRUE(r.frame.resting);
  EXPECT_NEAR(r.size.z(), 0.09, 0.015);
  EXPECT_LT(r.size.maxCoeff(), 0.3);
}

TEST(SceneObjects, OfficeRoomCaptureHasNoGraspableObject) {
  const Camera cam = load_camera_yaml(real("office_room_camera.yaml"));
  const DepthImage depth = read_depth(real("office_room_depth.png"));
  const ScenePerception s = perceive_scene(depth, cam);
  for (const auto& o : s.objects) EXPECT_FALSE(o.graspable()) << s.table();
  const std::string msg = error_message_of([&] { choose_object(s, ObjectQuery{}); });
  EXPECT_EQ(msg.rfind("no graspable object: ", 0), 0u) << msg;
  EXPECT_NE(msg.find("out of reach"), std::string::npos) << msg;
}

TEST(SceneObjects, ClutterPixelPicksThatObjectAndTheDefaultAGraspableOne) {
  // 50 scenes of 3 objects with sensor noise; every object of every scene is picked by a pixel
  // inside its mask (the mask pixel nearest the mask's centroid).
  int pixel_right = 0, pixel_tries = 0, default_right = 0;
  for (int scene_index = 0; scene_index < 50; ++scene_index) {
    Rng rng = Rng::stream(4242, static_cast<std::uint64_t>(scene_index));
    const ClutterScene scene = sample_clutter_scene(rng);
    ClutterRender r = render_clutter(scene);
    Rng noise_rng = Rng::stream(4243, static_cast<std::uint64_t>(scene_index));
    apply_sensor_noise(r.depth, scene.camera.intrinsics, SensorNoiseOptions{}, noise_rng, &r.normals);
    const ScenePerception s = perceive_scene(r.depth, scene.camera);
    const int w = r.depth.width;
    // Majority true label of a perceived object.
    const auto true_label = [&](int id) {
      std::vector<int> votes(scene.meshes.size() + 1, 0);
      for (int p : s.object_pixels[static_cast<size_t>(id)]) ++votes[r.object[static_cast<size_t>(p)]];
      return static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    };
    for (int obj = 1; obj <= static_cast<int>(scene.meshes.size()); ++obj) {
      Eigen::Vector2d c = Eigen::Vector2d::Zero();
      int n = 0;
      for (size_t p = 0; p < r.object.size(); ++p)
        if (r.object[p] == obj) c += Eigen::Vector2d(static_cast<double>(p % w), static_cast<double>(p / w)), ++n;
      if (n < 200) continue;  // hidden behind another one
      c /= n;
      size_t best = 0;
      double best_d = 1e18;
      for (size_t p = 0; p < r.object.size(); ++p) {
        if (r.object[p] != obj) continue;
        const double d = (Eigen::Vector2d(static_cast<double>(p % w), static_cast<double>(p / w)) - c).squaredNorm();
        if (d < best_d) best_d = d, best = p;
      }
      ObjectQuery q;
      q.kind = ObjectQuery::Kind::kPixel;
      q.u = static_cast<int>(best % w), q.v = static_cast<int>(best / w);
      ++pixel_tries;
      int id = -1;
      try {
        id = choose_object(s, q);
      } catch (const Error& e) {
        ADD_FAILURE() << "scene " << scene_index << " object " << obj << ": " << e.what() << "\n" << s.table();
        continue;
      }
      if (true_label(id) == obj) ++pixel_right;
      else ADD_FAILURE() << "scene " << scene_index << ": pixel on object " << obj << " gave object " << id;
    }
    try {
      const int id = choose_object(s, ObjectQuery{});
      if (s.objects[static_cast<size_t>(id)].graspable() && true_label(id) > 0) ++default_right;
      else ADD_FAILURE() << "scene " << scene_index << ": default object " << id << " is not one of the objects";
    } catch (const Error& e) {
      ADD_FAILURE() << "scene " << scene_index << ": " << e.what() << "\n" << s.table();
    }
  }
  EXPECT_GE(pixel_tries, 140);  // most objects are visible enough to be pointed at
  EXPECT_EQ(pixel_right, pixel_tries);
  EXPECT_EQ(default_right, 50);
}

TEST(SceneObjects, ClutterScenesHoldTwoToFiveObjectsApart) {
  for (int n = 2; n <= 5; ++n) {
    ClutterOptions o;
    o.objects = n;
    Rng rng(static_cast<std::uint64_t>(n));
    const ClutterScene scene = sample_clutter_scene(rng, o);
    ASSERT_EQ(scene.meshes.size(), static_cast<size_t>(n));
    const ClutterRender r = render_clutter(scene);
    const std::vector<int> px = r.object_pixels();
    EXPECT_EQ(px.size(), static_cast<size_t>(n));
    for (int p : px) EXPECT_GT(p, 0);
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        EXPECT_GT(
            (scene.world_from_object[i].translation() - scene.world_from_object[j].translation()).head<2>().norm(),
            0.05);
  }
  ClutterOptions bad;
  bad.objects = 6;
  Rng rng(1);
  expect_error([&] { sample_clutter_scene(rng, bad); }, "clutter scene: objects must be in 2..5 (got 6)");
}

TEST(PcdInput, IntrinsicsFittedToOrganizedPoints) {
  // The points of the laptop capture back-projected with its camera: the fit returns that camera.
  const Camera cam = load_camera_yaml(real("laptop_box_floor_camera.yaml"));
  const DepthImage depth = read_depth(real("laptop_box_floor_depth.png"));
  std::vector<int> pixels;
  const std::vector<Eigen::Vector3d> pts = backproject_depth(depth, cam.intrinsics, &pixels);
  double rms = 1.0;
  const CameraIntrinsics k = fit_intrinsics(pts, pixels, 640, 480, &rms);
  EXPECT_NEAR(k.fx, 525.0, 1e-6);
  EXPECT_NEAR(k.fy, 525.0, 1e-6);
  EXPECT_NEAR(k.cx, 320.0, 1e-6);
  EXPECT_NEAR(k.cy, 240.0, 1e-6);
  EXPECT_LT(rms, 1e-6);
  // One row of points does not determine fy.
  std::vector<Eigen::Vector3d> row;
  std::vector<int> row_pixels;
  for (int u = 0; u < 640; ++u)
    row.push_back(backproject(cam.intrinsics, u, 100, 1.0)), row_pixels.push_back(100 * 640 + u);
  expect_error([&] { fit_intrinsics(row, row_pixels, 640, 480); }, "do not span enough columns and rows");
}

TEST(SceneObjects, BadInputGivesOneClearError) {
  const Camera cam = load_camera_yaml(real("laptop_box_floor_camera.yaml"));
  const DepthImage depth = read_depth(real("laptop_box_floor_depth.png"));
  const ScenePerception s = perceive_scene(depth, cam);
  DepthImage zero(640, 480, 0.0f);
  expect_error([&] { perceive_scene(zero, cam); }, "has no readings (all zero)");
  // A flat wall facing the camera: a plane, but none that objects could stand on.
  DepthImage wall(640, 480, 1.2f);
  expect_error([&] { perceive_scene(wall, cam); }, "perception: no supporting plane (1 plane");
  DepthImage small(320, 240, 1.0f);
  expect_error([&] { perceive_scene(small, cam); }, "depth image is 320x240 but the camera is 640x480");
  ObjectQuery q;
  q.kind = ObjectQuery::Kind::kPixel;
  q.u = 640, q.v = 10;
  expect_error([&] { choose_object(s, q); }, "pixel (640, 10) is outside the 640x480 image");
  q.u = 320, q.v = 420;  // the floor in front of the objects
  expect_error([&] { choose_object(s, q); }, "pixel (320, 420) is on the supporting plane, not on an object");
  q.kind = ObjectQuery::Kind::kRoi;
  q.x = 600, q.y = 400, q.w = 100, q.h = 50;
  expect_error([&] { choose_object(s, q); },
               "ROI 600,400,100,50 (x, y, width, height) is not inside the 640x480 image");
  q.x = 100, q.y = 400, q.w = 50, q.h = 50;
  expect_error([&] { choose_object(s, q); }, "ROI 100,400,50,50 holds no object pixel");
  q.x = 380, q.y = 180, q.w = 100, q.h = 100;  // inside the box
  EXPECT_EQ(choose_object(s, q), choose_object(s, ObjectQuery{}));
  q.kind = ObjectQuery::Kind::kId;
  q.id = static_cast<int>(s.objects.size());
  expect_error([&] { choose_object(s, q); }, "object " + std::to_string(q.id) + " does not exist");
  expect_error([&] { read_depth(real("laptop_box_floor_depth.png"), 0.0); },
               "depth scale 0 (values per metre) must be > 0");
  expect_error([&] { read_depth(real("laptop_box_floor_depth.png"), -5.0); }, "must be > 0");
  // TUM's 5000 per metre: a fifth of the millimetre reading.
  const DepthImage tum = read_depth(real("laptop_box_floor_depth.png"), 5000.0);
  EXPECT_NEAR(tum.at(320, 400), depth.at(320, 400) / 5.0, 1e-6);
  SceneOptions bad;
  bad.graspable.max_distance = 0.0;
  expect_error([&] { perceive_scene(depth, cam, bad); }, "scene options: graspable: max_distance must be > 0");
}
