// Meshes, primitives, cameras, depth I/O, resting poses and scenes.
#include <gtest/gtest.h>
#include <unistd.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "data/render/mesh_file.h"
#include "data/render/scene.h"

namespace fs = std::filesystem;
using namespace voxgrasp;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("voxgrasp_geom_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(p);
  return p;
}

std::string write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p.string();
}

// Expects an Error whose message contains every fragment.
template <typename F>
void expect_error(F f, std::initializer_list<std::string> fragments) {
  try {
    f();
    ADD_FAILURE() << "expected voxgrasp::Error";
  } catch (const Error& e) {
    for (const auto& s : fragments) EXPECT_NE(std::string(e.what()).find(s), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Primitives, AllKindsWatertightOutwardAndHouseholdSized) {
  for (int i = 0; i < 20; ++i) {
    Rng rng = Rng::stream(7, i);
    const PrimitiveKind kind = PrimitiveKind(i % kNumBasicPrimitiveKinds);
    TriangleMesh m = generate_primitive(kind, rng);
    const MeshReport r = inspect_mesh(m);
    EXPECT_TRUE(r.watertight) << primitive_kind_name(kind) << ": " << r.str();
    EXPECT_EQ(r.boundary_edges, 0);
    EXPECT_EQ(r.removed_degenerate, 0) << primitive_kind_name(kind);
    EXPECT_GT(r.volume, 0) << "outward winding gives a positive volume: " << r.str();
    const Eigen::Vector3d ext = r.bounds.sizes();
    EXPECT_GE(ext.minCoeff(), 0.04 - 1e-9) << r.str();
    EXPECT_LE(ext.maxCoeff(), 0.25 + 1e-9) << r.str();
    EXPECT_LT(r.bounds.center().norm(), 1e-3) << "primitives are centred on their box";
    EXPECT_GT(r.triangles, 500);
    EXPECT_LT(r.triangles, 20000);
  }
}

TEST(Primitives, ExactVolumesAndCentres) {
  TriangleMesh box = make_box(Eigen::Vector3d(0.1, 0.2, 0.05), 3);
  EXPECT_NEAR(mesh_volume(box), 0.1 * 0.2 * 0.05, 1e-12);
  EXPECT_LT(mesh_center_of_mass(box).norm(), 1e-12);
  TriangleMesh sphere = make_sphere(0.05, 128, 64);
  const double v = 4.0 / 3.0 * M_PI * std::pow(0.05, 3);
  EXPECT_NEAR(mesh_volume(sphere), v, 0.005 * v);
  TriangleMesh cyl = make_cylinder(0.03, 0.1, 128, 2);
  EXPECT_NEAR(mesh_volume(cyl), M_PI * 0.03 * 0.03 * 0.1, 0.002 * M_PI * 0.03 * 0.03 * 0.1);
  // Off-centre COM: a box shifted by t has its COM at t.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.3, -0.2, 0.1);
  EXPECT_LT((mesh_center_of_mass(transform_mesh(box, T)) - T.translation()).norm(), 1e-9);
  TriangleMesh sq = make_superquadric(Eigen::Vector3d(0.05, 0.04, 0.03), 0.3, 0.3);
  EXPECT_GT(mesh_volume(sq), 0.8 * 0.1 * 0.08 * 0.06) << "e ~ 0.3 is nearly a box";
  EXPECT_THROW(primitive_kind_from_string("torus"), Error);
  EXPECT_EQ(primitive_kind_from_string("cylinder"), PrimitiveKind::kCylinder);
}

TEST(Mesh, InertiaOfBoxAndSphereMatchesAnalyticValues) {
  // Box a x b x c at unit density: I_xx = V (b² + c²) / 12, diagonal in its own frame.
  const Eigen::Vector3d size(0.1, 0.2, 0.05);
  const TriangleMesh box = make_box(size, 3);
  const double v = size.prod();
  const Eigen::Matrix3d box_exact = Eigen::Vector3d(v * (size.y() * size.y() + size.z() * size.z()) / 12,
                                                    v * (size.x() * size.x() + size.z() * size.z()) / 12,
                                                    v * (size.x() * size.x() + size.y() * size.y()) / 12)
                                        .asDiagonal();
  EXPECT_LT((mesh_inertia(box) - box_exact).norm(), 1e-12 * box_exact.norm()) << mesh_inertia(box);
  // About the centre of mass: moved and turned, the tensor turns with the box and ignores the shift.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.4, -0.3, 0.2);
  const Eigen::Matrix3d turned = T.linear() * box_exact * T.linear().transpose();
  EXPECT_LT((mesh_inertia(transform_mesh(box, T)) - turned).norm(), 1e-9 * box_exact.norm());
  // Inward winding gives the same positive tensor.
  TriangleMesh inward = box;
  for (auto& t : inward.triangles) std::swap(t[1], t[2]);
  EXPECT_LT(mesh_volume(inward), 0);
  EXPECT_LT((mesh_inertia(inward) - box_exact).norm(), 1e-12 * box_exact.norm());
  // Sphere: I = 2/5 m r² on every axis, m = 4/3 π r³ (tessellation loses well under 1 %).
  const double r = 0.05;
  const Eigen::Matrix3d sphere = mesh_inertia(make_sphere(r, 128, 64));
  const double i_exact = 0.4 * (4.0 / 3.0 * M_PI * r * r * r) * r * r;
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(sphere(d, d), i_exact, 0.01 * i_exact) << d;
  EXPECT_LT((sphere - Eigen::Matrix3d(sphere.diagonal().asDiagonal())).norm(), 1e-3 * i_exact);
  // A flat square encloses nothing.
  TriangleMesh flat;
  flat.name = "flat_square";
  flat.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  flat.triangles = {{0, 1, 2}, {0, 2, 3}};
  expect_error([&] { mesh_inertia(flat); }, {"mesh_inertia", "flat_square", "no volume"});
}

TEST(Primitives, SetIsDeterministicAndLoadsBack) {
  const fs::path dir = temp_dir("prims");
  auto a = write_primitive_set((dir / "a").string(), 6, 42);
  auto b = generate_primitives(6, 42);
  ASSERT_EQ(a.size(), 6u);
  for (size_t i = 0; i < a.size(); ++i) {
    TriangleMesh m = load_mesh(a[i]);
    EXPECT_EQ(m.num_triangles(), b[i].num_triangles()) << a[i];
    EXPECT_NEAR(mesh_volume(m), mesh_volume(b[i]), 1e-6 * std::abs(mesh_volume(b[i]))) << a[i];
    EXPECT_TRUE(inspect_mesh(m).watertight) << a[i];
  }
  EXPECT_NE(mesh_volume(generate_primitives(1, 43)[0]), mesh_volume(b[0]));
  fs::remove_all(dir);
}

TEST(Mesh, LoadRemovesDegenerateFacesAndMergesSubmeshesWithTransforms) {
  const fs::path dir = temp_dir("load");
  // Two objects: a tetrahedron and a zero-area face (repeated position) that must be dropped.
  const std::string obj = write_text(dir / "two.obj",
                                     "o a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                                     "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n"
                                     "o b\nv 5 5 5\nv 6 5 5\nv 7 5 5\nf 5 6 7\n");
  TriangleMesh m = load_mesh(obj, 0.5);
  EXPECT_EQ(m.num_triangles(), 4);
  EXPECT_NEAR(mesh_volume(m), 0.125 / 6.0, 1e-12);  // scale 0.5 applied
  EXPECT_TRUE(inspect_mesh(m).watertight);
  // COLLADA with a node transform (translation by 2 along x) on a unit triangle pair.
  const std::string dae = write_text(dir / "node.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="12">0 0 0 1 0 0 1 1 0 0 1 0</float_array>
      <technique_common><accessor source="#pa" count="4" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <polylist count="1"><input semantic="VERTEX" source="#v" offset="0"/><vcount>4</vcount><p>0 1 2 3</p></polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s">
    <node id="n1"><matrix>1 0 0 2 0 1 0 0 0 0 1 0 0 0 0 1</matrix><instance_geometry url="#g"/></node>
    <node id="n2"><matrix>1 0 0 0 0 1 0 0 0 0 1 3 0 0 0 1</matrix><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>)");
  TriangleMesh d = load_mesh(dae);
  EXPECT_EQ(d.num_triangles(), 4) << "quad triangulated, two instances merged";
  const Eigen::AlignedBox3d b = d.bounds();
  EXPECT_NEAR(b.min().x(), 0.0, 1e-9);
  EXPECT_NEAR(b.max().x(), 3.0, 1e-9) << "node translation applied";
  EXPECT_NEAR(b.max().z(), 3.0, 1e-9);
  fs::remove_all(dir);
}

TEST(Mesh, SaveObjRoundTripAndReport) {
  const fs::path dir = temp_dir("obj");
  TriangleMesh cyl = make_cylinder(0.04, 0.1, 32, 3);
  save_obj(cyl, (dir / "c.obj").string());
  TriangleMesh back = load_mesh((dir / "c.obj").string());
  EXPECT_EQ(back.num_triangles(), cyl.num_triangles());
  EXPECT_EQ(back.name, (dir / "c.obj").string());
  const MeshReport r = inspect_mesh(back);
  EXPECT_TRUE(r.watertight);
  EXPECT_NEAR(r.bounds.sizes().z(), 0.1, 1e-7);
  // An open mesh: drop one triangle.
  back.triangles.pop_back();
  const MeshReport open = inspect_mesh(back);
  EXPECT_FALSE(open.watertight);
  EXPECT_EQ(open.boundary_edges, 3);
  fs::remove_all(dir);
}

TEST(Mesh, BadInputGivesOneClearError) {
  const fs::path dir = temp_dir("bad");
  expect_error([&] { load_mesh((dir / "missing.ply").string()); }, {"missing.ply", "does not exist"});
  const std::string garbage = write_text(dir / "garbage.ply", "ply\nformat nonsense\n\x01\x02");
  expect_error([&] { load_mesh(garbage); }, {"garbage.ply"});
  const std::string no_tris = write_text(dir / "points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\n");
  expect_error([&] { load_mesh(no_tris); }, {"points.obj"});
  const std::string degenerate = write_text(dir / "flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  expect_error([&] { load_mesh(degenerate); }, {"flat.obj"});
  fs::remove_all(dir);
}

TEST(Camera, YamlRoundTripAndMissingKeys) {
  const fs::path dir = temp_dir("cam");
  Camera cam;
  cam.intrinsics = {640, 480, 525.0, 524.0, 319.5, 239.5};
  cam.world_from_camera = look_at(Eigen::Vector3d(0.5, 0.2, 0.6), Eigen::Vector3d::Zero());
  cam.has_pose = true;
  save_camera_yaml(cam, (dir / "camera.yaml").string());
  Camera back = load_camera_yaml((dir / "camera.yaml").string());
  EXPECT_EQ(back.intrinsics.width, 640);
  EXPECT_EQ(back.intrinsics.height, 480);
  EXPECT_DOUBLE_EQ(back.intrinsics.fx, 525.0);
  EXPECT_DOUBLE_EQ(back.intrinsics.fy, 524.0);
  EXPECT_DOUBLE_EQ(back.intrinsics.cx, 319.5);
  EXPECT_TRUE(back.has_pose);
  EXPECT_TRUE(back.world_from_camera.isApprox(cam.world_from_camera, 1e-9));
  // ROS file without a pose.
  const std::string ros =
      write_text(dir / "ros.yaml",
                 "image_width: 512\nimage_height: 424\ncamera_name: kinect2\n"
                 "camera_matrix: {rows: 3, cols: 3, data: [365.1, 0, 255.2, 0, 365.3, 207.4, 0, 0, 1]}\n"
                 "distortion_model: plumb_bob\n"
                 "distortion_coefficients: {rows: 1, cols: 5, data: [0.09, -0.27, 0, 0, 0.09]}\n");
  Camera r = load_camera_yaml(ros);
  EXPECT_FALSE(r.has_pose);
  EXPECT_DOUBLE_EQ(r.intrinsics.cy, 207.4);
  const std::string no_h = write_text(
      dir / "noh.yaml", "image_width: 512\ncamera_matrix: {rows: 3, cols: 3, data: [1, 0, 1, 0, 1, 1, 0, 0, 1]}\n");
  expect_error([&] { load_camera_yaml(no_h); }, {"noh.yaml", "image_height"});
  const std::string no_k = write_text(dir / "nok.yaml", "image_width: 512\nimage_height: 424\n");
  expect_error([&] { load_camera_yaml(no_k); }, {"camera_matrix"});
  const std::string bad_pose =
      write_text(dir / "pose.yaml",
                 "image_width: 4\nimage_height: 4\ncamera_matrix: {data: [1, 0, 1, 0, 1, 1, 0, 0, 1]}\n"
                 "world_from_camera: {position: [0, 0, 1]}\n");
  expect_error([&] { load_camera_yaml(bad_pose); }, {"quaternion_xyzw"});
  expect_error([&] { load_camera_yaml((dir / "none.yaml").string()); }, {"none.yaml"});
  // Projection and back-projection are inverse.
  const Eigen::Vector3d p = backproject(cam.intrinsics, 100.25, 37.5, 0.8);
  EXPECT_NEAR(p.z(), 0.8, 1e-12);
  EXPECT_TRUE(project(cam.intrinsics, p).isApprox(Eigen::Vector2d(100.25, 37.5), 1e-12));
  // look_at: z towards the target, y pointing down in the world.
  const Eigen::Matrix3d R = cam.world_from_camera.rotation();
  EXPECT_TRUE(R.col(2).isApprox(-Eigen::Vector3d(0.5, 0.2, 0.6).normalized(), 1e-12));
  EXPECT_LT(R.col(1).z(), 0);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  fs::remove_all(dir);
}

TEST(DepthImage, PngRoundTripTiffAndNaNRejected) {
  const fs::path dir = temp_dir("depth");
  DepthImage img(7, 5, 0.0f);
  for (int v = 0; v < 5; ++v)
    for (int u = 0; u < 7; ++u) img.at(u, v) = (u + v) % 3 == 0 ? 0.0f : 0.5f + 0.0123f * u + 0.1f * v;
  write_depth_png(img, (dir / "d.png").string());
  DepthImage back = read_depth((dir / "d.png").string());
  ASSERT_EQ(back.width, 7);
  ASSERT_EQ(back.height, 5);
  for (size_t i = 0; i < img.depth.size(); ++i) EXPECT_NEAR(back.depth[i], img.depth[i], 0.0005 + 1e-6);
  EXPECT_EQ(back.valid_count(), img.valid_count());
  write_depth_tiff(img, (dir / "d.tiff").string());
  DepthImage t = read_depth((dir / "d.tiff").string());
  EXPECT_EQ(t.depth, img.depth);
  write_depth_preview(img, (dir / "p.png").string());
  EXPECT_TRUE(fs::exists(dir / "p.png"));
  EXPECT_THROW(read_depth((dir / "p.png").string()), Error) << "3-channel preview is no depth image";
  // NaN is rejected by validation and by reading.
  DepthImage bad = img;
  bad.at(3, 2) = std::nanf("");
  expect_error([&] { validate_depth(bad); }, {"u 3", "v 2"});
  expect_error([&] { write_depth_png(bad, (dir / "x.png").string()); }, {"nan"});
  // A float TIFF holding NaN, written directly with OpenCV (write_depth_tiff refuses NaN).
  {
    cv::Mat m(4, 6, CV_32FC1, cv::Scalar(0.7f));
    m.at<float>(2, 5) = std::nanf("");
    ASSERT_TRUE(cv::imwrite((dir / "nan.tiff").string(), m));
    expect_error([&] { read_depth((dir / "nan.tiff").string()); }, {"nan.tiff", "u 5", "v 2"});
  }
  expect_error([&] { read_depth((dir / "nothing.png").string()); }, {"nothing.png"});
  const std::string junk = write_text(dir / "junk.png", "not an image");
  expect_error([&] { read_depth(junk); }, {"junk.png"});
  DepthImage wrong(4, 4);
  wrong.depth.pop_back();
  expect_error([&] { validate_depth(wrong); }, {"15", "16"});
  // A view reads the same pixels without a copy; an image whose buffer disagrees with its size
  // is refused as a view too.
  const DepthView view(img);
  EXPECT_EQ(view.data, img.depth.data());
  EXPECT_EQ(view.at(3, 2), img.at(3, 2));
  EXPECT_EQ(view.valid_count(), img.valid_count());
  expect_error([&] { validate_depth(DepthView(bad.depth.data(), bad.width, bad.height)); }, {"u 3", "v 2"});
  expect_error([&] { (void)DepthView(wrong); }, {"15", "16"});
  fs::remove_all(dir);
}

TEST(RestingPoses, BoxHasSixFacesWithAreaOrderedProbabilities) {
  TriangleMesh box = make_box(Eigen::Vector3d(0.2, 0.1, 0.05), 2);
  auto poses = compute_resting_poses(box);
  ASSERT_EQ(poses.size(), 6u);
  double total = 0;
  for (const auto& p : poses) {
    total += p.probability;
    // The face lies on z = 0 and the box is above the table.
    double zmin = INFINITY;
    for (const auto& v : box.vertices) zmin = std::min(zmin, (p.table_from_object * v).z());
    EXPECT_NEAR(zmin, 0.0, 1e-12);
    EXPECT_GT(p.margin, 0.02);
  }
  EXPECT_NEAR(total, 1.0, 1e-9);
  // The two largest faces (0.2 x 0.1) come first and are the most probable.
  EXPECT_NEAR(std::abs(poses[0].face_normal_object.z()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(poses[1].face_normal_object.z()), 1.0, 1e-9);
  EXPECT_GT(poses[1].probability, poses[2].probability);
  EXPECT_NEAR((poses[0].table_from_object * Eigen::Vector3d::Zero()).z(), 0.025, 1e-12);
}

TEST(RestingPoses, SphereLikeAndTallCylinder) {
  // A cylinder: two stable caps; the side is a hull "face" only after merging, so it may appear
  // as many thin facets each stable for a fine tessellation. Caps must be there.
  TriangleMesh cyl = make_cylinder(0.03, 0.15, 24, 2);
  auto poses = compute_resting_poses(cyl);
  int caps = 0;
  for (const auto& p : poses) caps += std::abs(p.face_normal_object.z()) > 0.999;
  EXPECT_EQ(caps, 2);
  // A shape whose centre of mass overhangs: a wedge (triangular prism with a steep side) cannot
  // rest on its steep face.
  TriangleMesh wedge;
  wedge.vertices = {{0, 0, 0}, {0.2, 0, 0}, {0, 0.02, 0}, {0, 0, 0.05}, {0.2, 0, 0.05}, {0, 0.02, 0.05}};
  wedge.triangles = {{0, 2, 1}, {3, 4, 5}, {0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}, {2, 0, 3}, {2, 3, 5}};
  ASSERT_GT(mesh_volume(wedge), 0);
  for (const auto& p : compute_resting_poses(wedge)) EXPECT_GT(p.margin, 0.0);
}

TEST(SceneSampler, ObjectsRestOnTableAndCameraSeesThem) {
  TriangleMesh m = make_cylinder(0.035, 0.12, 32, 2);
  SceneSamplerOptions o;
  SceneSampler sampler(m, o);
  Rng rng(5);
  for (int i = 0; i < 50; ++i) {
    Scene s = sampler.sample(rng);
    double zmin = INFINITY;
    for (const auto& v : m.vertices) zmin = std::min(zmin, (s.world_from_object * v).z());
    EXPECT_NEAR(zmin, 0.0, 1e-9);
    EXPECT_GE(s.resting_pose, 0);
    const Eigen::Vector3d com = s.world_from_object * mesh_center_of_mass(m);
    const Eigen::Vector3d c = s.camera.world_from_camera.inverse() * com;
    EXPECT_GT(c.z(), o.camera_distance_min - 0.05);
    const Eigen::Vector2d px = project(s.camera.intrinsics, c);
    EXPECT_NEAR(px.x(), o.intrinsics.cx, 60);
    EXPECT_NEAR(px.y(), o.intrinsics.cy, 60);
    EXPECT_GT(s.camera.world_from_camera.translation().z(), 0.2);
    EXPECT_LE(std::abs(com.x()), o.table_x_max + 1e-9);
  }
  o.random_orientation = true;
  SceneSampler random(m, o);
  int tilted = 0;
  for (int i = 0; i < 20; ++i) {
    Scene s = random.sample(rng);
    EXPECT_EQ(s.resting_pose, -1);
    double zmin = INFINITY;
    for (const auto& v : m.vertices) zmin = std::min(zmin, (s.world_from_object * v).z());
    EXPECT_NEAR(zmin, 0.0, 1e-9);
    const double up = std::abs((s.world_from_object.rotation() * Eigen::Vector3d::UnitZ()).z());
    tilted += up < 0.95 && up > 0.05;
  }
  EXPECT_GT(tilted, 10);
  o.elevation_min_deg = -5;
  EXPECT_THROW(SceneSampler(m, o), Error);
}

TEST(SceneFile, YamlRoundTrip) {
  const fs::path dir = temp_dir("scene");
  SceneFile s;
  s.mesh = "/some/mesh.ply";
  s.world_from_object = Eigen::Isometry3d::Identity();
  s.world_from_object.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  s.world_from_object.translation() = Eigen::Vector3d(0.01, -0.02, 0.03);
  s.resting_pose = 2;
  s.seed = 99;
  save_scene_yaml(s, (dir / "scene.yaml").string());
  SceneFile b = load_scene_yaml((dir / "scene.yaml").string());
  EXPECT_EQ(b.mesh, s.mesh);
  EXPECT_TRUE(b.world_from_object.isApprox(s.world_from_object, 1e-10));
  EXPECT_EQ(b.resting_pose, 2);
  EXPECT_EQ(b.seed, 99);
  const std::string bad = write_text(dir / "bad.yaml", "mesh: x\nworld_from_object: {position: [0, 0, 0]}\n");
  expect_error([&] { load_scene_yaml(bad); }, {"world_from_object.quaternion_xyzw"});
  // A relative mesh path is relative to the scene YAML's folder, not the current one.
  s.mesh = "meshes/object.obj";
  save_scene_yaml(s, (dir / "relative.yaml").string());
  EXPECT_EQ(load_scene_yaml((dir / "relative.yaml").string()).mesh, (dir / "meshes/object.obj").string());
  fs::remove_all(dir);
}
