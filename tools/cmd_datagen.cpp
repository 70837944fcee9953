// `voxgrasp datagen <kind>`: training-data generation. One function per kind adds its
// sub-subcommand (add_reconstruction below; the grasp dataset adds add_grasps the same way).
//
//   voxgrasp datagen reconstruction --config configs/datagen/reconstruction.yaml [--set k=v]
//                                   [--out FILE] [--meshes DIR] [--max-items N] [--fresh]
//   voxgrasp datagen grasps --config configs/datagen/grasps.yaml [--set k=v] [--out FILE] [--meshes DIR]
//                           [--max-items N] [--fresh]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/datagen/datagen_grasps.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/geometry/primitives.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/sim_config.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

// The objects of a data job: the meshes of `folder`, or (folder empty) `count` generated
// primitives written as OBJ to `<run_dir>/primitives`.
std::vector<std::string> job_meshes(const std::string& folder, int count, std::uint64_t seed,
                                    const PrimitiveOptions& primitive, const fs::path& run_dir) {
  if (!folder.empty()) return list_mesh_files(folder);
  VG_CHECK(count >= 1, "datagen: objects.primitives must be >= 1 when no mesh folder is given (got " << count << ")");
  return write_primitive_set((run_dir / "primitives").string(), count, seed, primitive);
}

// ---- what both jobs share ----------------------------------------------------------------------

struct DataJobArgs {
  ConfigArgs config;
  std::string out;     // overrides config `out`
  std::string meshes;  // overrides config `objects.meshes`
  long long max_items = -1;
  bool fresh = false;  // overwrite instead of resuming
};

// The config keys that name a job's objects, read before the job's own keys.
struct JobObjects {
  std::string out, meshes;
  int primitives = 20;
  PrimitiveOptions primitive;
};

// seed, out, objects.* (Options: ReconstructionJobOptions or GraspJobOptions).
template <typename Options>
JobObjects read_job_objects(Config& cfg, const std::string& default_out, Options* o) {
  const long long seed = cfg.get<long long>("seed", 1);
  VG_CHECK(seed >= 0, cfg.source() << ": seed must be >= 0 (got " << seed << ")");
  o->seed = static_cast<std::uint64_t>(seed);
  JobObjects j;
  j.out = cfg.get<std::string>("out", default_out);
  j.meshes = cfg.get<std::string>("objects.meshes", "");
  o->mesh_scale = cfg.get<double>("objects.scale", 1.0);
  j.primitives = cfg.get<int>("objects.primitives", 20);
  j.primitive = read_primitive_options(cfg, "objects.primitive");
  return j;
}

// scene, noise, render, perception and job.* (resume, max_items, batch_size, threads).
template <typename Options>
void read_job_pipeline(Config& cfg, const DataJobArgs& args, Options* o) {
  o->scene = read_scene_options(cfg, "scene", o->scene);
  o->noise = read_noise_options(cfg, "noise");
  o->render = read_render_options(cfg, "render");
  o->perception = read_perception_options(cfg, "perception");
  o->resume = cfg.get<bool>("job.resume", true) && !args.fresh;
  o->max_items = cfg.get<long long>("job.max_items", -1);
  if (args.max_items >= 0) o->max_items = args.max_items;
  o->batch_size = cfg.get<int>("job.batch_size", 0);
  o->threads = cfg.get<int>("job.threads", 0);
}

// The output path (its folder is created) and the mesh list, once the config is complete.
template <typename Options>
void resolve_job_output(const JobObjects& j, const DataJobArgs& args, Options* o) {
  o->out_path = args.out.empty() ? j.out : args.out;
  const fs::path run_dir = fs::absolute(o->out_path).parent_path();
  fs::create_directories(run_dir);
  o->mesh_paths = job_meshes(args.meshes.empty() ? j.meshes : args.meshes, j.primitives, o->seed, j.primitive, run_dir);
  o->validate();
}

CLI::App* add_job_subcommand(CLI::App* datagen, const std::string& name, const std::string& help,
                             const std::string& default_config, const std::string& max_items_help, DataJobArgs* args) {
  auto* cmd = datagen->add_subcommand(name, help);
  add_config_options(cmd, &args->config, default_config);
  cmd->add_option("--out,-o", args->out, "Output HDF5 file (overrides config 'out')");
  cmd->add_option("--meshes", args->meshes,
                  "Folder of meshes (overrides config 'objects.meshes'; default: generated primitives)");
  cmd->add_option("--max-items", args->max_items, max_items_help);
  cmd->add_flag("--fresh", args->fresh, "Start the output afresh instead of resuming it");
  return cmd;
}

