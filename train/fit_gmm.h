// The GMM grasp prior p(θ): EM on the configurations of the training objects' successful grasps
// (2 components, full covariance in the paper), scored on the validation objects' ones.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/io/grasp_dataset.h"
#include "nn/gmm.h"

namespace voxgrasp {

struct GraspGmmFit {
  Gmm gmm;
  GmmFitSummary summary;
  double train_nll = 0.0;  // mean −log p(θ), nats per grasp
  double val_nll = 0.0;    // NaN without validation rows
  std::int64_t train_count = 0, val_count = 0;
  std::string str() const;
};

// Throws when there are fewer training rows than components.
GraspGmmFit fit_grasp_gmm(const GraspSet& set, const std::vector<std::int64_t>& train_rows,
                          const std::vector<std::int64_t>& val_rows, const GmmOptions& options);

}  // namespace voxgrasp
