// Grasps for a view from somewhere other than the heuristic planner: `datagen grasps`' proposals
// (GraspJobOptions::proposer). The one implementation is the MAP planner on a trained models
// folder (plan/planned_proposals.h), which puts attempts where a planner on those models would go:
// its hard negatives and the successes it finds, labelled by the job's judge like every other row.
//
// The job calls propose() from its OpenMP threads, several at once, for one view each; the result
// may depend only on the view and the seed (the job's output must not depend on the thread count).
#pragma once

#include <cstdint>
#include <vector>

#include "data/datagen/view_pipeline.h"
#include "data/hand/heuristic_planner.h"

namespace voxgrasp {

class GraspProposer {
 public:
  virtual ~GraspProposer() = default;
  // At most `count` grasps (θ in the perceived object frame of `view`, version of the job's hand)
  // for a perceived view; fewer when the source finds fewer. Throws voxgrasp::Error on failure.
  virtual std::vector<PlannedGrasp> propose(const View& view, int count, std::uint64_t seed) const = 0;
};

}  // namespace voxgrasp
