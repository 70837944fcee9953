// The judges' agreement study; see agreement_study.h.
#include "data/datagen/agreement_study.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/parallel.h"
#include "core/progress.h"
#include "core/random.h"
#include "data/datagen/scene_objects.h"
#include "data/datagen/view_pipeline.h"
#include "data/sim/grasp_picture.h"
#include "data/sim/physics_object.h"

namespace voxgrasp {

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr int kQuasiStaticOutcomes = kNumGraspOutcomes;
constexpr int kPhysicsOutcomes = 5;  // PhysicsOutcome

}  // namespace

bool AgreementStudyOptions::IsValid(std::string* why) const {
  std::ostringstream os;
  std::string sub;
  if (mesh_paths.empty()) os << "no objects";
  else if (sources.size() != mesh_paths.size())
    os << "sources has " << sources.size() << " names for " << mesh_paths.size() << " objects";
  else if (!(mesh_scale > 0.0)) os << "mesh scale must be > 0";
  else if (views_per_object < 1 || grasps_per_view < 1) os << "views_per_object and grasps_per_view must be >= 1";
  else if (overhead_fraction > 1.0) os << "overhead_fraction must be <= 1 (got " << overhead_fraction << ")";
  else if (pictures_per_cause < 0) os << "pictures_per_cause must be >= 0";
  else if (!view_options_valid(scene, noise, render, perception, &sub)) os << sub;
  else if (!planner.IsValid(&sub)) os << sub;
  else if (!simulator.IsValid(&sub)) os << sub;
  else if (!physics.IsValid(&sub)) os << sub;
  else if (!decomposition.IsValid(&sub)) os << "decomposition: " << sub;
  if (why) *why = os.str();
  return os.str().empty();
}

void AgreementStudyOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "agreement: " << why);
}

JudgeAgreement AgreementStudy::agreement(const std::string& source, int type) const {
  JudgeAgreement a;
  for (const auto& t : attempts) {
    if (!source.empty() && sources[static_cast<size_t>(t.object)] != source) continue;
    if (type >= 0 && static_cast<int>(t.type) != type) continue;
    a.add(t.quasi_static_held(), t.mujoco_held());
  }
  return a;
}

