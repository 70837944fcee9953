// The grasp-data job; see datagen_grasps.h.
#include "data/datagen/datagen_grasps.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/datagen/datagen_batches.h"
#include "data/datagen/hand_fit.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/view_pipeline.h"
#include "data/geometry/mesh.h"
#include "data/io/grasp_dataset.h"
#include "data/io/object_identity.h"
#include "data/sim/physics_object.h"

namespace voxgrasp {

bool GraspJobOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  const std::string common = view_job_options_problem(*this);
  if (!common.empty()) os << common;
  else if (grasps_per_view < 1) os << "grasps_per_view must be >= 1 (got " << grasps_per_view << ")";
  else if (overhead_fraction > 1.0) os << "overhead_fraction must be <= 1 (got " << overhead_fraction << ")";
  else if (!planner.IsValid(&sub)) os << sub;
  else if (!simulator.IsValid(&sub)) os << sub;
  else if (judge == JudgeChoice::kBoth)
    os << "simulator.judge both labels nothing: use quasi_static or mujoco (`voxgrasp agreement` compares them)";
  else if (judge == JudgeChoice::kMujoco && !physics.IsValid(&sub)) os << sub;
  else if (judge == JudgeChoice::kMujoco && !decomposition.IsValid(&sub)) os << "decomposition: " << sub;
  else if (proposals_per_view < 0 || proposals_per_view > grasps_per_view)
    os << "proposals.per_view must be in [0, grasps_per_view = " << grasps_per_view << "] (got " << proposals_per_view
       << ")";
  else if (proposals_per_view > 0 && !proposer)
    os << "proposals.per_view is " << proposals_per_view << " but no proposer is given";
  else if (proposals_per_view > 0 && proposals_yaml.empty())
    os << "proposals_yaml is empty: a file with proposals records their settings";
  else if (!proposal_objects.empty() && proposal_objects.size() != mesh_paths.size())
    os << "proposal_objects has " << proposal_objects.size() << " entries for " << mesh_paths.size() << " objects";
  if (why) *why = os.str();
  return os.str().empty();
}

void GraspJobOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "datagen grasps: " << why);
}

std::string GraspJobSummary::str() const {
  std::ostringstream os;
  const bool partial = start_item > first_item || !complete;  // this run made only part of the file
  os << "datagen grasps: " << rows() << " grasps from " << file.scenes << " views (" << file_skipped() << " skipped)";
  if (!partial) os << " in " << format_duration(seconds);
  os << " -> " << out_path;
  if (partial)
    os << "\n  this run: " << written_rows << " grasps from " << written << " views (" << skipped << " skipped) in "
       << format_duration(seconds) << ", views [" << start_item << ", " << start_item + attempted << ") of "
       << total_items << (complete ? " (complete)" : " (incomplete: run again to resume)");
  if (!wide_objects.empty()) {
    os << "\n  skipped " << wide_objects.size() << " object" << (wide_objects.size() == 1 ? "" : "s")
       << " wider than the hand (span " << hand_span << " m):";
    for (const std::string& w : wide_objects) os << " " << std::filesystem::path(w).filename().string();
  }
  if (proposed_rows > 0)
    os << "\n  proposals: " << proposed_rows << " of this run's grasps planned, " << proposed_held << " held ("
       << std::fixed << std::setprecision(1)
       << 100.0 * static_cast<double>(proposed_held) / static_cast<double>(std::max<std::int64_t>(proposed_rows, 1))
       << "%)" << std::defaultfloat;
  if (shard.sharded())
    os << "\n  shard " << shard.str() << ": views [" << first_item << ", " << end_item << ") of " << total_items;
  std::string t = file.table("  ");
  if (!t.empty() && t.back() == '\n') t.pop_back();
  os << "\n" << t;
  return os.str();
}