// ---- reconstruction ---------------------------------------------------------------------------

void run_reconstruction(const DataJobArgs& args) {
  Config cfg = load_config(args.config);
  ReconstructionJobOptions o;
  const JobObjects objects = read_job_objects(cfg, "runs/datagen/reconstruction.h5", &o);
  o.views_per_object = cfg.get<int>("views_per_object", 10);
  read_job_pipeline(cfg, args, &o);
  if (finish_config(args.config, cfg)) return;
  o.config_yaml = cfg.dump_effective();
  resolve_job_output(objects, args, &o);
  std::printf("datagen reconstruction: %zu objects x %d views -> %s\n", o.mesh_paths.size(), o.views_per_object,
              o.out_path.c_str());
  std::fflush(stdout);
  const ReconstructionJobSummary s = run_reconstruction_job(o);
  std::printf("%s\n", s.str().c_str());
  if (s.skipped > 0) std::printf("first skipped view: %s\n", s.first_skip_reason.c_str());
}

void add_reconstruction(CLI::App* datagen) {
  auto args = std::make_shared<DataJobArgs>();
  auto* cmd = add_job_subcommand(
      datagen, "reconstruction", "Partial-view / full-mesh voxel pairs for the autoencoder (reconstruction.h5)",
      "configs/datagen/reconstruction.yaml", "Stop after writing this many new rows (resume later)", args.get());
  cmd->callback([args] { run_reconstruction(*args); });
}

// ---- grasps (data/datagen/datagen_grasps.h) -------------------------------------------------------------

void run_grasps(const DataJobArgs& args) {
  Config cfg = load_config(args.config);
  GraspJobOptions o;
  const JobObjects objects = read_job_objects(cfg, "runs/datagen/grasps.h5", &o);
  o.views_per_object = cfg.get<int>("views_per_object", 5);
  o.grasps_per_view = cfg.get<int>("grasps_per_view", 20);
  o.overhead_fraction = cfg.get<double>("overhead_fraction", -1.0);
  o.hand_yaml = cfg.get_config_path("hand", "configs/hands/allegro.yaml");
  const std::string sim_yaml = cfg.get_config_path("simulator_config", "configs/sim/simulator.yaml");
  o.judge = judge_choice_from_string(cfg.get<std::string>("simulator.judge", "quasi_static"),
                                     cfg.source() + ": simulator.judge");
  const std::string physics_yaml = cfg.get_config_path("simulator.physics_config", "configs/sim/physics.yaml");
  read_job_pipeline(cfg, args, &o);
  if (finish_config(args.config, cfg)) return;
  o.config_yaml = cfg.dump_effective();
  Config sim_cfg = Config::load(sim_yaml);
  o.simulator = read_simulator_options(sim_cfg, "");
  sim_cfg.check_all_used();
  if (o.judge == JudgeChoice::kMujoco) {
    Config physics_cfg = Config::load(physics_yaml);
    o.physics = read_physics_options(physics_cfg, "");
    o.decomposition = read_decomposition_options(physics_cfg);
    physics_cfg.check_all_used();
    o.physics_yaml = physics_cfg.dump_effective();
  }
  auto hand = HandModel::load(o.hand_yaml);
  o.planner = load_heuristic_planner_options(o.hand_yaml, *hand);
  resolve_job_output(objects, args, &o);
  if (o.judge == JudgeChoice::kMujoco)
    o.physics_cache = (std::filesystem::path(o.out_path).parent_path() / "physics_cache").string();
  std::printf("datagen grasps: %zu objects x %d views x %d grasps -> %s\n", o.mesh_paths.size(), o.views_per_object,
              o.grasps_per_view, o.out_path.c_str());
  std::fflush(stdout);
  const GraspJobSummary s = run_grasp_job(o);
  std::printf("%s\n", s.str().c_str());
  if (s.skipped > 0) std::printf("first skipped view: %s\n", s.first_skip_reason.c_str());
}

void add_grasps(CLI::App* datagen) {
  auto args = std::make_shared<DataJobArgs>();
  auto* cmd = add_job_subcommand(datagen, "grasps", "Heuristic grasps labelled by the simulator (grasps.h5)",
                                 "configs/datagen/grasps.yaml", "Stop after writing this many new views (resume later)",
                                 args.get());
  cmd->callback([args] { run_grasps(*args); });
}

}  // namespace

void setup_datagen(CLI::App& app) {
  auto* cmd = app.add_subcommand("datagen", "Generate training data (reconstruction, ...)");
  cmd->require_subcommand(1);
  add_reconstruction(cmd);
  add_grasps(cmd);
}

}  // namespace voxgrasp::tools