std::string AgreementStudy::report() const {
  std::ostringstream os;
  const JudgeAgreement all = agreement();
  os << "agreement study: " << attempts.size() << " heuristic attempts on " << objects.size() << " objects, " << views
     << " views (" << skipped_views << " skipped: perception failed) in " << format_duration(seconds) << " (" << threads
     << " threads)\n\n";
  os << "confusion (rows quasi-static, columns MuJoCo):\n"
     << "                     mujoco held  mujoco failed\n"
     << "  quasi-static held  " << std::setw(11) << all.both_held << "  " << std::setw(13) << all.quasi_static_only
     << "\n"
     << "  quasi-static fail  " << std::setw(11) << all.mujoco_only << "  " << std::setw(13) << all.neither << "\n";
  os << "all: " << all.str() << "\n\n";

  std::vector<std::string> names;
  for (const auto& s : sources)
    if (std::find(names.begin(), names.end(), s) == names.end()) names.push_back(s);
  os << std::left << std::setw(14) << "source" << std::setw(10) << "type" << std::right << std::setw(8) << "grasps"
     << std::setw(11) << "agreement" << std::setw(8) << "kappa" << std::setw(10) << "held qs" << std::setw(14)
     << "held mujoco\n";
  for (const std::string& source : names)
    for (int type = -1; type < 2; ++type) {
      const JudgeAgreement a = agreement(source, type);
      if (a.pairs() == 0) continue;
      char line[160];
      std::snprintf(line, sizeof line, "%-14s%-10s%8lld%11.3f%8.3f%10.3f%13.3f\n", source.c_str(),
                    type < 0 ? "both" : grasp_type_name(static_cast<GraspType>(type)),
                    static_cast<long long>(a.pairs()), a.agreement(), a.kappa(), a.quasi_static_rate(),
                    a.mujoco_rate());
      os << line;
    }

  // Outcome pairs.
  std::int64_t pairs[kQuasiStaticOutcomes][kPhysicsOutcomes] = {};
  for (const auto& t : attempts) ++pairs[static_cast<int>(t.quasi_static)][static_cast<int>(t.mujoco)];
  os << "\noutcome pairs (rows quasi-static, columns MuJoCo):\n" << std::left << std::setw(14) << "";
  for (int m = 0; m < kPhysicsOutcomes; ++m)
    os << std::right << std::setw(12) << physics_outcome_name(static_cast<PhysicsOutcome>(m));
  os << "\n";
  for (int q = 0; q < kQuasiStaticOutcomes; ++q) {
    os << std::left << std::setw(14) << grasp_outcome_name(static_cast<GraspOutcome>(q));
    for (int m = 0; m < kPhysicsOutcomes; ++m) os << std::right << std::setw(12) << pairs[q][m];
    os << "\n";
  }
  // Disagreements by cause (the outcome pair), most frequent first.
  std::vector<std::pair<std::int64_t, std::string>> causes;
  for (int q = 0; q < kQuasiStaticOutcomes; ++q)
    for (int m = 0; m < kPhysicsOutcomes; ++m) {
      const bool qs_held = q == static_cast<int>(GraspOutcome::kHeld);
      const bool mj_held = m == static_cast<int>(PhysicsOutcome::kHeld);
      if (qs_held == mj_held || pairs[q][m] == 0) continue;
      causes.emplace_back(pairs[q][m], std::string("quasi-static ") + grasp_outcome_name(static_cast<GraspOutcome>(q)) +
                                           ", MuJoCo " + physics_outcome_name(static_cast<PhysicsOutcome>(m)));
    }
  std::sort(causes.begin(), causes.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  os << "\ndisagreements by cause (" << all.quasi_static_only + all.mujoco_only << "):\n";
  for (const auto& [n, what] : causes) os << "  " << std::setw(6) << n << "  " << what << "\n";
  const double n = std::max<double>(1.0, static_cast<double>(attempts.size()));
  char timing[160];
  std::snprintf(timing, sizeof timing, "\ntime per grasp (one thread): quasi-static %.2f ms, MuJoCo %.2f ms\n",
                1e3 * quasi_static_seconds / n, 1e3 * mujoco_seconds / n);
  os << timing;
  if (skipped_views > 0) os << "first skipped view: " << first_skip_reason << "\n";
  return os.str();
}

void AgreementStudy::write_csv(const std::string& path) const {
  std::ofstream f(path);
  VG_CHECK(f.good(), "agreement: cannot write " << path);
  auto field = [](const std::string& s) {
    std::string o = "\"";
    for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return o + "\"";
  };
  f << "object,source,view,type,quasi_static,mujoco,agree,epsilon,quasi_static_push,push,push_horizontal,drift,"
       "lift,quasi_static_detail,mujoco_detail";
  const long dims = attempts.empty() ? 0 : static_cast<long>(attempts.front().theta.size());
  for (long d = 0; d < dims; ++d) f << ",theta_" << d;
  f << "\n";
  f.precision(9);
  for (const auto& t : attempts) {
    f << field(objects[static_cast<size_t>(t.object)]) << ',' << sources[static_cast<size_t>(t.object)] << ',' << t.view
      << ',' << grasp_type_name(t.type) << ',' << grasp_outcome_name(t.quasi_static) << ','
      << physics_outcome_name(t.mujoco) << ',' << (t.quasi_static_held() == t.mujoco_held() ? 1 : 0) << ',' << t.epsilon
      << ',' << t.quasi_static_push << ',' << t.push << ',' << t.push_horizontal << ',' << t.drift << ',' << t.lift
      << ',' << field(t.quasi_static_detail) << ',' << field(t.mujoco_detail);
    for (int d = 0; d < t.theta.size(); ++d) f << ',' << t.theta[d];
    f << "\n";
  }
  VG_CHECK(f.good(), "agreement: error writing " << path);
}

namespace {

struct ViewAttempts {
  std::vector<AgreementAttempt> attempts;
  bool skipped = false;
  std::string reason;
  double quasi_static_seconds = 0.0, mujoco_seconds = 0.0;
};

ViewAttempts make_view_attempts(const AgreementStudyOptions& o, const SceneObject& obj, const PhysicsScene& physics,
                                const HeuristicPlanner& planner, const GraspSimulator& sim, const PhysicsJudge& judge,
                                std::int64_t g) {
  ViewAttempts out;
  Rng rng = Rng::stream(o.seed, static_cast<std::uint64_t>(g));
  const View view = make_view(obj, o.noise, o.perception, rng);
  if (!view) {
    out.skipped = true;
    out.reason = view.skip_reason;
    return out;
  }
  const Eigen::Isometry3d world_from_object = view.world_from_perceived();
  for (int k = 0; k < o.grasps_per_view; ++k) {
    const int type = o.overhead_fraction < 0 ? -1 : (rng.bernoulli(o.overhead_fraction) ? 1 : 0);
    const PlannedGrasp p = planner.sample(view.perception.size, rng, type);
    const GraspConfig grasp = planner.to_config(p);
    AgreementAttempt a;
    a.object = static_cast<int>(g / o.views_per_object);
    a.view = static_cast<int>(g % o.views_per_object);
    a.type = p.type;
    a.theta = p.theta;
    a.world_from_mesh = view.scene.world_from_object;
    a.world_from_palm = world_from_object * grasp.object_from_palm;
    auto t0 = Clock::now();
    const SimulationResult r = sim.simulate(obj.sim, a.world_from_mesh, a.world_from_palm, grasp.joints);
    out.quasi_static_seconds += seconds_since(t0);
    a.quasi_static = r.outcome;
    a.quasi_static_detail = r.detail;
    a.epsilon = r.epsilon;
    a.quasi_static_push = r.push;
    t0 = Clock::now();
    const PhysicsResult m = judge.judge(physics, a.world_from_mesh, a.world_from_palm, grasp.joints);
    out.mujoco_seconds += seconds_since(t0);
    a.mujoco = m.outcome;
    a.mujoco_detail = m.detail;
    a.push = m.push;
    a.push_horizontal = m.push_horizontal;
    a.drift = m.drift;
    a.lift = m.lift;
    a.mujoco_final_joints = m.final_joints;
    out.attempts.push_back(std::move(a));
  }
  return out;
}

// Pictures of the first `per_cause` disagreements of every outcome pair: the quasi-static
// closing with its contacts, and the hand as MuJoCo closed it.
void write_disagreement_pictures(const AgreementStudyOptions& o, const AgreementStudy& study,
                                 const std::vector<SceneObject>& objects, const HandModel& hand,
                                 const GraspSimulator& sim) {
  std::error_code ec;
  fs::create_directories(o.pictures_dir, ec);
  VG_CHECK(fs::is_directory(o.pictures_dir), "agreement: cannot create " << o.pictures_dir);
  std::map<std::pair<int, int>, int> written;
  for (const auto& t : study.attempts) {
    if (t.quasi_static_held() == t.mujoco_held()) continue;
    int& n = written[{static_cast<int>(t.quasi_static), static_cast<int>(t.mujoco)}];
    if (n >= o.pictures_per_cause) continue;
    ++n;
    const SceneObject& obj = objects[static_cast<size_t>(t.object)];
    const GraspConfig grasp = grasp_from_vector(hand, t.theta, t.type);
    const SimulationResult r = sim.simulate(obj.sim, t.world_from_mesh, t.world_from_palm, grasp.joints);
    const std::string stem = std::string("qs_") + grasp_outcome_name(t.quasi_static) + "_mujoco_" +
                             physics_outcome_name(t.mujoco) + "_" + std::to_string(n);
    const std::string label = study.objects[static_cast<size_t>(t.object)] + " view " + std::to_string(t.view) + ", " +
                              grasp_type_name(t.type) + ": ";
    GraspPictureOptions po;
    po.title = label + "quasi-static " + grasp_outcome_name(t.quasi_static) + " (" + t.quasi_static_detail + ")";
    write_grasp_png((fs::path(o.pictures_dir) / (stem + "_quasi_static.png")).string(), hand, obj.mesh,
                    t.world_from_mesh, t.world_from_palm, r.preshape_joints, r.final_joints, r.contacts, po);
    po.title = label + "MuJoCo " + physics_outcome_name(t.mujoco) + " (" + t.mujoco_detail + ")";
    write_grasp_png((fs::path(o.pictures_dir) / (stem + "_mujoco.png")).string(), hand, obj.mesh, t.world_from_mesh,
                    t.world_from_palm, r.preshape_joints, t.mujoco_final_joints, {}, po);
  }
}

}  // namespace

AgreementStudy run_agreement_study(const AgreementStudyOptions& o) {
  o.validate();
  const auto t_start = Clock::now();
  auto hand = HandModel::load(o.hand_yaml);
  HeuristicPlanner planner(hand, o.planner);
  GraspSimulator sim(hand, o.simulator);
  PhysicsJudge judge(hand, o.physics);
  const int threads = o.threads > 0 ? o.threads : omp_get_max_threads();

  AgreementStudy study;
  study.threads = threads;
  study.sources = o.sources;
  for (const auto& p : o.mesh_paths) study.objects.push_back(fs::path(p).stem().string());
  const std::vector<SceneObject> objects =
      load_scene_objects(o.mesh_paths, {o.mesh_scale}, o.render, o.scene, /*with_sim=*/true, 0, threads, "agreement");
  const int num_objects = static_cast<int>(objects.size());
  std::vector<std::shared_ptr<const PhysicsScene>> physics(objects.size());
  ParallelErrors load_errors(objects.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (int i = 0; i < num_objects; ++i)
    load_errors.run(
        static_cast<size_t>(i),
        [&] {
          const PhysicsObject body =
              make_physics_object(objects[static_cast<size_t>(i)].mesh, o.decomposition, o.physics_cache);
          if (!body.warning.empty()) std::fprintf(stderr, "agreement: warning: %s\n", body.warning.c_str());
          physics[static_cast<size_t>(i)] = judge.prepare(body);
        },
        [&] { return "object " + o.mesh_paths[static_cast<size_t>(i)] + ": "; });
  load_errors.throw_first("agreement: ");

  const std::int64_t items = static_cast<std::int64_t>(num_objects) * o.views_per_object;
  std::vector<ViewAttempts> per_view(static_cast<size_t>(items));
  ParallelErrors errors(static_cast<size_t>(items));
  std::unique_ptr<Progress> progress;
  if (o.progress) progress = std::make_unique<Progress>("agreement", items, o.progress);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads)
  for (std::int64_t g = 0; g < items; ++g) {
    const size_t object = static_cast<size_t>(g / o.views_per_object);
    errors.run(static_cast<size_t>(g), [&] {
      per_view[static_cast<size_t>(g)] =
          make_view_attempts(o, objects[object], *physics[object], planner, sim, judge, g);
    });
    if (progress) progress->advance();
  }
  errors.throw_first("agreement: ");
  if (progress) progress->finish();
  study.views = items;
  for (auto& v : per_view) {
    if (v.skipped) {
      if (study.skipped_views++ == 0) study.first_skip_reason = v.reason;
      continue;
    }
    study.quasi_static_seconds += v.quasi_static_seconds;
    study.mujoco_seconds += v.mujoco_seconds;
    for (auto& a : v.attempts) study.attempts.push_back(std::move(a));
  }
  if (!o.pictures_dir.empty() && o.pictures_per_cause > 0) write_disagreement_pictures(o, study, objects, *hand, sim);
  study.seconds = seconds_since(t_start);
  return study;
}

}  // namespace voxgrasp
