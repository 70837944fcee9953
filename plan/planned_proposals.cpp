// The planner as a source of training grasps; see planned_proposals.h.
#include "plan/planned_proposals.h"

#include <omp.h>

#include <algorithm>
#include <utility>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {

namespace {

std::mutex& load_mutex() {  // model files are read one at a time, whatever the proposer
  static std::mutex m;
  return m;
}

}  // namespace

class PlannedProposals::Lease {
 public:
  explicit Lease(const PlannedProposals& owner) : owner_(owner), models_(owner.acquire()) {}
  ~Lease() { owner_.release(std::move(models_)); }
  Lease(const Lease&) = delete;
  Lease& operator=(const Lease&) = delete;
  PlanModels* operator->() const { return models_.get(); }

 private:
  const PlannedProposals& owner_;
  std::unique_ptr<PlanModels> models_;
};

PlannedProposals::PlannedProposals(std::shared_ptr<const HandModel> hand, std::string models_dir, PriorKind prior,
                                   const HeuristicPlannerOptions& heuristic, const PlannerOptions& planner, int sets)
    : hand_(std::move(hand)),
      models_dir_(std::move(models_dir)),
      prior_(prior),
      heuristic_(heuristic),
      planner_(planner) {
  VG_CHECK(hand_ != nullptr, "proposals: no hand");
  VG_CHECK(sets >= 0, "proposals: " << sets << " sets of models asked for");
  const int n = sets > 0 ? sets : std::max(1, omp_get_max_threads());
  for (int i = 0; i < n; ++i) release(load());  // their errors now, not in the job's threads
}

PlannedProposals::~PlannedProposals() = default;

std::unique_ptr<PlanModels> PlannedProposals::load() const {
  std::lock_guard<std::mutex> lock(load_mutex());
  return std::make_unique<PlanModels>(load_plan_models(models_dir_, prior_, hand_, heuristic_));
}

std::unique_ptr<PlanModels> PlannedProposals::acquire() const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<PlanModels> m = std::move(pool_.back());
      pool_.pop_back();
      return m;
    }
  }
  return load();
}

void PlannedProposals::release(std::unique_ptr<PlanModels> models) const {
  if (!models) return;
  std::lock_guard<std::mutex> lock(mutex_);
  pool_.push_back(std::move(models));
}

int PlannedProposals::pooled() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return static_cast<int>(pool_.size());
}

std::vector<PlannedGrasp> PlannedProposals::propose(const View& view, int count, std::uint64_t seed) const {
  std::vector<PlannedGrasp> out;
  if (count <= 0 || !view) return out;
  const Lease m(*this);  // back to the pool also when planning throws
  const EncodedObject enc = encode_object(*m->classifier, view.partial, view.perception, planner_.scene, "proposals");
  Rng seeds(seed);
  for (const GraspType type : {GraspType::kSide, GraspType::kOverhead}) {
    const int starts = type == GraspType::kSide ? (count + 1) / 2 : count / 2;
    const std::uint64_t type_seed = seeds.next();  // drawn for both types, whatever the counts
    if (starts == 0) continue;
    PlannerOptions po = planner_;
    po.type = type;
    po.starts = starts;
    po.max_replacements = 0;
    po.seed = type_seed;
    po.threads = 1;
    const PlanSummary s =
        plan_grasp(*hand_, *m->classifier, *m->prior, enc.features, view.perception.size, &enc.scene, po, m->others());
    for (const PlanStart& st : s.starts)
      if (st.theta.size() == hand_->grasp_dims() && st.theta.allFinite()) out.push_back({st.theta, type});
  }
  return out;
}

}  // namespace voxgrasp
