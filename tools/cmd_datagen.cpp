// `voxgrasp datagen <kind>`: training-data generation. One function per kind adds its
// sub-subcommand (add_reconstruction below; the grasp dataset adds add_grasps the same way).
//
//   voxgrasp datagen reconstruction --config configs/datagen/reconstruction.yaml [--set k=v]
//                                   [--out FILE] [--meshes DIR] [--max-items N] [--fresh]
//   voxgrasp datagen grasps --config configs/datagen/grasps.yaml [--set k=v] [--out FILE] [--meshes DIR]
//                           [--max-items N] [--fresh]
//   both also take [--shard I/N] (shard I of N into FILE.shard-I-of-N.h5, data/datagen/shards.h)
//   or [--mpi] (under mpirun/srun: shard rank/size per rank, then rank 0 merges into FILE)
//   voxgrasp datagen merge --out FILE [SHARD...]   (default: FILE.shard-*-of-*.h5)
//   voxgrasp datagen summary FILE [--objects] [--heights BIN]   (data/datagen/grasp_set_summary.h)
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/sha256.h"
#include "data/datagen/datagen_grasps.h"
#include "data/datagen/datagen_reconstruction.h"
#include "data/datagen/grasp_set_summary.h"
#include "data/datagen/shard_merge.h"
#include "data/datagen/shards.h"
#include "data/geometry/primitives.h"
#include "plan/plan_from_depth.h"
#include "plan/planned_proposals.h"
#include "plan/priors.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/mpi_world.h"
#include "tools/plan_config.h"
#include "tools/sim_config.h"
#include "tools/training_objects.h"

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
  std::string shard;   // "I/N": make shard I of N only
  bool mpi = false;    // one shard per MPI rank, rank 0 merges
};

// Where a run of a job writes: its shard (count 0: the whole job) and whether it draws progress.
struct JobPart {
  Shard shard;
  bool progress = true;
};

// Sets the job's shard and its file (out → out.shard-I-of-N.h5); returns the job's output path.
template <typename Options>
std::string apply_part(const JobPart& part, Options* o) {
  const std::string out = o->out_path;
  o->shard = part.shard;
  o->out_path = shard_path(out, part.shard);
  if (!part.progress) o->progress = nullptr;
  return out;
}

// Runs a datagen command as its flags ask: the whole job, one shard (--shard I/N), or (--mpi) one
// shard per MPI rank followed by rank 0 merging them into the job's output after every rank is
// done. run(part) runs the job and returns the job's output path ("" when it only printed the
// config). A rank that fails throws its own error; rank 0 then ends with one line naming the
// failed ranks, merges nothing and keeps the shards (complete ones stay complete; rerun resumes).
void run_data_command(const char* name, const DataJobArgs& args,
                      const std::function<std::string(const JobPart&)>& run) {
  std::string launcher;
  const int launched = launcher_world_size(&launcher);
  VG_CHECK(!(args.mpi && !args.shard.empty()),
           name << ": --mpi and --shard exclude each other (under --mpi each rank makes shard rank/size)");
  VG_CHECK(args.mpi || !args.shard.empty() || launched == 1,
           name << ": started by an MPI launcher with " << launched << " processes (" << launcher
                << ") but without --mpi: each would write the whole job into one file; add --mpi"
                << (mpi_built_in() ? "" : " (MPI is not built in: or start one process per shard with --shard I/N)"));
  if (!args.mpi) {
    JobPart part;
    if (!args.shard.empty()) part.shard = parse_shard(args.shard);
    run(part);
    return;
  }
  MpiSession mpi;
  JobPart part;
  part.shard = Shard{mpi.rank(), mpi.size()};
  part.progress = mpi.rank() == 0;
  std::string error, out;
  try {
    out = run(part);
  } catch (const std::exception& e) {
    error = e.what();
  }
  const std::vector<bool> ok = mpi.all_ok(error.empty());  // every rank done: a barrier
  VG_CHECK(error.empty(), "rank " << mpi.rank() << " of " << mpi.size() << ": " << error);
  if (mpi.rank() != 0) return;
  std::string failed;
  for (size_t r = 0; r < ok.size(); ++r)
    if (!ok[r]) failed += (failed.empty() ? "" : ", ") + std::to_string(r);
  VG_CHECK(failed.empty(),
           name << " --mpi: rank " << failed << " of " << mpi.size()
                << " failed (see its own error line): nothing merged, the shards are kept; run the same "
                   "command again to resume them");
  if (out.empty()) return;
  std::vector<std::string> shards;
  for (int i = 0; i < mpi.size(); ++i) shards.push_back(shard_path(out, Shard{i, mpi.size()}));
  std::printf("%s\n", merge_shards(shards, out).str().c_str());
  std::fflush(stdout);
}

