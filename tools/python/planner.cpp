// The Python module's planner; see planner.h.
#include "tools/python/planner.h"

#include <chrono>
#include <filesystem>

#include "core/error.h"
#include "data/hand/grasp_config.h"
#include "tools/config.h"
#include "tools/data_config.h"
#include "tools/plan_config.h"
#include "tools/python/arrays.h"

namespace voxgrasp::python {

namespace {

double monotonic_seconds() {  // std::chrono::steady_clock is CLOCK_MONOTONIC, as time.monotonic()
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

tools::Config settings_config(const std::vector<std::string>& settings) {
  tools::Config cfg;
  for (const std::string& s : settings) cfg.apply_override(s);
  return cfg;
}

}  // namespace

Perception perceive_depth(const py::array& depth, const Camera& camera, const std::vector<std::string>& settings) {
  tools::Config cfg = settings_config(settings);
  PlanFromDepthOptions options;
  options.perception = tools::read_perception_options(cfg);
  options.objects = tools::read_scene_perception_options(cfg, options.perception);
  cfg.check_all_used();
  const DepthInput image = depth_from_array(depth, camera.intrinsics, "perceive");
  Perception p;
  p.camera = camera;
  py::gil_scoped_release nogil;
  const auto t0 = std::chrono::steady_clock::now();
  p.voxels = perceive_object(image.view, camera, options, &p.result);  // what plan() perceives
  p.result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return p;
}

Planner::Planner(const std::string& models_dir, const std::string& hand_yaml, const std::vector<std::string>& settings)
    : models_dir_(models_dir), hand_yaml_(hand_yaml) {
  // The settings as `voxgrasp plan` reads them (tools/cmd_plan.cpp).
  tools::Config cfg = settings_config(settings);
  options_.planner = tools::read_planner_options(cfg);
  options_.perception = tools::read_perception_options(cfg);
  options_.objects = tools::read_scene_perception_options(cfg, options_.perception);
  const long long seed = cfg.get<long long>("plan.seed", 0);
  VG_CHECK(seed >= 0, "Planner: seed must be >= 0 (got " << seed << ")");
  options_.planner.seed = static_cast<std::uint64_t>(seed);
  cfg.check_all_used();
  std::string why;
  VG_CHECK(options_.IsValid(&why), "Planner: " << why);

  hand_ = HandModel::load(hand_yaml);
  heuristic_ = load_heuristic_planner_options(hand_yaml, *hand_);
  // The classifier once; the priors whose files are there now, the others on first use.
  PlanModels models = load_plan_models(models_dir, PriorKind::kUniform, hand_, heuristic_);
  classifier_ = std::move(models.classifier);
  ensemble_ = std::move(models.ensemble);
  priors_[PriorKind::kUniform].prior = std::move(models.prior);
  for (const PriorKind kind : {PriorKind::kMdn, PriorKind::kGmm}) {
    const char* file = kind == PriorKind::kMdn ? "mdn.h5" : "gmm.h5";
    if (std::filesystem::is_regular_file(std::filesystem::path(models_dir) / file)) prior(kind);
  }
}

GraspPrior<float>& Planner::prior(PriorKind kind) {
  LoadedPrior& p = priors_[kind];
  if (!p.prior) p.prior = load_plan_prior(models_dir_, kind, hand_, heuristic_, {}, &p.mdn);
  return *p.prior;
}

PlanResult Planner::plan(const py::object& depth, const Camera& camera, const std::string& prior_name,
                         const std::string& grasp_type, const Perception* object) {
  PlanFromDepthOptions options = options_;
  options.planner.type = grasp_type_from_string(grasp_type, "plan: grasp_type is");
  const PriorKind kind = prior_kind_from_string(prior_name);
  DepthInput image;
  if (!object) {
    if (depth.is_none()) throw py::value_error("plan: give a depth image, or object= from voxgrasp.perceive");
    if (!py::isinstance<py::array>(depth))
      throw py::type_error("plan: depth must be a numpy array (uint16 millimetres or float32 metres)");
    image = depth_from_array(depth.cast<py::array>(), camera.intrinsics, "plan");
  }
  PlanResult r;
  r.hand = hand_;
  r.camera = camera;
  r.prior = kind;
  {
    py::gil_scoped_release nogil;
    std::lock_guard<std::mutex> lock(mutex_);
    GraspPrior<float>& chosen = prior(kind);
    std::vector<GraspSuccessNet<float>*> others;  // the ensemble's further members
    for (const auto& n : ensemble_) others.push_back(n.get());
    r.call_started = monotonic_seconds();
    if (object) {
      r.plan = plan_perceived(object->result, object->voxels, camera, *hand_, *classifier_, chosen, options, others);
    } else {
      r.plan = plan_from_depth(image.view, camera, *hand_, *classifier_, chosen, options, others);
    }
    r.call_finished = monotonic_seconds();
    r.call_seconds = r.call_finished - r.call_started;
  }
  const PlanSummary& s = r.plan.summary;
  VG_CHECK(s.status != PlanStatus::kFailed, "plan: " << s.str());
  r.theta = grasp_to_vector(*hand_, grasp_from_vector(*hand_, s.theta, s.type));
  return r;
}

}  // namespace voxgrasp::python
