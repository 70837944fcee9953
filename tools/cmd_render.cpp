// `voxgrasp render`: one synthetic depth view of an object resting on a table.
//
//   voxgrasp render MESH [--scale S] [--out DIR] [--seed N] [--no-noise] [--config FILE] [--set k=v]
//   voxgrasp render --primitive KIND [--seed N] ...   (box, cylinder, sphere, ellipsoid, superquadric,
//                                                      mug, cup, bottle, bowl, banana, plank, hammer, box_cylinder)
//   voxgrasp render --objects N [--seed S] [--out DIR] [--no-noise]   (2-5 primitives, clutter)
//
// Writes DIR/depth.png (16-bit, millimetres, 0 = no reading), DIR/camera.yaml (ROS camera_info
// layout + world_from_camera), DIR/scene.yaml (mesh path and the true world_from_object,
// position + quaternion qx, qy, qz, qw) and DIR/depth_preview.png (8-bit colourised). A generated
// primitive is saved as DIR/object.obj and scene.yaml points at it. Config keys (all optional):
// seed, scene.*, noise.*, render.*, primitive.* (see tools/data_config.h).
// --objects N (data/render/clutter_scene.h): N hand-sized primitives resting apart on the table;
// writes depth.png, depth_preview.png, camera.yaml, labels.png (8-bit, 0 = table, i = object i),
// objects.yaml (each object's mesh and world_from_object) and object_<i>.obj.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "core/random.h"
#include "data/geometry/mesh.h"
#include "data/geometry/primitives.h"
#include "data/render/camera.h"
#include "data/render/clutter_scene.h"
#include "data/render/depth_image.h"
#include "data/render/mesh_file.h"
#include "data/render/renderer.h"
#include "data/render/scene.h"
#include "data/render/sensor_noise.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  ConfigArgs config;
  std::string mesh;
  std::string primitive;
  double scale = 1.0;
  std::string out = "runs/render";
  long long seed = -1;  // -1: config `seed` (default 0)
  bool no_noise = false;
  bool random_orientation = false;
  int objects = 0;  // > 0: a clutter scene of this many primitives
};

void run_render_clutter(const RenderArgs& args, long long seed, const SensorNoiseOptions& noise,
                        const RenderOptions& render_options) {
  VG_CHECK(args.mesh.empty() && args.primitive.empty(),
           "render: --objects makes its own primitives; give no mesh "
           "and no --primitive with it");
  ClutterOptions options;
  options.objects = args.objects;
  std::string why;
  VG_CHECK(options.IsValid(&why), "render: --objects " << args.objects << ": " << why);
  std::error_code ec;
  fs::create_directories(args.out, ec);
  VG_CHECK(fs::is_directory(args.out), "render: cannot create output folder '" << args.out << "'");
  const fs::path out(args.out);
  Rng rng = Rng::stream(std::uint64_t(seed), 0);
  const ClutterScene scene = sample_clutter_scene(rng, options);
  ClutterRender rendered = render_clutter(scene, render_options);
  Rng noise_rng = Rng::stream(std::uint64_t(seed), 2);
  apply_sensor_noise(rendered.depth, scene.camera.intrinsics, noise, noise_rng, &rendered.normals);
  std::vector<std::string> paths;
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    paths.push_back(fs::absolute(out / ("object_" + std::to_string(i + 1) + ".obj")).lexically_normal().string());
    save_obj(scene.meshes[i], paths.back());
  }
  write_depth_png(rendered.depth, (out / "depth.png").string());
  write_depth_preview(rendered.depth, (out / "depth_preview.png").string());
  save_camera_yaml(scene.camera, (out / "camera.yaml").string());
  write_object_labels_png(rendered, (out / "labels.png").string());
  save_objects_yaml(scene, paths, (out / "objects.yaml").string());
  const std::vector<int> px = rendered.object_pixels();
  for (size_t i = 0; i < scene.meshes.size(); ++i) {
    const Eigen::Vector3d t = scene.world_from_object[i].translation();
    std::printf("object %zu: %s at (%.3f, %.3f) m, %d pixels\n", i + 1, scene.meshes[i].name.c_str(), t.x(), t.y(),
                i < px.size() ? px[i] : 0);
  }
  std::printf("wrote %s/{depth.png, depth_preview.png, camera.yaml, labels.png, objects.yaml, object_*.obj}\n",
              args.out.c_str());
}