// One entry of objects.sources: generated primitives, or the meshes of a folder at a scale.
struct ObjectSource {
  int primitives = 0;                // > 0: this many generated primitives (the job's objects.primitive shapes)
  std::vector<PrimitiveKind> kinds;  // the primitives' kinds; empty: objects.primitive.kinds
  std::string meshes;                // else: every mesh file of this folder
  double scale = 1.0;                // applied to the folder's meshes, units included (units: mm → × 0.001)
  std::string name;                  // recorded per object: "primitives", or the folder's name unless given
  int views = 0;                     // views of each of its objects; 0: the job's views_per_object
};

// A source's `units`: the length unit its mesh files are written in, as a factor to metres.
double unit_factor(const YAML::Node& v, const std::string& where) {
  const std::string u = v.IsScalar() ? v.Scalar() : "";
  if (u == "m") return 1.0;
  if (u == "cm") return 0.01;
  if (u == "mm") return 0.001;
  VG_FAIL(where << ": units must be m, cm or mm (got '" << (v.IsScalar() ? u : "a list or map") << "')");
}

// A source's `views_per_object`: a whole number >= 1.
int whole_views(const YAML::Node& v, const std::string& where) {
  const std::string text = v.IsScalar() ? v.Scalar() : "";
  const bool digits = !text.empty() && text.size() <= 9 && text.find_first_not_of("0123456789") == std::string::npos;
  const int n = digits ? std::stoi(text) : 0;
  VG_CHECK(n >= 1, where << ": views_per_object must be a whole number >= 1 (got '"
                         << (v.IsScalar() ? text : "a list or map") << "')");
  return n;
}

// The config keys that name a job's objects, read before the job's own keys.
struct JobObjects {
  std::string out, meshes;
  int primitives = 20;
  PrimitiveOptions primitive;
  std::vector<ObjectSource> sources;  // objects.sources; when given, objects.meshes/primitives/scale are not used
};

