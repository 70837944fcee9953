// Depth image → perception → voxels → encoder → multi-start MAP planning.
#include "plan/plan_from_depth.h"

#include <chrono>
#include <filesystem>
#include <utility>

#include "core/error.h"
#include "data/geometry/voxelize.h"
#include "nn/checkpoint.h"
#include "nn/gmm.h"
#include "nn/model_config.h"

namespace voxgrasp {

namespace {
std::string need_file(const std::string& dir, const std::string& name, const std::string& why) {
  const std::string path = (std::filesystem::path(dir) / name).string();
  VG_CHECK(std::filesystem::is_regular_file(path), "models: " << path << " is missing (" << why << ")");
  return path;
}
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

void check_model_grasp_vector(const std::string& model, int version, const HandModel& hand) {
  VG_CHECK(version == hand.grasp_vector_version(),
           "models: " << model << " takes grasp vector version " << version << ", hand '" << hand.name()
                      << "' uses version " << hand.grasp_vector_version()
                      << " (DESIGN.md); retrain the models on data made with this hand (a version-1 grasp file "
                         "converts with `voxgrasp upgrade-h5 FILE`)");
}

std::vector<GraspSuccessNet<float>*> PlanModels::others() const {
  std::vector<GraspSuccessNet<float>*> out;
  for (const auto& n : ensemble) out.push_back(n.get());
  return out;
}

std::unique_ptr<GraspSuccessNet<float>> load_ensemble_member(const std::string& path, GraspSuccessNet<float>& first,
                                                             const std::string& first_path, const std::string& who) {
  CheckpointInfo info = read_checkpoint_info(path);
  VG_CHECK(info.kind == GraspSuccessNet<float>::kKind,
           who << ": ensemble member " << path << " is a '" << info.kind << "' checkpoint, expected 'classifier'");
  auto net = std::make_unique<GraspSuccessNet<float>>(grasp_net_config_from_checkpoint_yaml(info.config_yaml));
  load_checkpoint(path, GraspSuccessNet<float>::kKind, *net);
  net->eval();
  net->set_requires_grad(false);
  const GraspNetConfig &a = net->config(), &b = first.config();
  VG_CHECK(a.theta_dim == b.theta_dim && a.size_dim == b.size_dim && a.grasp_vector_version == b.grasp_vector_version &&
               a.encoder.latent == b.encoder.latent && a.encoder.grid == b.encoder.grid,
           who << ": ensemble member " << path << " takes other inputs than " << first_path << " (" << a.theta_dim
               << "-D grasps of version " << a.grasp_vector_version << ", latent " << a.encoder.latent << ", condition "
               << a.size_dim << ", grid " << a.encoder.grid << "; there " << b.theta_dim << "-D, version "
               << b.grasp_vector_version << ", latent " << b.encoder.latent << ", condition " << b.size_dim << ", grid "
               << b.encoder.grid << ")");
  VG_CHECK(net->same_encoder(first), who << ": ensemble member " << path << " carries another encoder than "
                                         << first_path << "; train every member on the same autoencoder");
  return net;
}

std::vector<std::string> ensemble_member_files(const std::string& dir) {
  std::vector<std::string> out;
  for (int k = 2;; ++k) {
    const std::string member = (std::filesystem::path(dir) / ("classifier_" + std::to_string(k) + ".h5")).string();
    if (!std::filesystem::exists(member)) break;
    out.push_back(member);
  }
  return out;
}

PlanModels load_plan_models(const std::string& dir, PriorKind prior, std::shared_ptr<const HandModel> hand,
                            const HeuristicPlannerOptions& heuristic, const UniformPriorOptions& uniform) {
  VG_CHECK(std::filesystem::is_directory(dir), "models: folder " << dir << " does not exist");
  PlanModels m;
  const std::string cls = need_file(dir, "classifier.h5", "the grasp success classifier");
  CheckpointInfo info = read_checkpoint_info(cls);
  m.classifier = std::make_unique<GraspSuccessNet<float>>(grasp_net_config_from_checkpoint_yaml(info.config_yaml));
  load_checkpoint(cls, GraspSuccessNet<float>::kKind, *m.classifier);
  m.classifier->eval();
  m.classifier->set_requires_grad(false);
  VG_CHECK(m.classifier->config().theta_dim == hand->grasp_dims(),
           "models: " << cls << " takes " << m.classifier->config().theta_dim << "-D grasps, hand '" << hand->name()
                      << "' has " << hand->grasp_dims());
  check_model_grasp_vector(cls, m.classifier->config().grasp_vector_version, *hand);
  const std::vector<std::string> members = ensemble_member_files(dir);
  for (const std::string& member : members)
    m.ensemble.push_back(load_ensemble_member(member, *m.classifier, cls, "models"));
  const int next = static_cast<int>(members.size()) + 2;  // the first missing member's number
  // A member past a gap would be left out without a word: one error naming both.
  const std::string prefix = "classifier_";
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string stem = entry.path().stem().string();
    if (entry.path().extension() != ".h5" || stem.rfind(prefix, 0) != 0) continue;
    const std::string digits = stem.substr(prefix.size());  // classifier_<N>.h5
    if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos) continue;
    VG_CHECK(std::stoi(digits) < next, "models: " << entry.path().string() << " is an ensemble member after a gap: "
                                                  << "classifier_" << next << ".h5 is missing in " << dir);
  }
  m.prior = load_plan_prior(dir, prior, hand, heuristic, uniform, &m.mdn);
  return m;
}