void run_render(const RenderArgs& args) {
  VG_CHECK(
      args.objects > 0 || args.mesh.empty() != args.primitive.empty(),
      "render: give either a mesh path or --primitive KIND (got " << (args.mesh.empty() ? "neither" : "both") << ")");
  Config cfg = load_config(args.config);
  const long long seed = args.seed >= 0 ? args.seed : cfg.get<long long>("seed", 0);
  VG_CHECK(seed >= 0, cfg.source() << ": seed must be >= 0 (got " << seed << ")");
  SceneSamplerOptions scene_options = read_scene_options(cfg, "scene");
  if (args.random_orientation) scene_options.random_orientation = true;
  SensorNoiseOptions noise = read_noise_options(cfg, "noise");
  if (args.no_noise) noise.enabled = false;
  const RenderOptions render_options = read_render_options(cfg, "render");
  const PrimitiveOptions primitive_options = read_primitive_options(cfg, "primitive");
  if (finish_config(args.config, cfg)) return;
  if (args.objects > 0) return run_render_clutter(args, seed, noise, render_options);

  std::error_code ec;
  fs::create_directories(args.out, ec);
  VG_CHECK(fs::is_directory(args.out), "render: cannot create output folder '" << args.out << "'");
  const fs::path out(args.out);

  TriangleMesh mesh;
  std::string mesh_path;
  if (!args.mesh.empty()) {
    mesh = load_mesh(args.mesh, args.scale);
    mesh_path = fs::absolute(args.mesh).lexically_normal().string();
  } else {
    const PrimitiveKind kind = primitive_kind_from_string(args.primitive);
    Rng rng = Rng::stream(std::uint64_t(seed), 0);
    mesh = generate_primitive(kind, rng, primitive_options);
    mesh.name = primitive_kind_name(kind);
    mesh_path = fs::absolute(out / "object.obj").lexically_normal().string();
    save_obj(mesh, mesh_path);
  }
  const MeshReport report = inspect_mesh(mesh);
  std::printf("mesh: %s\n  %s\n", mesh_path.c_str(), report.str().c_str());

  const SceneSampler sampler(mesh, scene_options);
  Rng scene_rng = Rng::stream(std::uint64_t(seed), 1);
  const Scene scene = sampler.sample(scene_rng);
  const DepthRenderer renderer(mesh, render_options);
  RenderOutput rendered = renderer.render_full(scene.camera, scene.world_from_object);
  Rng noise_rng = Rng::stream(std::uint64_t(seed), 2);
  apply_sensor_noise(rendered.depth, scene.camera.intrinsics, noise, noise_rng, &rendered.normals);

  int object_px = 0;
  for (auto l : rendered.labels) object_px += l == std::uint8_t(PixelLabel::kObject);
  VG_CHECK(object_px > 0, "render: the object is not visible in the sampled view (seed " << seed << ")");

  write_depth_png(rendered.depth, (out / "depth.png").string());
  write_depth_preview(rendered.depth, (out / "depth_preview.png").string());
  save_camera_yaml(scene.camera, (out / "camera.yaml").string());
  SceneFile file;
  file.mesh = mesh_path;
  file.world_from_object = scene.world_from_object;
  file.resting_pose = scene.resting_pose;
  file.seed = seed;
  save_scene_yaml(file, (out / "scene.yaml").string());

  const Eigen::Vector3d t = scene.world_from_object.translation();
  const Eigen::Quaterniond q(scene.world_from_object.rotation());
  const Eigen::Vector3d eye = scene.camera.world_from_camera.translation();
  std::printf("scene: object at (%.4f, %.4f, %.4f) m, quaternion_xyzw (%.4f, %.4f, %.4f, %.4f), %s\n", t.x(), t.y(),
              t.z(), q.x(), q.y(), q.z(), q.w(),
              scene.resting_pose >= 0 ? ("resting pose " + std::to_string(scene.resting_pose) + " of " +
                                         std::to_string(sampler.resting_poses().size()))
                                            .c_str()
                                      : "random orientation");
  std::printf("camera: eye (%.3f, %.3f, %.3f) m, %dx%d, noise %s\n", eye.x(), eye.y(), eye.z(),
              scene.camera.intrinsics.width, scene.camera.intrinsics.height, noise.enabled ? "on" : "off");
  std::printf("depth: %d object pixels, %d valid of %zu\n", object_px, rendered.depth.valid_count(),
              rendered.depth.depth.size());
  std::printf("wrote %s/{depth.png, depth_preview.png, camera.yaml, scene.yaml%s}\n", args.out.c_str(),
              args.primitive.empty() ? "" : ", object.obj");
}

}  // namespace

void setup_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  auto* cmd = app.add_subcommand("render", "Render one noisy depth view of a mesh (or a primitive) on a table");
  cmd->add_option("mesh", args->mesh, "Mesh file (any format assimp reads; PLY/OBJ/STL ...), metres");
  cmd->add_option("--primitive", args->primitive, "Generate a primitive instead: " + primitive_kind_names());
  cmd->add_option("--scale", args->scale, "Multiply mesh coordinates (e.g. 0.001 for millimetres)");
  cmd->add_option("--out", args->out, "Output scene folder")->capture_default_str();
  cmd->add_option("--seed", args->seed, "Random seed (scene, primitive and noise); default: config `seed` or 0");
  cmd->add_flag("--no-noise", args->no_noise, "Noise-free depth (sets noise.enabled=false)");
  cmd->add_flag("--random-orientation", args->random_orientation,
                "Random object orientation instead of a stable resting pose");
  cmd->add_option("--objects", args->objects,
                  "A clutter scene of N primitives (2-5) resting apart on the table, with labels.png");
  add_config_options(cmd, &args->config);
  cmd->callback([args] { run_render(*args); });
}

}  // namespace voxgrasp::tools