// objects.sources: a list of {primitives: N, kinds: [...] or all} and {meshes: DIR, scale: S,
// units: m|cm|mm} maps, in object order, each with an optional name and views_per_object (its
// objects' views; default the job's). Throws naming the entry for an unknown key, a map with both
// or neither of primitives and meshes, a count < 1, a scale <= 0, units other than m, cm, mm,
// views_per_object not a whole number >= 1, kinds without primitives, an unknown kind, or a second
// primitives entry.
std::vector<ObjectSource> read_object_sources(Config& cfg) {
  const YAML::Node list = cfg.node("objects.sources");
  VG_CHECK(list.IsSequence() && list.size() > 0,
           cfg.source() << ": objects.sources must be a non-empty list of {primitives: N} or {meshes: DIR, scale: S}");
  std::vector<ObjectSource> out;
  int primitive_sources = 0;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node e = list[i];
    const std::string where = cfg.source() + ": objects.sources[" + std::to_string(i) + "]";
    VG_CHECK(e.IsMap(), where << " must be a map ({primitives: N} or {meshes: DIR, scale: S})");
    ObjectSource src;
    bool has_primitives = false, has_meshes = false, has_scale = false, has_units = false, has_kinds = false;
    double units = 1.0;
    for (const auto& kv : e) {
      const std::string key = kv.first.as<std::string>();
      try {
        if (key == "primitives") {
          src.primitives = kv.second.as<int>();
          has_primitives = true;
        } else if (key == "meshes") {
          src.meshes = kv.second.as<std::string>();
          has_meshes = true;
        } else if (key == "scale") {
          src.scale = kv.second.as<double>();
          has_scale = true;
        } else if (key == "units") {
          units = unit_factor(kv.second, where);
          has_units = true;
        } else if (key == "name") {
          src.name = kv.second.as<std::string>();
        } else if (key == "kinds") {
          const YAML::Node k = kv.second;
          VG_CHECK(k.IsScalar() || k.IsSequence(), where << ": kinds must be a list of primitive kinds or all");
          const std::vector<std::string> names =
              k.IsScalar() ? std::vector<std::string>{k.as<std::string>()} : k.as<std::vector<std::string>>();
          src.kinds = primitive_kinds_from_names(names, where + ": kinds");
          has_kinds = true;
        } else if (key == "views_per_object") {
          src.views = whole_views(kv.second, where);
        } else {
          VG_FAIL(where << ": unknown key '" << key
                        << "' (expected primitives and kinds, or meshes, scale and units; and name, views_per_object)");
        }
      } catch (const YAML::Exception&) {
        VG_FAIL(where << ": key '" << key << "' has the wrong type");
      }
    }
    VG_CHECK(has_primitives != has_meshes, where << " needs exactly one of 'primitives' and 'meshes'");
    VG_CHECK(!has_primitives || src.primitives >= 1,
             where << ": primitives must be >= 1 (got " << src.primitives << ")");
    VG_CHECK(!(has_primitives && has_scale), where << ": 'scale' applies to meshes only");
    VG_CHECK(!(has_meshes && has_kinds), where << ": 'kinds' applies to primitives only");
    VG_CHECK(!(has_primitives && has_units), where << ": 'units' applies to meshes only");
    VG_CHECK(src.scale > 0.0, where << ": scale must be > 0 (got " << src.scale << ")");
    src.scale *= units;
    VG_CHECK(!has_meshes || !src.meshes.empty(), where << ": meshes is empty");
    if (src.name.empty()) {
      fs::path folder = fs::path(src.meshes).lexically_normal();
      if (!folder.has_filename()) folder = folder.parent_path();  // "DIR/"
      src.name = has_primitives ? "primitives" : folder.filename().string();
    }
    primitive_sources += has_primitives;
    VG_CHECK(primitive_sources <= 1, where << ": one primitives source at most (they share <run>/primitives)");
    out.push_back(src);
  }
  return out;
}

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
  if (cfg.has("objects.sources")) j.sources = read_object_sources(cfg);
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
  if (j.sources.empty()) {
    o->mesh_paths =
        job_meshes(args.meshes.empty() ? j.meshes : args.meshes, j.primitives, o->seed, j.primitive, run_dir);
  } else {
    VG_CHECK(args.meshes.empty(), "datagen: --meshes and objects.sources exclude each other");
    o->mesh_paths.clear();
    o->mesh_scales.clear();
    o->mesh_sources.clear();
    o->object_views.clear();
    const bool own_views =
        std::any_of(j.sources.begin(), j.sources.end(), [](const ObjectSource& s) { return s.views > 0; });
    for (const ObjectSource& src : j.sources) {
      PrimitiveOptions primitive = j.primitive;
      if (!src.kinds.empty()) primitive.kinds = src.kinds;
      const std::vector<std::string> paths = src.primitives > 0
                                                 ? job_meshes("", src.primitives, o->seed, primitive, run_dir)
                                                 : list_mesh_files(src.meshes);
      o->mesh_paths.insert(o->mesh_paths.end(), paths.begin(), paths.end());
      o->mesh_scales.insert(o->mesh_scales.end(), paths.size(), src.scale);
      o->mesh_sources.insert(o->mesh_sources.end(), paths.size(), src.name);
      if (own_views)
        o->object_views.insert(o->object_views.end(), paths.size(), src.views > 0 ? src.views : o->views_per_object);
    }
  }
  o->validate();
}

