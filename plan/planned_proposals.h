// The MAP planner as a source of training grasps (data/datagen/grasp_proposer.h): for a view,
// `count` planner starts on a models folder (classifier, and the chosen prior), half of them side
// grasps and half overhead (side takes the odd one), and every start's optimised θ, whether the
// planner would have kept it or not. `voxgrasp datagen grasps` uses it with `proposals:` (tools/
// cmd_datagen.cpp): a second round of data whose attempts lie where the first round's planner goes,
// so the classifier sees the grasps it rates high and that fail, and the successes they find.
//
// Each call takes a set of models from a pool (loaded on first use, one per concurrent caller),
// plans single-threaded, and gives the set back: the proposals depend on the view and the seed
// only.
//
//   auto proposer = std::make_shared<PlannedProposals>(hand, "runs/r/models", PriorKind::kMdn, heuristic, {});
//   std::vector<PlannedGrasp> g = proposer->propose(view, 6, seed);
#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "data/datagen/grasp_proposer.h"
#include "data/hand/hand_model.h"
#include "plan/plan_from_depth.h"
#include "plan/planner.h"

namespace voxgrasp {

class PlannedProposals : public GraspProposer {
 public:
  // Loads one set of models at once, so that a missing or mismatched file is reported here
  // (load_plan_models' errors). `planner`: the planner's settings; its type, starts, seed,
  // replacements and threads are set per call.
  PlannedProposals(std::shared_ptr<const HandModel> hand, std::string models_dir, PriorKind prior,
                   const HeuristicPlannerOptions& heuristic, const PlannerOptions& planner);
  ~PlannedProposals() override;

  std::vector<PlannedGrasp> propose(const View& view, int count, std::uint64_t seed) const override;

 private:
  std::unique_ptr<PlanModels> acquire() const;
  void release(std::unique_ptr<PlanModels> models) const;

  std::shared_ptr<const HandModel> hand_;
  std::string models_dir_;
  PriorKind prior_;
  HeuristicPlannerOptions heuristic_;
  PlannerOptions planner_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<PlanModels>> pool_;
};

}  // namespace voxgrasp
