// `voxgrasp plan`: a grasp from one depth image by MAP inference in the trained networks.
//
//   voxgrasp plan {--depth D.png --camera C.yaml | --cloud S.pcd [--camera C.yaml]} --models DIR
//                 --prior {mdn,gmm,uniform}
//                 --type {side,overhead} [--out DIR] [--hand H.yaml] [--starts N] [--seed S]
//                 [--depth-scale S] [--list-objects | --object ID | --pixel U,V | --roi X,Y,W,H |
//                  --all-objects] [--config FILE] [--set k=v] [--print-config]
//
// Perception of the scene (data/perception/scene_perception.h): depth filters, the supporting plane,
// the objects on it with a verdict each (graspable or why not). --list-objects prints them and
// writes DIR/objects.png (ids over the image) without planning (no models needed). The object:
// An organized PCD (--cloud) gives the depth, and the intrinsics fitted to its points when no
// --camera is given (data/perception/pcd_input.h). --object, --pixel, --roi, or by default the graspable object nearest
// the image centre; no graspable object is one error. Writes DIR/plan.json (DESIGN.md "Plans (JSON)") and DIR/plan.png
// (the planned hand over the depth image); --all-objects writes DIR/plan_<id>.{json,png} for every graspable object.
// Config keys (all optional): plan.* (tools/plan_config.h) and plan.seed, perception.* (as datagen:
// tools/data_config.h), objects.* (scene perception: tools/plan_config.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/geometry/voxelize.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "data/perception/pcd_input.h"
#include "data/perception/scene_perception.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
#include "plan/objects_picture.h"
#include "plan/plan_from_depth.h"
#include "plan/plan_picture.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/plan_config.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct PlanArgs {
  ConfigArgs config;
  std::string depth, cloud, camera, models, prior = "mdn", type = "side", out = "runs/plan";
  std::string hand;  // default: the shipped configs/hands/allegro.yaml
  int starts = -1;
  long long seed = -1;
  double depth_scale = 1000.0;
  bool list_objects = false, all_objects = false;
  int object = -1;
  std::string pixel, roi;
};

// "A,B[,C,D]" → `count` integers; throws naming the flag.
std::vector<int> parse_ints(const std::string& text, size_t count, const char* flag, const char* form) {
  std::vector<int> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      size_t used = 0;
      out.push_back(std::stoi(item, &used));
      VG_CHECK(used == item.size(), "");
    } catch (...) {
      VG_FAIL("plan: " << flag << " expects " << form << " (integers, pixels), got '" << text << "'");
    }
  }
  VG_CHECK(out.size() == count, "plan: " << flag << " expects " << form << " (integers, pixels), got '" << text << "'");
  return out;
}

void write_one_plan(const DepthPlan& plan, const HandModel& hand, const Camera& camera, const DepthImage& depth,
                    const PlanArgs& args, GraspType type, const std::string& stem) {
  const PlanSummary& s = plan.summary;
  GraspRecord rec = make_grasp_record(hand, grasp_from_vector(hand, s.theta, type));
  rec.camera_from_palm = plan.camera_from_palm;
  if (camera.has_pose) rec.world_from_palm = plan.world_from_palm;
  rec.success_probability = s.success_probability;
  rec.prior_log_density = s.prior_log_density;
  rec.iterations = s.iterations;
  rec.time_s = plan.total_seconds;
  const std::string json = (fs::path(args.out) / (stem + ".json")).string();
  const std::string png = (fs::path(args.out) / (stem + ".png")).string();
  write_grasp_json(json, hand, rec);
  char title[160];
  std::snprintf(title, sizeof title, "%s %s prior: p %.3f -> %.3f%s", args.type.c_str(), args.prior.c_str(),
                s.initial_probability, s.success_probability, s ? "" : " (collides)");
  write_plan_png(png, depth, camera.intrinsics, hand, plan.camera_from_palm, plan.joints, plan.perception.object_points,
                 title);
  std::printf("%s\n", plan.perception.str().c_str());
  std::printf("%s\n", s.str().c_str());
  std::printf("time: perception %.1f ms, encoder %.1f ms, planning %.1f ms, total %.1f ms\n",
              plan.perception_seconds * 1e3, plan.encoder_seconds * 1e3, s.seconds * 1e3, plan.total_seconds * 1e3);
  if (!s) std::printf("warning: every start's preshape collides with the perceived object or table\n");
  std::printf("wrote %s, %s\n", json.c_str(), png.c_str());
}