// "M objects x V views", or with per-source counts "M objects, T views (NAME: K x V, ...)".
template <typename Options>
std::string objects_and_views(const Options& o) {
  std::ostringstream os;
  if (o.object_views.empty()) {
    os << o.mesh_paths.size() << " objects x " << o.views_per_object << " views";
    return os.str();
  }
  std::int64_t total = 0;
  for (const auto v : o.object_views) total += v;
  os << o.mesh_paths.size() << " objects, " << total << " views (";
  for (size_t i = 0; i < o.object_views.size();) {
    size_t k = i;
    while (k < o.object_views.size() && o.mesh_sources[k] == o.mesh_sources[i] &&
           o.object_views[k] == o.object_views[i])
      ++k;
    os << (i ? ", " : "") << o.mesh_sources[i] << ": " << k - i << " x " << o.object_views[i];
    i = k;
  }
  os << ")";
  return os.str();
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
  cmd->add_option("--shard", args->shard,
                  "Make only shard I of N (I/N: contiguous ranges of the views) into OUT.shard-I-of-N.h5; join the "
                  "shards with `voxgrasp datagen merge`");
  cmd->add_flag("--mpi", args->mpi,
                "Under mpirun/srun: rank r of n makes shard r/n, then rank 0 merges the shards into OUT");
  return cmd;
}

// ---- reconstruction ---------------------------------------------------------------------------

std::string run_reconstruction(const DataJobArgs& args, const JobPart& part) {
  Config cfg = load_config(args.config);
  ReconstructionJobOptions o;
  const JobObjects objects = read_job_objects(cfg, "runs/datagen/reconstruction.h5", &o);
  o.views_per_object = cfg.get<int>("views_per_object", 10);
  read_job_pipeline(cfg, args, &o);
  if (finish_config(args.config, cfg)) return "";
  o.config_yaml = cfg.dump_effective();
  resolve_job_output(objects, args, &o);
  const std::string out = apply_part(part, &o);
  std::printf("datagen reconstruction: %s -> %s\n", objects_and_views(o).c_str(), o.out_path.c_str());
  std::fflush(stdout);
  const ReconstructionJobSummary s = run_reconstruction_job(o);
  std::printf("%s\n", s.str().c_str());
  if (s.skipped > 0) std::printf("first skipped view: %s\n", s.first_skip_reason.c_str());
  std::fflush(stdout);
  return out;
}

void add_reconstruction(CLI::App* datagen) {
  auto args = std::make_shared<DataJobArgs>();
  auto* cmd = add_job_subcommand(
      datagen, "reconstruction", "Partial-view / full-mesh voxel pairs for the autoencoder (reconstruction.h5)",
      "configs/datagen/reconstruction.yaml", "Stop after writing this many new rows (resume later)", args.get());
  cmd->callback([args] {
    run_data_command("datagen reconstruction", *args,
                     [&](const JobPart& part) { return run_reconstruction(*args, part); });
  });
}

// ---- grasps (data/datagen/datagen_grasps.h) -------------------------------------------------------------

// `proposals:` of a grasp job: grasps planned on a models folder besides the heuristic's
// (plan/planned_proposals.h).
struct ProposalSettings {
  std::string models;  // "" = none
  PriorKind prior = PriorKind::kMdn;
  int per_view = 0;
  bool training_objects_only = true;  // objects: training (the classifier's train split) | all
  PlannerOptions planner;
};

