// `voxgrasp benchmark`: the simulated planning benchmark (plan/benchmark.h; the paper's Figures 4
// and 5 in simulation).
//
//   voxgrasp benchmark --config configs/benchmark.yaml [--set k=v] [--print-config]
//                      [--models DIR] [--meshes DIR] [--out DIR] [--json]
//
// Objects: the meshes of --meshes / objects.meshes, or (empty) objects.primitives generated
// primitives with objects.seed (written to OUT/primitives), which must differ from the grasp
// data's seed. Scenes, rendering, sensor noise, perception and the primitives' shape ranges: the
// sections of datagen_config (the grasp-data YAML the models were trained on), each key
// overridable in this file's own scene / noise / render / perception / objects.primitive sections. Before
// running, the training meshes recorded in the models' run folders (DIR/<model>/config.yaml
// `data:` → its folder's `primitives/`, where `datagen` writes generated objects) are compared
// with the benchmark's: the same folder or a byte-identical mesh is an error, as is an object
// whose identity (SHA-256, scale) is a model's train or validation object, unless
// objects.training_objects is skip (then such objects are left out and counted) or only (then only
// they are kept: an in-sample diagnostic).
// Judges: the quasi-static simulator (simulator_config) always; with `judge: mujoco|both` also the
// MuJoCo physics judge (physics_config, configs/sim/physics.yaml keys).
// Writes OUT/benchmark.csv (one row per trial), OUT/starts.csv (one row per planner start: p and
// log prior before and after L-BFGS-B, θ0 and θ), OUT/benchmark.json (the tables) and
// OUT/config.yaml (the effective config); prints the tables (or, with --json, the JSON).
#include <CLI/CLI.hpp>

#include <algorithm>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/geometry/primitives.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "data/sim/judge_choice.h"
#include "plan/benchmark.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/plan_config.h"
#include "tools/sim_config.h"
#include "tools/training_objects.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct BenchmarkArgs {
  ConfigArgs config;
  std::string models, meshes, out;
  bool json = false;
};

