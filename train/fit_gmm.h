// The GMM grasp prior p(θ | type): EM on the configurations of the training objects' successful
// grasps (2 components, full covariance in the paper; from grasp vector version 2 on, a mixture per
// grasp type), scored on the validation objects' ones.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/io/grasp_dataset.h"
#include "nn/gmm.h"

namespace voxgrasp {

struct GraspGmmFit {
  GraspGmm gmm;                          // version 2: one mixture per grasp type
  std::vector<GmmFitSummary> summaries;  // one per mixture (side, overhead)
  double train_nll = 0.0;                // mean −log p(θ), nats per grasp
  double val_nll = 0.0;                  // NaN without validation rows
  std::int64_t train_count = 0, val_count = 0;
  int iterations() const;  // EM iterations, summed over the mixtures
  bool converged() const;  // every mixture converged
  std::string str() const;
};

// Fits set.grasp_vector_version's prior: version 1 one mixture over all training rows; version 2
// one mixture per grasp type on that type's training rows (each with options.components). Throws
// when a mixture has fewer training rows than components.
GraspGmmFit fit_grasp_gmm(const GraspSet& set, const std::vector<std::int64_t>& train_rows,
                          const std::vector<std::int64_t>& val_rows, const GmmOptions& options);

}  // namespace voxgrasp
