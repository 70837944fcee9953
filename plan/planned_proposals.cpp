// The planner as a source of training grasps; see planned_proposals.h.
#include "plan/planned_proposals.h"

#include <utility>

#include "core/error.h"
#include "core/random.h"

namespace voxgrasp {

PlannedProposals::PlannedProposals(std::shared_ptr<const HandModel> hand, std::string models_dir, PriorKind prior,
                                   const HeuristicPlannerOptions& heuristic, const PlannerOptions& planner)
    : hand_(std::move(hand)),
      models_dir_(std::move(models_dir)),
      prior_(prior),
      heuristic_(heuristic),
      planner_(planner) {
  VG_CHECK(hand_ != nullptr, "proposals: no hand");
  release(acquire());  // the first set: its errors now, not in the job's threads
}

PlannedProposals::~PlannedProposals() = default;

std::unique_ptr<PlanModels> PlannedProposals::acquire() const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!pool_.empty()) {
      std::unique_ptr<PlanModels> m = std::move(pool_.back());
      pool_.pop_back();
      return m;
    }
  }
  return std::make_unique<PlanModels>(load_plan_models(models_dir_, prior_, hand_, heuristic_));
}

void PlannedProposals::release(std::unique_ptr<PlanModels> models) const {
  std::lock_guard<std::mutex> lock(mutex_);
  pool_.push_back(std::move(models));
}

std::vector<PlannedGrasp> PlannedProposals::propose(const View& view, int count, std::uint64_t seed) const {
  std::vector<PlannedGrasp> out;
  if (count <= 0 || !view) return out;
  std::unique_ptr<PlanModels> m = acquire();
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
  release(std::move(m));
  return out;
}

}  // namespace voxgrasp