void run_benchmark_cmd(const BenchmarkArgs& args) {
  Config cfg = load_config(args.config);
  BenchmarkOptions o;
  const long long seed = cfg.get<long long>("seed", 7);
  VG_CHECK(seed >= 0, cfg.source() << ": seed must be >= 0 (got " << seed << ")");
  o.seed = static_cast<std::uint64_t>(seed);
  const std::string models_cfg = cfg.get<std::string>("models", "runs/quickstart/models");
  const std::string out_cfg = cfg.get<std::string>("out", "runs/benchmark");
  o.hand_yaml = cfg.get_config_path("hand", "configs/hands/allegro.yaml");
  const std::string sim_yaml = cfg.get_config_path("simulator_config", "configs/sim/simulator.yaml");
  // The MuJoCo judge besides the quasi-static simulator (judge: mujoco | both), with its settings.
  o.judge =
      judge_choice_from_string(cfg.get<std::string>("judge", judge_choice_name(o.judge)), cfg.source() + ": judge");
  const std::string physics_yaml = cfg.get_config_path("physics_config", "configs/sim/physics.yaml");
  o.poses_per_object = cfg.get<int>("poses_per_object", o.poses_per_object);
  o.types.clear();
  const std::string types_what = cfg.source() + ": types lists";
  for (const std::string& t : cfg.get<std::vector<std::string>>("types", {"side", "overhead"}))
    o.types.push_back(grasp_type_from_string(t, types_what.c_str()));
  o.planners.clear();
  for (const std::string& p : cfg.get<std::vector<std::string>>("planners", {"heuristic", "uniform", "gmm", "mdn"}))
    o.planners.push_back(benchmark_planner_from_string(p));

  // Scenes, noise, rendering, perception and the primitives' shape ranges: the grasp-data config's
  // sections, then ours on top.
  const std::string datagen_yaml = cfg.get_config_path("datagen_config", "configs/datagen/grasps.yaml");
  Config dcfg = Config::load(datagen_yaml);
  const long long training_seed = dcfg.get<long long>("seed", 1);
  const std::string meshes_cfg = cfg.get<std::string>("objects.meshes", "");
  o.mesh_scale = cfg.get<double>("objects.scale", 1.0);
  const int primitives = cfg.get<int>("objects.primitives", 10);
  const long long object_seed = cfg.get<long long>("objects.seed", 9001);
  // What to do with a given object that a model trained or validated on: refuse the run, or
  // skip the object (a scan folder whose test split is the evaluation set).
  const std::string training_objects = cfg.get<std::string>("objects.training_objects", "refuse");
  VG_CHECK(training_objects == "refuse" || training_objects == "skip" || training_objects == "only",
           cfg.source() << ": objects.training_objects is '" << training_objects << "', expected refuse, skip or only");
  VG_CHECK(object_seed >= 0, cfg.source() << ": objects.seed must be >= 0 (got " << object_seed << ")");
  const PrimitiveOptions primitive =
      read_primitive_options(cfg, "objects.primitive", read_primitive_options(dcfg, "objects.primitive"));
  o.scene = read_scene_options(cfg, "scene", read_scene_options(dcfg, "scene", o.scene));
  o.noise = read_noise_options(cfg, "noise", read_noise_options(dcfg, "noise"));
  o.render = read_render_options(cfg, "render", read_render_options(dcfg, "render"));
  o.perception = read_perception_options(cfg, "perception", read_perception_options(dcfg, "perception"));

  o.planner = read_planner_options(cfg);
  o.uniform.position_delta = cfg.get<double>("plan.uniform.position_delta", o.uniform.position_delta);
  o.uniform.angle_delta = cfg.get<double>("plan.uniform.angle_delta", o.uniform.angle_delta);
  // The montage: one planner's plans of one grasp type (the MDN's side grasps by default, or the
  // last planner and first type listed when those are not run).
  const bool has_mdn = std::find(o.planners.begin(), o.planners.end(), BenchmarkPlanner::kMdn) != o.planners.end();
  std::string montage_planner = cfg.get<std::string>("montage.planner", "");
  if (montage_planner.empty()) montage_planner = has_mdn ? "mdn" : benchmark_planner_name(o.planners.back());
  std::string montage_type = cfg.get<std::string>("montage.type", "");
  if (montage_type.empty()) montage_type = grasp_type_name(o.types.front());
  const bool montage = cfg.get<bool>("montage.write", true);
  o.montage_planner = benchmark_planner_from_string(montage_planner);
  o.montage_type = grasp_type_from_string(montage_type, (cfg.source() + ": montage.type").c_str());
  o.threads = cfg.get<int>("job.threads", 0);
  o.parallel = benchmark_parallel_from_string(cfg.get<std::string>("job.parallel", "trials"));
  if (finish_config(args.config, cfg)) return;

  Config sim_cfg = Config::load(sim_yaml);
  o.simulator = read_simulator_options(sim_cfg, "");
  sim_cfg.check_all_used();
  if (uses_mujoco(o.judge)) {
    Config physics_cfg = Config::load(physics_yaml);
    o.physics = read_physics_options(physics_cfg, "");
    o.decomposition = read_decomposition_options(physics_cfg);
    physics_cfg.check_all_used();
  }
  auto hand = HandModel::load(o.hand_yaml);
  o.heuristic = load_heuristic_planner_options(o.hand_yaml, *hand);

  o.models_dir = args.models.empty() ? models_cfg : args.models;
  VG_CHECK(fs::is_directory(o.models_dir), "benchmark: models folder " << o.models_dir << " does not exist");
  const std::string out = args.out.empty() ? out_cfg : args.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  VG_CHECK(fs::is_directory(out), "benchmark: cannot create output folder '" << out << "'");
  o.physics_cache = (fs::path(out) / "physics_cache").string();
  const std::string meshes = args.meshes.empty() ? meshes_cfg : args.meshes;
  if (!meshes.empty()) {
    VG_CHECK(fs::is_directory(meshes), "benchmark: objects folder " << meshes << " does not exist");
    o.mesh_paths = list_mesh_files(meshes);
  } else {
    VG_CHECK(object_seed != training_seed,
             cfg.source() << ": objects.seed is " << object_seed << ", the seed of " << datagen_yaml
                          << ": the generated objects would be the training objects; choose another seed");
    VG_CHECK(primitives >= 1, cfg.source() << ": objects.primitives must be >= 1 when no mesh folder is given (got "
                                           << primitives << ")");
    o.mesh_paths = write_primitive_set((fs::path(out) / "primitives").string(), primitives,
                                       static_cast<std::uint64_t>(object_seed), primitive);
  }
  if (training_objects == "skip")
    o.mesh_paths = without_training_objects(o.mesh_paths, o.mesh_scale, o.models_dir, "benchmark");
  else if (training_objects == "only")
    o.mesh_paths = only_training_objects(o.mesh_paths, o.mesh_scale, o.models_dir, "benchmark");
  else check_not_training_objects(o.mesh_paths, o.mesh_scale, o.models_dir, "benchmark");
  if (montage) o.montage_path = (fs::path(out) / ("montage_" + montage_planner + "_" + montage_type + ".png")).string();
  {
    std::ofstream f(fs::path(out) / "config.yaml");
    f << cfg.dump_effective() << "\n";
  }
  o.validate();
  if (!args.json) {
    const std::string judge =
        o.judge == JudgeChoice::kQuasiStatic ? "" : ", judge " + std::string(judge_choice_name(o.judge));
    std::printf("benchmark: %zu objects x %d pose(s) x %zu grasp type(s) x %zu planner(s)%s, models %s -> %s\n",
                o.mesh_paths.size(), o.poses_per_object, o.types.size(), o.planners.size(), judge.c_str(),
                o.models_dir.c_str(), out.c_str());
    std::fflush(stdout);
  }
  const BenchmarkResult r = run_benchmark(o);
  const std::string csv = (fs::path(out) / "benchmark.csv").string();
  const std::string json_path = (fs::path(out) / "benchmark.json").string();
  const std::string starts_csv = (fs::path(out) / "starts.csv").string();
  r.write_csv(csv);
  r.write_starts_csv(starts_csv);
  const std::string json = r.to_json();
  {
    std::ofstream f(json_path);
    f << json << "\n";
    VG_CHECK(f.good(), "benchmark: cannot write " << json_path);
  }
  if (args.json) {
    std::printf("%s\n", json.c_str());
  } else {
    std::printf("%s", r.table_text().c_str());
    if (r.classifiers > 1)
      std::printf("classifier: an ensemble of %d (classifier.h5 to classifier_%d.h5), the mean of their logits\n",
                  r.classifiers, r.classifiers);
    std::printf("wrote %s, %s, %s%s%s\n", csv.c_str(), starts_csv.c_str(), json_path.c_str(),
                o.montage_path.empty() ? "" : ", ", o.montage_path.c_str());
  }
}

}  // namespace

void setup_benchmark(CLI::App& app) {
  auto args = std::make_shared<BenchmarkArgs>();
  auto* cmd = app.add_subcommand("benchmark",
                                 "Simulated planning benchmark: held-out objects x poses x grasp types x planners");
  add_config_options(cmd, &args->config, "configs/benchmark.yaml");
  cmd->add_option("--models", args->models, "Models folder: classifier.h5, gmm.h5, mdn.h5 (overrides config 'models')");
  cmd->add_option("--meshes", args->meshes,
                  "Folder of meshes never used in training (overrides config 'objects.meshes'; default: "
                  "generated primitives)");
  cmd->add_option("--out,-o", args->out, "Output folder (overrides config 'out')");
  cmd->add_flag("--json", args->json, "Print the JSON instead of the tables");
  cmd->callback([args] { run_benchmark_cmd(*args); });
}

}  // namespace voxgrasp::tools