ProposalSettings read_proposal_settings(Config& cfg, int grasps_per_view) {
  ProposalSettings p;
  p.models = cfg.get<std::string>("proposals.models", "");
  const std::string prior = cfg.get<std::string>("proposals.prior", "mdn");
  VG_CHECK(prior == "uniform" || prior == "gmm" || prior == "mdn",
           cfg.source() << ": proposals.prior must be uniform, gmm or mdn (got '" << prior << "')");
  p.prior = prior_kind_from_string(prior);
  p.per_view = cfg.get<int>("proposals.per_view", 0);
  const std::string objects = cfg.get<std::string>("proposals.objects", "training");
  VG_CHECK(objects == "training" || objects == "all",
           cfg.source() << ": proposals.objects must be training or all (got '" << objects << "')");
  p.training_objects_only = objects == "training";
  p.planner = read_planner_options(cfg, "proposals.plan");
  std::string why;
  VG_CHECK(p.planner.IsValid(&why), cfg.source() << ": proposals.plan: " << why);
  VG_CHECK(p.per_view >= 0 && p.per_view <= grasps_per_view,
           cfg.source() << ": proposals.per_view must be in [0, " << grasps_per_view << "] (got " << p.per_view << ")");
  VG_CHECK(p.per_view == 0 || !p.models.empty(),
           cfg.source() << ": proposals.per_view is " << p.per_view << " but proposals.models names no models folder");
  return p;
}

// What a resume must find unchanged (GraspJobOptions::proposals_yaml): the models folder, the
// SHA-256 of the model files the planner reads (classifier.h5, an ensemble's classifier_K.h5, the
// prior's file), the prior, per_view and objects.
std::string proposals_yaml(const ProposalSettings& p) {
  std::ostringstream os;
  os << "models: " << fs::absolute(p.models).lexically_normal().string() << "\nprior: " << prior_kind_name(p.prior)
     << "\nper_view: " << p.per_view << "\nobjects: " << (p.training_objects_only ? "training" : "all") << "\nplan:\n";
  std::istringstream plan(planner_options_yaml(p.planner));
  for (std::string line; std::getline(plan, line);) os << "  " << line << "\n";
  os << "sha256:\n";
  std::vector<std::string> files = {"classifier.h5"};
  for (const std::string& member : ensemble_member_files(p.models))
    files.push_back(fs::path(member).filename().string());
  if (p.prior != PriorKind::kUniform) files.push_back(std::string(prior_kind_name(p.prior)) + ".h5");
  for (const std::string& f : files) {
    const fs::path path = fs::path(p.models) / f;
    os << "  " << f << ": " << (fs::is_regular_file(path) ? sha256_file_hex(path.string()) : "missing") << "\n";
  }
  return os.str();
}

// The proposer of `p` on the job's objects (once their paths are known), one set of models per
// thread loaded here; returns the line that says so ("" without proposals).
std::string set_proposer(const ProposalSettings& p, std::shared_ptr<const HandModel> hand, GraspJobOptions* o) {
  if (p.per_view == 0) return "";
  VG_CHECK(fs::is_directory(p.models), "datagen grasps: proposals.models " << p.models << " is not a folder");
  std::ostringstream line;
  line << "datagen grasps: proposals: " << p.per_view << " per view from " << p.models << " ("
       << prior_kind_name(p.prior) << " prior) on ";
  if (p.training_objects_only) {
    std::vector<double> scales = o->mesh_scales;
    if (scales.empty()) scales.assign(o->mesh_paths.size(), o->mesh_scale);
    o->proposal_objects = classifier_train_objects(o->mesh_paths, scales, p.models, "datagen grasps: proposals");
    const long long marked = std::count(o->proposal_objects.begin(), o->proposal_objects.end(), 1);
    VG_CHECK(marked > 0, "datagen grasps: proposals.objects is training, but none of the "
                             << o->mesh_paths.size() << " objects is in the train split of the classifier in "
                             << p.models << " (same SHA-256 and scale); use proposals.objects: all to plan on them");
    line << marked << " of " << o->mesh_paths.size() << " objects, the classifier's training objects";
  } else {
    line << "every object";
  }
  o->proposer = std::make_shared<PlannedProposals>(hand, p.models, p.prior, o->planner, p.planner, o->threads);
  o->proposals_per_view = p.per_view;
  o->proposals_yaml = proposals_yaml(p);
  return line.str();
}