std::unique_ptr<GraspPrior<float>> load_plan_prior(const std::string& dir, PriorKind prior,
                                                   std::shared_ptr<const HandModel> hand,
                                                   const HeuristicPlannerOptions& heuristic,
                                                   const UniformPriorOptions& uniform,
                                                   std::unique_ptr<Mdn<float>>* mdn) {
  VG_CHECK(std::filesystem::is_directory(dir), "models: folder " << dir << " does not exist");
  mdn->reset();
  switch (prior) {
    case PriorKind::kMdn: {
      const std::string p = need_file(dir, "mdn.h5", "needed for --prior mdn");
      CheckpointInfo mi = read_checkpoint_info(p);
      *mdn = std::make_unique<Mdn<float>>(mdn_config_from_checkpoint_yaml(mi.config_yaml));
      Mdn<float>& net = **mdn;
      load_checkpoint(p, Mdn<float>::kKind, net);
      VG_CHECK(net.config().theta_dim == hand->grasp_dims(), "models: " << p << " is over " << net.config().theta_dim
                                                                        << "-D grasps, expected "
                                                                        << hand->grasp_dims());
      check_model_grasp_vector(p, net.config().grasp_vector_version, *hand);
      return std::make_unique<MdnPrior<float>>(net, hand->palm().normal);
    }
    case PriorKind::kGmm: {
      const std::string p = need_file(dir, "gmm.h5", "needed for --prior gmm");
      GraspGmm gmm = load_grasp_gmm(p);
      VG_CHECK(gmm.dim() == hand->grasp_dims(),
               "models: " << p << " is over " << gmm.dim() << "-D grasps, expected " << hand->grasp_dims());
      check_model_grasp_vector(p, gmm.grasp_vector_version, *hand);
      return std::make_unique<GmmPrior<float>>(std::move(gmm));
    }
    case PriorKind::kUniform: return std::make_unique<UniformPrior<float>>(hand, heuristic, uniform);
  }
  VG_FAIL("models: unknown prior kind");
}