namespace {

// SimulatorOptions as YAML, in the keys of configs/sim/simulator.yaml (tools/sim_config.cpp).
std::string simulator_yaml(const SimulatorOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "friction: " << o.friction << "\ncone_edges: " << o.cone_edges << "\nmass: " << o.mass
     << "\ndensity: " << o.density << "\ngravity: " << o.gravity << "\nforce_limit: " << o.force_limit
     << "\ndisturbance:\n  lateral: " << o.lateral_disturbance << "\n  torsional: " << o.torsional_disturbance
     << "\nresidual_tolerance: " << o.residual_tolerance << "\ncontact_distance: " << o.contact_distance
     << "\npenetration_tolerance: " << o.penetration_tolerance << "\nclosing_step: " << o.closing_step
     << "\nmax_closing_steps: " << o.max_closing_steps << "\nbisection_steps: " << o.bisection_steps
     << "\npush_distance: " << o.push_distance;
  if (o.squeeze_slip) os << "\nsqueeze_slip: true";  // only when on: files from before it read as they were
  os << "\nlift_solver: " << (o.lift_solver == LiftSolver::kCeres ? "ceres" : "active_set")
     << "\nsolver_iterations: " << o.solver_iterations << "\nquality_directions: " << o.quality_directions << "\n";
  return os.str();
}

// The MuJoCo scenes of the job's objects, each compiled the first time a view of it needs it.
class PhysicsScenes {
 public:
  PhysicsScenes(const GraspJobOptions& o, std::shared_ptr<const HandModel> hand, size_t objects)
      : o_(o), judge_(std::move(hand), o.physics), once_(objects), scenes_(objects) {}
  const PhysicsJudge& judge() const { return judge_; }
  const PhysicsScene& scene(const SceneObject& obj, size_t index) {
    std::call_once(once_[index], [&] {
      scenes_[index] = judge_.prepare(make_physics_object(obj.mesh, o_.decomposition, o_.physics_cache));
    });
    return *scenes_[index];
  }

 private:
  const GraspJobOptions& o_;
  PhysicsJudge judge_;
  std::vector<std::once_flag> once_;
  std::vector<std::shared_ptr<const PhysicsScene>> scenes_;
};

// Which of the job's objects are wider than the hand (data/datagen/hand_fit.h), each decided the
// first time a view of it needs it.
class WideObjects {
 public:
  WideObjects(size_t objects, double span) : span_(span), once_(objects), wide_(objects, 0) {}
  bool wide(const SceneObject& obj, size_t index) {
    std::call_once(once_[index], [&] {
      wide_[index] = narrowest_resting_width(obj.mesh, obj.sampler->resting_poses()) > span_ ? 1 : 0;
    });
    return wide_[index] != 0;
  }
  // The objects found wide so far, in index order (call after the parallel loop).
  std::vector<size_t> found() const {
    std::vector<size_t> out;
    for (size_t i = 0; i < wide_.size(); ++i)
      if (wide_[i]) out.push_back(i);
    return out;
  }