std::string run_grasps(const DataJobArgs& args, const JobPart& part) {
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
  const ProposalSettings proposals = read_proposal_settings(cfg, o.grasps_per_view);
  read_job_pipeline(cfg, args, &o);
  if (finish_config(args.config, cfg)) return "";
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
  const std::string proposals_line = set_proposer(proposals, hand, &o);
  if (o.judge == JudgeChoice::kMujoco)
    o.physics_cache = (std::filesystem::path(o.out_path).parent_path() / "physics_cache").string();
  const std::string out = apply_part(part, &o);
  if (o.progress && !proposals_line.empty()) std::fprintf(o.progress, "%s\n", proposals_line.c_str());
  std::printf("datagen grasps: %s x %d grasps -> %s\n", objects_and_views(o).c_str(), o.grasps_per_view,
              o.out_path.c_str());
  std::fflush(stdout);
  const GraspJobSummary s = run_grasp_job(o);
  std::printf("%s\n", s.str().c_str());
  if (s.skipped > 0) std::printf("first skipped view: %s\n", s.first_skip_reason.c_str());
  std::fflush(stdout);
  return out;
}

void add_grasps(CLI::App* datagen) {
  auto args = std::make_shared<DataJobArgs>();
  auto* cmd = add_job_subcommand(datagen, "grasps", "Heuristic grasps labelled by the simulator (grasps.h5)",
                                 "configs/datagen/grasps.yaml", "Stop after writing this many new views (resume later)",
                                 args.get());
  cmd->callback([args] {
    run_data_command("datagen grasps", *args, [&](const JobPart& part) { return run_grasps(*args, part); });
  });
}

// ---- merge (data/datagen/shard_merge.h) -------------------------------------------------------

struct MergeArgs {
  std::string out;
  std::vector<std::string> shards;
};

void add_merge(CLI::App* datagen) {
  auto args = std::make_shared<MergeArgs>();
  auto* cmd = datagen->add_subcommand(
      "merge", "Join the shards of a datagen job (--shard / --mpi) into the file one process would have written");
  cmd->add_option("--out,-o", args->out, "The job's output file (the shards are OUT.shard-I-of-N.h5)")->required();
  cmd->add_option("shards", args->shards, "Shard files (default: every OUT.shard-*-of-*.h5 beside OUT)");
  cmd->callback([args] {
    const std::vector<std::string> shards = args->shards.empty() ? find_shard_files(args->out) : args->shards;
    std::printf("%s\n", merge_shards(shards, args->out).str().c_str());
  });
}

// ---- summary (data/datagen/grasp_set_summary.h) -----------------------------------------------

struct SummaryArgs {
  std::string file;
  bool objects = false;
  double heights = 0.0;  // bin in metres; 0: no height table
};

void add_summary(CLI::App* datagen) {
  auto args = std::make_shared<SummaryArgs>();
  auto* cmd = datagen->add_subcommand(
      "summary", "Count a grasps.h5 by grasp type and outcome, per object source, and with --objects per object");
  cmd->add_option("file", args->file, "The grasp file (grasps.h5)")->required();
  cmd->add_flag("--objects", args->objects, "Also one line per object: its grasps and the share held, per type");
  cmd->add_option("--heights", args->heights,
                  "Also the grasps, share held and share touching nothing per type and perceived height, in bins "
                  "of this many metres (e.g. 0.02)")
      ->check(CLI::PositiveNumber);
  cmd->callback([args] { std::printf("%s", grasp_file_summary(args->file, args->objects, args->heights).c_str()); });
}

}  // namespace

void setup_datagen(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "datagen", "Generate training data (reconstruction, grasps; merge joins shards; summary counts a grasp file)");
  cmd->require_subcommand(1);
  add_reconstruction(cmd);
  add_grasps(cmd);
  add_merge(cmd);
  add_summary(cmd);
}

}  // namespace voxgrasp::tools
