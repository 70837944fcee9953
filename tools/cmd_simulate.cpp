// `voxgrasp simulate`: the judges' verdicts on one grasp, with a picture.
//
//   voxgrasp simulate --grasp G.json --scene DIR [--frame auto|world|perceived|mesh] [--out PNG]
//   voxgrasp simulate --grasp G.json --mesh FILE [--scale S] [--pose "x y z qx qy qz qw"] ...
//     [--judge quasi_static|mujoco|both] [--hand configs/hands/allegro.yaml]
//     [--sim-config configs/sim/simulator.yaml] [--physics-config configs/sim/physics.yaml]
//     [--write-mjcf FILE] [--set k=v]
//
// The scene folder is what `voxgrasp render` writes (scene.yaml: mesh path and the true
// world_from_object; camera.yaml; depth.png). The grasp's 14-D config is in an object frame; which
// one (--frame): `world` uses the palm pose in the world stored in the JSON; `perceived` runs the
// perception on DIR/depth.png + camera.yaml (needs the camera pose) and uses its object frame, as
// the planner did; `mesh` uses the object frame of the whole true mesh (same definition, all
// vertices); `auto` = world if the JSON has it, else perceived with a scene folder, else mesh.
// Prints each judge's verdict (the quasi-static simulator's with its contacts; the MuJoCo physics
// judge's with the links touching and the drift), writes the picture of the quasi-static closing
// (default DIR/simulate.png or simulate.png). Exit code 0 whatever the verdict.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "data/geometry/mesh.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"
#include "data/perception/object_frame.h"
#include "data/perception/perception.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "data/render/mesh_file.h"
#include "data/render/scene.h"
#include "data/sim/grasp_picture.h"
#include "data/sim/grasp_simulator.h"
#include "data/sim/judge_choice.h"
#include "data/sim/physics_judge.h"
#include "data/sim/physics_object.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/sim_config.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct SimulateArgs {
  ConfigArgs config;
  std::string grasp;
  std::string scene;
  std::string mesh;
  double scale = 1.0;
  std::string pose;  // "x y z qx qy qz qw"
  std::string hand;  // default: the shipped configs/hands/allegro.yaml
  std::string frame = "auto";
  std::string out;
  std::string judge = "both";
  std::string physics_config;  // default: the shipped configs/sim/physics.yaml
  std::string write_mjcf;
};

Eigen::Isometry3d parse_pose(const std::string& text) {
  std::istringstream in(text);
  double v[7];
  for (int k = 0; k < 7; ++k)
    VG_CHECK(static_cast<bool>(in >> v[k]),
             "simulate: --pose needs 7 numbers \"x y z qx qy qz qw\" (got '" << text << "')");
  Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  VG_CHECK(std::abs(q.norm() - 1.0) < 1e-3, "simulate: --pose quaternion has norm " << q.norm() << ", expected 1");
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = q.normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return t;
}

// Object frame of the whole mesh at its true pose (object_frame.h definition over all vertices).
Eigen::Isometry3d mesh_object_frame(const TriangleMesh& mesh, const Eigen::Isometry3d& world_from_mesh) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(mesh.vertices.size());
  for (const auto& v : mesh.vertices) pts.push_back(world_from_mesh * v);
  TablePlane table;  // world z = 0
  return compute_object_frame(pts, table).camera_from_object;
}