 private:
  double span_;
  std::vector<std::once_flag> once_;
  std::vector<std::uint8_t> wide_;
};

struct ItemRows {
  GraspSet set;
  bool skipped = false;
  std::string reason;
  int proposed = 0, proposed_held = 0;  // rows from the proposer, and of them held
};

// The view's proposals when its object takes them (GraspJobOptions::proposer), drawing their seed
// from `rng`; none otherwise (no draw).
std::vector<PlannedGrasp> view_proposals(const GraspJobOptions& o, const View& view, std::int64_t object_index,
                                         Rng& rng) {
  if (!o.proposer || o.proposals_per_view == 0) return {};
  if (!o.proposal_objects.empty() && !o.proposal_objects[static_cast<size_t>(object_index)]) return {};
  std::vector<PlannedGrasp> out = o.proposer->propose(view, o.proposals_per_view, rng.next());
  if (out.size() > static_cast<size_t>(o.proposals_per_view)) out.resize(static_cast<size_t>(o.proposals_per_view));
  return out;
}

ItemRows make_item(const GraspJobOptions& o, const SceneObject& obj, std::int64_t object_index,
                   const HeuristicPlanner& planner, const GraspSimulator& sim, PhysicsScenes* physics,
                   WideObjects* wide, std::int64_t g) {
  ItemRows out;
  if (wide->wide(obj, static_cast<size_t>(object_index))) {  // no face fits in any resting pose
    out.skipped = true;
    out.reason = "object '" + obj.mesh.name + "' is wider than the hand in every resting pose (span " +
                 std::to_string(planner.span()) + " m)";
    return out;
  }
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(g));
  const View view = make_view(obj, o.noise, o.perception, rng);  // then the preshapes, same stream
  if (!view) {
    out.skipped = true;
    out.reason = view.skip_reason;
    return out;
  }
  const PerceptionResult& perceived = view.perception;
  if (!planner.fits(perceived.size)) {  // this view's box: no face within the hand's span
    std::ostringstream os;
    os << "perceived box " << perceived.size.x() << " x " << perceived.size.y() << " m is wider than the hand's span "
       << planner.span() << " m on both horizontal axes";
    out.skipped = true;
    out.reason = os.str();
    return out;
  }
  const VoxelGrid& grid = view.partial;
  const Eigen::Isometry3d world_from_object = view.world_from_perceived();
  const std::vector<PlannedGrasp> proposals = view_proposals(o, view, object_index, rng);
  const int n = o.grasps_per_view;
  GraspSet& s = out.set;
  s.rows = n;
  s.voxels.reserve(static_cast<size_t>(n) * VoxelGrid::kCells);
  for (int k = 0; k < n; ++k) {
    const bool proposed = k < static_cast<int>(proposals.size());
    PlannedGrasp p;
    if (proposed) {
      p = proposals[static_cast<size_t>(k)];
    } else {
      const int type = o.overhead_fraction < 0 ? -1 : (rng.bernoulli(o.overhead_fraction) ? 1 : 0);
      p = planner.sample(perceived.size, rng, type);
    }
    VG_CHECK(p.theta.size() == static_cast<Eigen::Index>(kGraspConfigDim),
             "datagen grasps: a proposal has " << p.theta.size() << " values, grasps.h5 stores " << kGraspConfigDim);
    const GraspConfig grasp = planner.to_config(p);
    const size_t object = static_cast<size_t>(object_index);
    if (physics) {  // labelled by the MuJoCo physics judge
      const PhysicsResult m = physics->judge().judge(physics->scene(obj, object), view.scene.world_from_object,
                                                     world_from_object * grasp.object_from_palm, grasp.joints);
      s.label.push_back(m ? 1 : 0);
      s.quality.push_back(0.0f);
    } else {
      SimulationResult r = sim.simulate(obj.sim, view.scene.world_from_object, world_from_object, grasp);
      s.label.push_back(r ? 1 : 0);
      s.quality.push_back(r ? static_cast<float>(r.epsilon) : 0.0f);
      s.outcome.push_back(static_cast<std::uint8_t>(r.outcome));
    }
    if (proposed) {
      ++out.proposed;
      out.proposed_held += s.label.back();
    }
    s.voxels.insert(s.voxels.end(), grid.cells.begin(), grid.cells.end());
    for (int c = 0; c < 3; ++c) s.size.push_back(static_cast<float>(perceived.size[c]));
    for (int c = 0; c < p.theta.size(); ++c) s.config.push_back(static_cast<float>(p.theta[c]));
    s.type.push_back(static_cast<std::int32_t>(p.type));
    s.object.push_back(static_cast<std::int32_t>(object));
    s.scene.push_back(g);
  }
  return out;
}

}  // namespace