void run_plan(const PlanArgs& args) {
  Config cfg = load_config(args.config);
  PlanFromDepthOptions opt;
  opt.planner = read_planner_options(cfg);
  PlannerOptions& po = opt.planner;
  if (args.starts > 0) po.starts = args.starts;
  // The same perception settings (section `perception`) and defaults as datagen.
  opt.perception = read_perception_options(cfg);
  const SceneOptions scene_options = read_scene_perception_options(cfg, opt.perception);
  const long long seed = args.seed >= 0 ? args.seed : cfg.get<long long>("plan.seed", 0);
  po.seed = static_cast<std::uint64_t>(seed);
  if (finish_config(args.config, cfg)) return;

  po.type = grasp_type_from_string(args.type, "plan: --type is");
  const PriorKind prior = prior_kind_from_string(args.prior);
  VG_CHECK(args.depth.empty() || args.cloud.empty(), "plan: give --depth or --cloud, not both");
  VG_CHECK(!args.cloud.empty() || (!args.depth.empty() && !args.camera.empty()),
           "plan: --depth and --camera are required (or --cloud)");
  VG_CHECK(args.list_objects || !args.models.empty(), "plan: --models is required (except with --list-objects)");
  const int picks = (args.object >= 0) + !args.pixel.empty() + !args.roi.empty() + args.all_objects;
  VG_CHECK(picks <= 1, "plan: give at most one of --object, --pixel, --roi and --all-objects");
  ObjectQuery query;
  if (args.object >= 0) query.kind = ObjectQuery::Kind::kId, query.id = args.object;
  if (!args.pixel.empty()) {
    const std::vector<int> p = parse_ints(args.pixel, 2, "--pixel", "U,V");
    query.kind = ObjectQuery::Kind::kPixel, query.u = p[0], query.v = p[1];
  }
  if (!args.roi.empty()) {
    const std::vector<int> r = parse_ints(args.roi, 4, "--roi", "X,Y,W,H");
    query.kind = ObjectQuery::Kind::kRoi, query.x = r[0], query.y = r[1], query.w = r[2], query.h = r[3];
  }

  Camera camera;
  DepthImage depth;
  if (!args.cloud.empty()) {
    OrganizedCloud cloud = read_organized_pcd(args.cloud);
    if (args.camera.empty()) {
      camera.intrinsics = cloud.intrinsics;
      std::printf("camera: intrinsics fitted to %d points of %s: fx %.2f, fy %.2f, cx %.2f, cy %.2f (rms %.3g px)\n",
                  cloud.points, args.cloud.c_str(), cloud.intrinsics.fx, cloud.intrinsics.fy, cloud.intrinsics.cx,
                  cloud.intrinsics.cy, cloud.rms_px);
    } else {
      camera = load_camera_yaml(args.camera);
    }
    depth = std::move(cloud.depth);
  } else {
    camera = load_camera_yaml(args.camera);
    depth = read_depth(args.depth, args.depth_scale);
  }
  const std::string& image = args.cloud.empty() ? args.depth : args.cloud;
  VG_CHECK(depth.width == camera.intrinsics.width && depth.height == camera.intrinsics.height,
           "plan: depth image " << image << " is " << depth.width << "x" << depth.height << " but camera "
                                << args.camera << " is " << camera.intrinsics.width << "x" << camera.intrinsics.height);
  const ScenePerception scene = perceive_scene(depth, camera, scene_options);
  std::error_code ec;
  fs::create_directories(args.out, ec);
  VG_CHECK(fs::is_directory(args.out), "plan: cannot create output folder '" << args.out << "'");
  const std::string objects_png = (fs::path(args.out) / "objects.png").string();

  if (args.list_objects) {
    std::printf("%s\n", scene.str().c_str());
    for (size_t i = 0; i < scene.support.candidates.size(); ++i) {
      const PlaneCandidate& c = scene.support.candidates[i];
      std::printf("plane %zu: %d inliers, n (%.3f, %.3f, %.3f), %.3f m from the camera, up-ness %.3f: %s\n", i,
                  c.inliers, c.plane.normal.x(), c.plane.normal.y(), c.plane.normal.z(), c.plane.offset, c.upness,
                  static_cast<int>(i) == scene.support.chosen
                      ? "supporting plane"
                      : (c.rejected.empty() ? "a lower level" : c.rejected.c_str()));
    }
    std::printf("%s", scene.table().c_str());
    int chosen = -1;
    try {
      chosen = choose_object(scene, ObjectQuery{});
      std::printf("default object: %d (the graspable object nearest the image centre)\n", chosen);
    } catch (const Error& e) {
      std::printf("default object: none (%s)\n", e.what());
    }
    write_objects_png(objects_png, scene, chosen);
    std::printf("wrote %s\n", objects_png.c_str());
    return;
  }

  std::vector<int> targets;
  if (args.all_objects) {
    for (const auto& o : scene.objects)
      if (o.graspable()) targets.push_back(o.id);
    if (targets.empty()) choose_object(scene, ObjectQuery{});  // throws: no graspable object, with the counts
  } else {
    targets.push_back(choose_object(scene, query));
  }
  write_objects_png(objects_png, scene, targets.size() == 1 ? targets[0] : -1);
  std::printf("%s\n", scene.str().c_str());
  for (int id : targets) {
    const PlaneObject& o = scene.objects[static_cast<size_t>(id)];
    std::printf("object %d: %d pixels, size [%.3f, %.3f, %.3f] m, %.3f m away: %s\n", id, o.pixels, o.size.x(),
                o.size.y(), o.size.z(), o.distance, o.reason.c_str());
    if (!o.graspable()) std::printf("warning: object %d is %s; planning on it as asked\n", id, o.reason.c_str());
  }

  const std::string hand_yaml = given_or_shipped(args.hand, "configs/hands/allegro.yaml");
  auto hand = HandModel::load(hand_yaml);
  const HeuristicPlannerOptions heuristic = load_heuristic_planner_options(hand_yaml, *hand);
  PlanModels models = load_plan_models(args.models, prior, hand, heuristic);
  if (!models.ensemble.empty())
    std::printf("classifier: an ensemble of %zu (classifier.h5 to classifier_%zu.h5), the mean of their logits\n",
                models.ensemble.size() + 1, models.ensemble.size() + 1);
  for (int id : targets) {
    PerceptionResult perception = object_perception(scene, id, scene_options);
    VoxelGrid voxels = voxelize_points(object_points_in_object_frame(perception), perception.size);
    const DepthPlan plan = plan_perceived(std::move(perception), std::move(voxels), camera, *hand, *models.classifier,
                                          *models.prior, opt, models.others());
    VG_CHECK(plan.summary.status != PlanStatus::kFailed, "plan: object " << id << ": " << plan.summary.str());
    write_one_plan(plan, *hand, camera, scene.depth, args, po.type,
                   args.all_objects ? "plan_" + std::to_string(id) : std::string("plan"));
  }
  std::printf("wrote %s\n", objects_png.c_str());
}

}  // namespace