void run_simulate(const SimulateArgs& args) {
  VG_CHECK(!args.grasp.empty(), "simulate: --grasp G.json is required");
  VG_CHECK(args.scene.empty() != args.mesh.empty(), "simulate: give either --scene DIR or --mesh FILE (got "
                                                        << (args.scene.empty() ? "neither" : "both") << ")");
  VG_CHECK(args.frame == "auto" || args.frame == "world" || args.frame == "perceived" || args.frame == "mesh",
           "simulate: --frame must be auto, world, perceived or mesh (got '" << args.frame << "')");
  const JudgeChoice judge = judge_choice_from_string(args.judge, "simulate: --judge");
  Config cfg = load_config(args.config);
  const SimulatorOptions sim_options = read_simulator_options(cfg, "");
  const PerceptionOptions perception_options = read_perception_options(cfg, "perception");
  if (finish_config(args.config, cfg)) return;
  PhysicsOptions physics_options;
  DecompositionOptions decomposition;
  if (uses_mujoco(judge)) {
    Config physics_cfg = Config::load(given_or_shipped(args.physics_config, "configs/sim/physics.yaml"));
    physics_options = read_physics_options(physics_cfg, "");
    decomposition = read_decomposition_options(physics_cfg);
    physics_cfg.check_all_used();
  }

  auto hand = HandModel::load(given_or_shipped(args.hand, "configs/hands/allegro.yaml"));
  const GraspRecord record = read_grasp_json(args.grasp, *hand);
  const GraspConfig grasp = record_to_grasp(*hand, record);

  TriangleMesh mesh;
  Eigen::Isometry3d world_from_mesh = Eigen::Isometry3d::Identity();
  if (!args.scene.empty()) {
    const fs::path dir(args.scene);
    SceneFile scene = load_scene_yaml((dir / "scene.yaml").string());
    mesh = load_mesh(scene.mesh);
    world_from_mesh = scene.world_from_object;
  } else {
    mesh = load_mesh(args.mesh, args.scale);
    if (!args.pose.empty()) {
      world_from_mesh = parse_pose(args.pose);
    } else {  // resting on the table as given: lowest vertex at z = 0
      double zmin = mesh.bounds().min().z();
      world_from_mesh.translation() = Eigen::Vector3d(0, 0, -zmin);
    }
  }

  std::string frame = args.frame;
  if (frame == "auto") frame = record.world_from_palm ? "world" : !args.scene.empty() ? "perceived" : "mesh";
  Eigen::Isometry3d world_from_palm;
  if (frame == "world") {
    VG_CHECK(record.world_from_palm.has_value(),
             "simulate: --frame world but " << args.grasp << " has no palm_pose.world");
    world_from_palm = *record.world_from_palm;
  } else if (frame == "perceived") {
    VG_CHECK(!args.scene.empty(), "simulate: --frame perceived needs --scene DIR (depth.png, camera.yaml)");
    const fs::path dir(args.scene);
    Camera camera = load_camera_yaml((dir / "camera.yaml").string());
    VG_CHECK(camera.has_pose,
             "simulate: " << (dir / "camera.yaml").string() << " has no world_from_camera; use --frame mesh or world");
    DepthImage depth = read_depth((dir / "depth.png").string());
    PerceptionResult perceived = perceive(depth, camera, perception_options);
    world_from_palm = camera.world_from_camera * perceived.camera_from_object * grasp.object_from_palm;
  } else {
    world_from_palm = mesh_object_frame(mesh, world_from_mesh) * grasp.object_from_palm;
  }

  std::printf("grasp: %s (%s grasp, object frame: %s)\n", args.grasp.c_str(), grasp_type_name(grasp.type),
              frame.c_str());
  std::printf("object: %s, %d triangles\n", mesh.name.c_str(), mesh.num_triangles());
  if (uses_mujoco(judge)) {
    PhysicsJudge physics(hand, physics_options);
    const PhysicsObject body = make_physics_object(mesh, decomposition);
    if (!body.warning.empty()) std::printf("warning: %s\n", body.warning.c_str());
    if (!args.write_mjcf.empty()) {
      std::ofstream f(args.write_mjcf);
      f << physics.mjcf(body);
      VG_CHECK(f.good(), "simulate: cannot write " << args.write_mjcf);
      std::printf("wrote %s\n", args.write_mjcf.c_str());
    }
    const PhysicsResult p = physics.judge(*physics.prepare(body), world_from_mesh, world_from_palm, grasp.joints);
    std::printf("mujoco: %s (%zu convex parts, %s)\n", physics_outcome_name(p.outcome), body.parts.size(),
                body.decomposition.c_str());
    std::printf("  %s\n", p.str().c_str());
    if (!p.contact_links.empty()) {
      std::string links;
      for (const auto& l : p.contact_links) links += (links.empty() ? "" : ", ") + l;
      std::printf("  touching after closing: %s\n", links.c_str());
    }
  }
  if (!uses_quasi_static(judge)) return;

  GraspSimulator simulator(hand, sim_options);
  const SimObject object = make_sim_object(mesh);
  const SimulationResult r = simulator.simulate(object, world_from_mesh, world_from_palm, grasp.joints);
  std::printf("quasi_static: %s (mass %.3f kg)\n", grasp_outcome_name(r.outcome), r.mass);
  std::printf("  %s\n", r.str().c_str());
  for (const auto& c : r.contacts) {
    Eigen::Vector3d p = world_from_mesh * c.position, n = world_from_mesh.linear() * c.normal;
    std::printf("  contact %-14s at (%.4f, %.4f, %.4f) m, normal (%.3f, %.3f, %.3f) (world)\n",
                hand->links()[c.link].name.c_str(), p.x(), p.y(), p.z(), n.x(), n.y(), n.z());
  }
  std::string out = args.out;
  if (out.empty()) out = args.scene.empty() ? "simulate.png" : (fs::path(args.scene) / "simulate.png").string();
  GraspPictureOptions picture;
  picture.title = std::string(grasp_outcome_name(r.outcome)) + " - " + fs::path(args.grasp).filename().string();
  write_grasp_png(out, *hand, mesh, world_from_mesh, world_from_palm, r.preshape_joints, r.final_joints, r.contacts,
                  picture);
  std::printf("wrote %s\n", out.c_str());
}

}  // namespace

void setup_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate",
                                 "Judge one grasp on the true mesh (quasi-static lift test, MuJoCo), with a picture");
  cmd->add_option("--grasp", args->grasp, "Grasp JSON (the format `plan` writes)")->required();
  cmd->add_option("--scene", args->scene, "Scene folder written by `voxgrasp render`");
  cmd->add_option("--mesh", args->mesh, "Mesh file instead of a scene folder");
  cmd->add_option("--scale", args->scale, "With --mesh: multiply coordinates (e.g. 0.001 for millimetres)");
  cmd->add_option("--pose", args->pose,
                  "With --mesh: world_from_mesh as \"x y z qx qy qz qw\" (default: resting as given)");
  cmd->add_option("--hand", args->hand,
                  "Hand YAML (its `urdf` key names the URDF; default: the shipped configs/hands/allegro.yaml)");
  cmd->add_option("--frame", args->frame, "Object frame of the grasp: auto, world, perceived, mesh")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "Picture to write (PNG)");
  cmd->add_option("--judge", args->judge, "quasi_static, mujoco or both")->capture_default_str();
  cmd->add_option("--physics-config", args->physics_config,
                  "Physics judge YAML (default: the shipped configs/sim/physics.yaml)");
  cmd->add_option("--write-mjcf", args->write_mjcf, "Also write the MuJoCo model the physics judge builds (MJCF)");
  args->config.shipped_default = "configs/sim/simulator.yaml";
  cmd->add_option("--sim-config,--config,-c", args->config.path,
                  "Simulator YAML (default: the shipped configs/sim/simulator.yaml; plus perception.* for "
                  "--frame perceived)");
  cmd->add_option("--set", args->config.overrides, "Override a config key, KEY=VALUE (repeatable)");
  cmd->add_flag("--print-config", args->config.print_config, "Print the effective config and exit");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace voxgrasp::tools
