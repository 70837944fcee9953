// The MAP planner as a source of training grasps (data/datagen/grasp_proposer.h): for a view,
// `count` planner starts on a models folder (classifier, and the chosen prior), half of them side
// grasps and half overhead (side takes the odd one), and every start's optimised θ, whether the
// planner would have kept it or not. `voxgrasp datagen grasps` uses it with `proposals:` (tools/
// cmd_datagen.cpp): a second round of data whose attempts lie where the first round's planner goes,
// so the classifier sees the grasps it rates high and that fail, and the successes they find.
//
// Each call takes a set of models from a pool, plans single-threaded, and gives the set back: the
// proposals depend on the view and the seed only. The constructor loads one set per thread the
// caller will use (HDF5 is not thread-safe here: core/hdf5_io.h); a caller beyond them loads one
// more, under a lock shared by every proposer.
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
  // Loads `sets` sets of models (0: OpenMP's thread count), so that a missing or mismatched file
  // is reported here (load_plan_models' errors). `planner`: the planner's settings; its type,
  // starts, seed, replacements and threads are set per call.
  PlannedProposals(std::shared_ptr<const HandModel> hand, std::string models_dir, PriorKind prior,
                   const HeuristicPlannerOptions& heuristic, const PlannerOptions& planner, int sets = 1);
  ~PlannedProposals() override;

  std::vector<PlannedGrasp> propose(const View& view, int count, std::uint64_t seed) const override;
  int pooled() const;  // sets of models in the pool now (tests)

 private:
  // A set from the pool (a new one loaded when it is empty) and its return, also when the call
  // throws.
  class Lease;
  std::unique_ptr<PlanModels> acquire() const;
  void release(std::unique_ptr<PlanModels> models) const;
  std::unique_ptr<PlanModels> load() const;

  std::shared_ptr<const HandModel> hand_;
  std::string models_dir_;
  PriorKind prior_;
  HeuristicPlannerOptions heuristic_;
  PlannerOptions planner_;
  mutable std::mutex mutex_;
  mutable std::vector<std::unique_ptr<PlanModels>> pool_;
};

}  // namespace voxgrasp