void setup_plan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", "Plan a grasp from one depth image (MAP inference in the trained networks)");
  cmd->add_option("--depth", args->depth,
                  "Depth image: 16-bit PNG (--depth-scale per metre) or float TIFF/EXR (m); required");
  cmd->add_option("--cloud", args->cloud,
                  "Organized PCD (x y z, metres, camera frame) instead of --depth; intrinsics fitted when no --camera");
  cmd->add_option("--camera", args->camera, "Camera YAML (ROS camera_info layout); required with --depth");
  cmd->add_option("--models", args->models, "Models folder: classifier.h5, mdn.h5, gmm.h5; required to plan");
  cmd->add_option("--prior", args->prior, "Prior: mdn, gmm or uniform")->capture_default_str();
  cmd->add_option("--type", args->type, "Grasp type: side or overhead")->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (plan.json, plan.png, objects.png)")->capture_default_str();
  cmd->add_option("--hand", args->hand, "Hand YAML (default: the shipped configs/hands/allegro.yaml)");
  cmd->add_option("--starts", args->starts, "Parallel starts (default: config plan.starts or 4)");
  cmd->add_option("--seed", args->seed, "Random seed (default: config plan.seed or 0)");
  cmd->add_option("--depth-scale", args->depth_scale,
                  "Values per metre of a 16-bit PNG (1000 = millimetres; TUM RGB-D: 5000)")
      ->capture_default_str();
  cmd->add_flag("--list-objects", args->list_objects,
                "Print the objects on the supporting plane (graspable or why not), write objects.png, do not plan");
  cmd->add_option("--object", args->object, "Plan on the object with this id (see --list-objects)");
  cmd->add_option("--pixel", args->pixel, "Plan on the object at pixel U,V (column, row)");
  cmd->add_option("--roi", args->roi, "Plan on the object with most pixels in the box X,Y,W,H (pixels)");
  cmd->add_flag("--all-objects", args->all_objects, "Plan on every graspable object: plan_<id>.json, plan_<id>.png");
  add_config_options(cmd, &args->config);
  cmd->callback([args] { run_plan(*args); });
}

}  // namespace voxgrasp::tools
