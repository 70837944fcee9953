// `voxgrasp agreement`: the agreement study of the two judges (data/datagen/agreement_study.h).
//
//   voxgrasp agreement [--config configs/agreement.yaml] [--set k=v] [--out DIR] [--print-config]
//
// Objects: objects.primitives generated primitives (seed objects.seed, written to OUT/primitives,
// source "primitives") and the meshes of objects.meshes (source "scans"; a missing folder is
// skipped with a note, so the built-in data alone works). Scenes, noise, rendering, perception
// and the primitives' shapes come from datagen_config, as for the benchmark. Writes
// OUT/agreement.txt (the report it prints), OUT/attempts.csv, OUT/disagreements/*.png and
// OUT/config.yaml.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "core/error.h"
#include "data/datagen/agreement_study.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/geometry/primitives.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/sim_config.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct AgreementArgs {
  ConfigArgs config;
  std::string out;
};

void run_agreement_cmd(const AgreementArgs& args) {
  Config cfg = load_config(args.config);
  AgreementStudyOptions o;
  const long long seed = cfg.get<long long>("seed", 3);
  VG_CHECK(seed >= 0, cfg.source() << ": seed must be >= 0 (got " << seed << ")");
  o.seed = static_cast<std::uint64_t>(seed);
  const std::string out_cfg = cfg.get<std::string>("out", "runs/agreement");
  const std::string out = args.out.empty() ? out_cfg : args.out;
  o.hand_yaml = cfg.get_config_path("hand", "configs/hands/allegro.yaml");
  const std::string datagen_yaml = cfg.get_config_path("datagen_config", "configs/datagen/grasps.yaml");
  const std::string sim_yaml = cfg.get_config_path("simulator_config", "configs/sim/simulator.yaml");
  const std::string physics_yaml = cfg.get_config_path("physics_config", "configs/sim/physics.yaml");
  const int primitives = cfg.get<int>("objects.primitives", 50);
  const long long object_seed = cfg.get<long long>("objects.seed", 9101);
  VG_CHECK(object_seed >= 0, cfg.source() << ": objects.seed must be >= 0");
  const std::string meshes = cfg.get<std::string>("objects.meshes", "");
  o.mesh_scale = cfg.get<double>("objects.scale", 1.0);
  o.views_per_object = cfg.get<int>("views_per_object", o.views_per_object);
  o.grasps_per_view = cfg.get<int>("grasps_per_view", o.grasps_per_view);
  o.overhead_fraction = cfg.get<double>("overhead_fraction", o.overhead_fraction);
  o.pictures_per_cause = cfg.get<int>("pictures_per_cause", o.pictures_per_cause);
  o.threads = cfg.get<int>("job.threads", 0);
  VG_CHECK(primitives >= 0, cfg.source() << ": objects.primitives must be >= 0 (got " << primitives << ")");
  if (finish_config(args.config, cfg)) return;

  Config dcfg = Config::load(datagen_yaml);
  const PrimitiveOptions primitive = read_primitive_options(dcfg, "objects.primitive");
  o.scene = read_scene_options(dcfg, "scene");
  o.noise = read_noise_options(dcfg, "noise");
  o.render = read_render_options(dcfg, "render");
  o.perception = read_perception_options(dcfg, "perception");
  Config sim_cfg = Config::load(sim_yaml);
  o.simulator = read_simulator_options(sim_cfg, "");
  sim_cfg.check_all_used();
  Config physics_cfg = Config::load(physics_yaml);
  o.physics = read_physics_options(physics_cfg, "");
  o.decomposition = read_decomposition_options(physics_cfg);
  physics_cfg.check_all_used();
  auto hand = HandModel::load(o.hand_yaml);
  o.planner = load_heuristic_planner_options(o.hand_yaml, *hand);

  std::error_code ec;
  fs::create_directories(out, ec);
  VG_CHECK(fs::is_directory(out), "agreement: cannot create output folder '" << out << "'");
  if (primitives > 0) {
    for (const auto& p : write_primitive_set((fs::path(out) / "primitives").string(), primitives,
                                             static_cast<std::uint64_t>(object_seed), primitive)) {
      o.mesh_paths.push_back(p);
      o.sources.push_back("primitives");
    }
  }
  if (!meshes.empty()) {
    if (fs::is_directory(meshes)) {
      for (const auto& p : list_mesh_files(meshes)) {
        o.mesh_paths.push_back(p);
        o.sources.push_back("scans");
      }
    } else {
      std::printf("agreement: no folder %s: the study runs on the primitives alone\n", meshes.c_str());
    }
  }
  VG_CHECK(!o.mesh_paths.empty(), "agreement: no objects (objects.primitives is 0 and no objects.meshes folder)");
  o.pictures_dir = (fs::path(out) / "disagreements").string();
  o.physics_cache = (fs::path(out) / "physics_cache").string();
  {
    std::ofstream f(fs::path(out) / "config.yaml");
    f << cfg.dump_effective() << "\n";
  }
  std::printf("agreement: %zu objects x %d views x %d heuristic grasps, both judges -> %s\n", o.mesh_paths.size(),
              o.views_per_object, o.grasps_per_view, out.c_str());
  std::fflush(stdout);
  const AgreementStudy study = run_agreement_study(o);
  const std::string report = study.report();
  const std::string report_path = (fs::path(out) / "agreement.txt").string();
  const std::string csv = (fs::path(out) / "attempts.csv").string();
  {
    std::ofstream f(report_path);
    f << report;
    VG_CHECK(f.good(), "agreement: cannot write " << report_path);
  }
  study.write_csv(csv);
  std::printf("%swrote %s, %s, %s/\n", report.c_str(), report_path.c_str(), csv.c_str(), o.pictures_dir.c_str());
}

}  // namespace

void setup_agreement(CLI::App& app) {
  auto args = std::make_shared<AgreementArgs>();
  auto* cmd = app.add_subcommand(
      "agreement", "Agreement study of the two judges (quasi-static, MuJoCo) on heuristic grasp attempts");
  add_config_options(cmd, &args->config, "configs/agreement.yaml");
  cmd->add_option("--out,-o", args->out, "Output folder (overrides config 'out')");
  cmd->callback([args] { run_agreement_cmd(*args); });
}

}  // namespace voxgrasp::tools