GraspJobSummary run_grasp_job(const GraspJobOptions& o) {
  o.validate();
  const auto t0 = std::chrono::steady_clock::now();
  auto hand = HandModel::load(o.hand_yaml);
  VG_CHECK(hand->grasp_dims() == kGraspConfigDim, "datagen grasps: hand '"
                                                      << hand->name() << "' has " << hand->grasp_dims()
                                                      << "-D grasps, grasps.h5 stores " << kGraspConfigDim);
  HeuristicPlanner planner(hand, o.planner);
  GraspSimulator sim(hand, o.simulator);
  GraspJobSummary summary;
  summary.out_path = o.out_path;
  const ViewLayout layout(object_view_counts(o));
  summary.total_items = layout.total();
  const ItemRange range = shard_items(summary.total_items, o.shard);
  summary.first_item = range.first;
  summary.end_item = range.end;
  summary.shard = o.shard;

  GraspSetMeta meta;
  meta.shard_index = o.shard.index;
  meta.shard_count = o.shard.count;
  meta.object_names = o.mesh_paths;
  const std::vector<ObjectIdentity> identities = identify_objects(o.mesh_paths, object_scales(o), object_sources(o));
  split_identities(identities, &meta.object_sha256, &meta.object_scale, &meta.object_source);
  meta.seed = o.seed;
  meta.views_per_object = o.views_per_object;
  meta.object_views = o.object_views;
  meta.grasps_per_view = o.grasps_per_view;
  meta.hand = hand->name();
  meta.hand_yaml = o.hand_yaml;
  meta.grasp_vector_version = hand->grasp_vector_version();
  meta.canonical_rotations = canonical_rotations_text(hand->grasp_vector());
  meta.simulator_yaml =
      o.judge == JudgeChoice::kMujoco ? "judge: mujoco\n" + o.physics_yaml : simulator_yaml(o.simulator);
  meta.config_yaml = o.config_yaml;
  meta.proposals_yaml = o.proposer && o.proposals_per_view > 0 ? o.proposals_yaml : "";
  meta.grid = VoxelGrid::kSize;
  meta.with_outcome = o.judge != JudgeChoice::kMujoco;
  std::optional<GraspSetWriter> writer;
  if (o.resume && std::filesystem::exists(o.out_path)) {
    writer.emplace(GraspSetWriter::open_for_append(o.out_path, meta));
    if (writer->remade_rows() > 0 && o.progress)
      std::fprintf(o.progress,
                   "datagen grasps: %lld grasps of %s did not read back whole (the last run was killed while writing "
                   "them); they are made again\n",
                   static_cast<long long>(writer->remade_rows()), o.out_path.c_str());
  } else {
    writer.emplace(GraspSetWriter::create(o.out_path, meta));
  }
  summary.start_item = std::max(range.first, writer->last_scene() + 1);
  write_object_identities(object_identities_path(o.out_path), identities);

  // A view whose perception fails is skipped; any other error is fatal (run_item_batches).
  std::unique_ptr<PhysicsScenes> physics;
  if (o.judge == JudgeChoice::kMujoco) physics = std::make_unique<PhysicsScenes>(o, hand, o.mesh_paths.size());
  WideObjects wide(o.mesh_paths.size(), planner.span());
  const auto make = [&](const SceneObject& object, std::int64_t m, std::int64_t g) {
    return make_item(o, object, m, planner, sim, physics.get(), &wide, g);
  };
  const auto write = [&](const ItemRows& it) {
    writer->append(it.set);
    summary.written_rows += it.set.rows;
    summary.proposed_rows += it.proposed;
    summary.proposed_held += it.proposed_held;
  };
  auto status = [&] {
    std::ostringstream os;
    os << summary.written_rows << " grasps, " << summary.skipped << " skipped";
    return os.str();
  };
  // The objects (with the quasi-static simulator's collision meshes unless MuJoCo labels), 4 views
  // per thread in a batch.
  run_view_job<ItemRows>(ViewJob{"datagen grasps", 4, /*with_sim=*/!physics}, o, layout, &summary, make, write, status);
  summary.complete = summary.start_item + summary.attempted == summary.end_item;
  summary.hand_span = planner.span();
  for (size_t m : wide.found()) summary.wide_objects.push_back(o.mesh_paths[m]);
  writer->add_wide_objects(summary.wide_objects);
  if (summary.complete && o.shard.sharded()) writer->mark_shard_complete();
  writer->close();
  // The whole file, read back: earlier runs' rows count too.
  summary.file = summarize_grasp_set(read_grasp_labels(o.out_path));
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return summary;
}

}  // namespace voxgrasp