EncodedObject encode_object(GraspSuccessNet<float>& classifier, const VoxelGrid& voxels,
                            const PerceptionResult& perception, const PerceivedSceneOptions& scene,
                            const std::string& who) {
  const auto t0 = std::chrono::steady_clock::now();
  const int g = classifier.config().encoder.grid;
  VG_CHECK(g == VoxelGrid::kSize,
           who << ": the classifier's encoder takes " << g << "³ grids, perception makes " << VoxelGrid::kSize << "³");
  TensorF vox(Shape{1, 1, g, g, g});
  for (int i = 0; i < VoxelGrid::kCells; ++i) vox[i] = static_cast<float>(voxels.cells[static_cast<size_t>(i)]);
  TensorF features;
  {
    TapeF tape;
    features = classifier.encode(tape.constant(vox)).value();
  }
  const double seconds = seconds_since(t0);
  // The table in the object frame, for the collision test against the perceived geometry.
  return EncodedObject{std::move(features),
                       PerceivedScene(voxels, perception.size, perception.table_in_object_frame(), scene), seconds};
}

bool PlanFromDepthOptions::IsValid(std::string* why) const {
  SceneOptions scene = objects;
  scene.perception = perception;
  return scene.IsValid(why) && planner.IsValid(why);
}

VoxelGrid perceive_object(const DepthView& depth, const Camera& camera, const PlanFromDepthOptions& options,
                          PerceptionResult* result) {
  SceneOptions scene_options = options.objects;
  scene_options.perception = options.perception;
  const ScenePerception scene = perceive_scene(depth, camera, scene_options);
  PerceptionResult r = object_perception(scene, choose_object(scene, options.object), scene_options);
  VoxelGrid grid = voxelize_points(object_points_in_object_frame(r), r.size);
  if (result) *result = std::move(r);
  return grid;
}

DepthPlan plan_from_depth(const DepthView& depth, const Camera& camera, const HandModel& hand, PlanModels& models,
                          const PlanFromDepthOptions& options) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  VG_CHECK(models.classifier && models.prior, "plan: models are not loaded");
  return plan_from_depth(depth, camera, hand, *models.classifier, *models.prior, options, models.others());
}

DepthPlan plan_from_depth(const DepthView& depth, const Camera& camera, const HandModel& hand,
                          GraspSuccessNet<float>& classifier, GraspPrior<float>& prior,
                          const PlanFromDepthOptions& options, const std::vector<GraspSuccessNet<float>*>& others) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  const auto t0 = std::chrono::steady_clock::now();
  PerceptionResult perception;
  VoxelGrid voxels = perceive_object(depth, camera, options, &perception);
  const double perception_seconds = seconds_since(t0);
  DepthPlan out =
      plan_perceived(std::move(perception), std::move(voxels), camera, hand, classifier, prior, options, others);
  out.perception_seconds = perception_seconds;  // with the voxelization
  out.total_seconds = seconds_since(t0);
  return out;
}

DepthPlan plan_perceived(PerceptionResult perception, VoxelGrid voxels, const Camera& camera, const HandModel& hand,
                         GraspSuccessNet<float>& classifier, GraspPrior<float>& prior,
                         const PlanFromDepthOptions& options, const std::vector<GraspSuccessNet<float>*>& others) {
  std::string why;
  VG_CHECK(options.IsValid(&why), why);
  const auto t0 = std::chrono::steady_clock::now();
  DepthPlan out;
  out.perception = std::move(perception);
  out.voxels = std::move(voxels);
  out.perception_seconds = out.perception.seconds;

  // The encoder, once, and the perceived scene for the collision test.
  const EncodedObject object = encode_object(classifier, out.voxels, out.perception, options.planner.scene, "plan");
  out.encoder_seconds = object.encoder_seconds;

  out.summary =
      plan_grasp(hand, classifier, prior, object.features, out.perception.size, &object.scene, options.planner, others);
  if (out.summary.status != PlanStatus::kFailed) {
    const GraspConfig grasp = grasp_from_vector(hand, out.summary.theta, options.planner.type);
    out.object_from_palm = grasp.object_from_palm;
    out.joints = grasp.joints;
    out.camera_from_palm = out.perception.camera_from_object * grasp.object_from_palm;
    out.world_from_palm = camera.world_from_camera * out.camera_from_palm;
  }
  out.total_seconds = out.perception_seconds + seconds_since(t0);
  return out;
}

}  // namespace voxgrasp
