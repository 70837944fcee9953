// `voxgrasp plan`: a grasp from one depth image by MAP inference in the trained networks.
//
//   voxgrasp plan --depth D.png --camera C.yaml --models DIR --prior {mdn,gmm,uniform}
//                 --type {side,overhead} [--out DIR] [--hand H.yaml] [--starts N] [--seed S]
//                 [--config FILE] [--set k=v] [--print-config]
//
// Models folder: DIR/classifier.h5 (with its frozen encoder), DIR/mdn.h5, DIR/gmm.h5
// (plan/plan_from_depth.h). Writes DIR/plan.json (DESIGN.md "Plans (JSON)": the 14-D config, the
// palm pose in the object, camera and world frames as position + quaternion qx, qy, qz, qw, all
// joints by URDF name, success probability, prior log-density, iterations, time) and
// DIR/plan.png (the planned hand over the depth image). Config keys (all optional):
// plan.* (tools/plan_config.h) and plan.seed, perception.* (as datagen: tools/data_config.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/error.h"
#include "data/hand/grasp_config.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "data/render/camera.h"
#include "data/render/depth_image.h"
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
  std::string depth, camera, models, prior = "mdn", type = "side", out = "runs/plan";
  std::string hand;  // default: the shipped configs/hands/allegro.yaml
  int starts = -1;
  long long seed = -1;
};

void run_plan(const PlanArgs& args) {
  Config cfg = load_config(args.config);
  PlanFromDepthOptions opt;
  opt.planner = read_planner_options(cfg);
  PlannerOptions& po = opt.planner;
  if (args.starts > 0) po.starts = args.starts;
  // The same perception settings (section `perception`) and defaults as datagen.
  opt.perception = read_perception_options(cfg);
  const long long seed = args.seed >= 0 ? args.seed : cfg.get<long long>("plan.seed", 0);
  po.seed = static_cast<std::uint64_t>(seed);
  if (finish_config(args.config, cfg)) return;

  po.type = grasp_type_from_string(args.type, "plan: --type is");
  const PriorKind prior = prior_kind_from_string(args.prior);
  VG_CHECK(!args.depth.empty() && !args.camera.empty() && !args.models.empty(),
           "plan: --depth, --camera and --models are required");

  const std::string hand_yaml = given_or_shipped(args.hand, "configs/hands/allegro.yaml");
  auto hand = HandModel::load(hand_yaml);
  const HeuristicPlannerOptions heuristic = load_heuristic_planner_options(hand_yaml, *hand);
  const Camera camera = load_camera_yaml(args.camera);
  const DepthImage depth = read_depth(args.depth);
  VG_CHECK(depth.width == camera.intrinsics.width && depth.height == camera.intrinsics.height,
           "plan: depth image " << args.depth << " is " << depth.width << "x" << depth.height << " but camera "
                                << args.camera << " is " << camera.intrinsics.width << "x" << camera.intrinsics.height);
  PlanModels models = load_plan_models(args.models, prior, hand, heuristic);

  const DepthPlan plan = plan_from_depth(depth, camera, *hand, models, opt);
  const PlanSummary& s = plan.summary;
  VG_CHECK(s.status != PlanStatus::kFailed, "plan: " << s.str());

  std::error_code ec;
  fs::create_directories(args.out, ec);
  VG_CHECK(fs::is_directory(args.out), "plan: cannot create output folder '" << args.out << "'");
  GraspRecord rec = make_grasp_record(*hand, grasp_from_vector(*hand, s.theta, po.type));
  rec.camera_from_palm = plan.camera_from_palm;
  if (camera.has_pose) rec.world_from_palm = plan.world_from_palm;
  rec.success_probability = s.success_probability;
  rec.prior_log_density = s.prior_log_density;
  rec.iterations = s.iterations;
  rec.time_s = plan.total_seconds;
  const std::string json = (fs::path(args.out) / "plan.json").string();
  const std::string png = (fs::path(args.out) / "plan.png").string();
  write_grasp_json(json, *hand, rec);
  char title[160];
  std::snprintf(title, sizeof title, "%s %s prior: p %.3f -> %.3f%s", args.type.c_str(), args.prior.c_str(),
                s.initial_probability, s.success_probability, s ? "" : " (collides)");
  write_plan_png(png, depth, camera.intrinsics, *hand, plan.camera_from_palm, plan.joints,
                 plan.perception.object_points, title);

  std::printf("perception: %s\n", plan.perception.str().c_str());
  std::printf("%s\n", s.str().c_str());
  std::printf("time: perception %.1f ms, encoder %.1f ms, planning %.1f ms, total %.1f ms\n",
              plan.perception_seconds * 1e3, plan.encoder_seconds * 1e3, s.seconds * 1e3, plan.total_seconds * 1e3);
  if (!s) std::printf("warning: every start's preshape collides with the perceived object or table\n");
  std::printf("wrote %s, %s\n", json.c_str(), png.c_str());
}

}  // namespace

void setup_plan(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", "Plan a grasp from one depth image (MAP inference in the trained networks)");
  cmd->add_option("--depth", args->depth, "Depth image: 16-bit PNG (mm) or float TIFF/EXR (m); required");
  cmd->add_option("--camera", args->camera, "Camera YAML (ROS camera_info layout); required");
  cmd->add_option("--models", args->models, "Models folder: classifier.h5, mdn.h5, gmm.h5; required");
  cmd->add_option("--prior", args->prior, "Prior: mdn, gmm or uniform")->capture_default_str();
  cmd->add_option("--type", args->type, "Grasp type: side or overhead")->capture_default_str();
  cmd->add_option("--out", args->out, "Output folder (plan.json, plan.png)")->capture_default_str();
  cmd->add_option("--hand", args->hand, "Hand YAML (default: the shipped configs/hands/allegro.yaml)");
  cmd->add_option("--starts", args->starts, "Parallel starts (default: config plan.starts or 4)");
  cmd->add_option("--seed", args->seed, "Random seed (default: config plan.seed or 0)");
  add_config_options(cmd, &args->config);
  cmd->callback([args] { run_plan(*args); });
}

}  // namespace voxgrasp::tools
