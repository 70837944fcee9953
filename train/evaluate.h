// Evaluation of trained models on held-out data (the test objects of split.yaml, or every row):
//   classifier  — the paper's Table 2 layout: rows Both, Side, Overhead with accuracy,
//                 precision, recall and F1 at threshold 0.5, plus the expected calibration error
//                 and the bins of a reliability diagram;
//   autoencoder — voxel accuracy, precision, recall, F1, IoU of the reconstructions (≥ 0.5);
//   mdn, gmm    — mean negative log-likelihood (nats per grasp) of held-out successful grasps.
// The same functions give the trainers their validation metrics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "data/io/grasp_dataset.h"
#include "nn/gmm.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "nn/voxel_autoencoder.h"
#include "train/metrics.h"

namespace voxgrasp {

// reconstruction.h5 in memory: partial and full grids [rows, G³] uint8, object [rows].
struct ReconstructionSet {
  int grid = 32;
  std::int64_t rows = 0;
  std::vector<std::uint8_t> partial, full;
  std::vector<std::int32_t> object;
};
ReconstructionSet read_reconstruction_set(const std::string& path);

// Rows of `rows` whose label is 1 (the successful grasps priors are fitted to).
std::vector<std::int64_t> positive_rows(const GraspSet& set, const std::vector<std::int64_t>& rows);
// The configurations θ of `rows` as an [n, 14] double matrix.
Eigen::MatrixXd config_matrix(const GraspSet& set, const std::vector<std::int64_t>& rows);

// ---- classifier ----
struct ClassifierScores {
  std::vector<double> probability;  // p(y = 1 | θ, z) per row
  std::vector<std::uint8_t> label;
  std::vector<std::int32_t> type;  // 0 side, 1 overhead
  double mean_loss = 0.0;          // sigmoid cross-entropy
};
// Scores of `rows` of `set` from precomputed encoder features [N, latent] (eval mode, no grad).
ClassifierScores classifier_scores(GraspSuccessNet<float>& net, const GraspSet& set, const Tensor<float>& features,
                                   const std::vector<std::int64_t>& rows, int batch = 256);
// The same for an ensemble on one encoder's features: p = σ(mean of the members' logits), the
// planner's (plan/objective.h); the loss is the cross-entropy of that p.
ClassifierScores classifier_scores(const std::vector<GraspSuccessNet<float>*>& nets, const GraspSet& set,
                                   const Tensor<float>& features, const std::vector<std::int64_t>& rows,
                                   int batch = 256);

struct ClassifierTableRow {
  std::string name;  // "Both", "Side", "Overhead"
  std::int64_t count = 0;
  BinaryMetrics metrics;  // unset when count == 0
};
struct ClassifierEvaluation {
  std::vector<ClassifierTableRow> table;  // Both, Side, Overhead
  Calibration calibration;                // of "Both", top-label confidence, 10 bins
  double mean_loss = 0.0;
  std::string rows_str() const;   // the aligned Both / Side / Overhead rows with their header
  std::string table_str() const;  // rows_str() and the calibration line
};
ClassifierEvaluation summarize_classifier(const ClassifierScores& scores, double threshold = 0.5, int bins = 10);

// ---- autoencoder ----
struct AutoencoderEvaluation {
  double mean_loss = 0.0;  // sigmoid cross-entropy per voxel
  VoxelMetrics voxels;
  std::string str() const;
};
AutoencoderEvaluation evaluate_autoencoder(VoxelAutoencoder<float>& ae, const ReconstructionSet& set,
                                           const std::vector<std::int64_t>& rows, int batch = 16);

// ---- priors ----
// Mean −log p(θ | z) over `rows` (features [N, latent] of the set's grids).
double mdn_mean_nll(Mdn<float>& mdn, const GraspSet& set, const Tensor<float>& features,
                    const std::vector<std::int64_t>& rows, int batch = 256);
// Mean −log p(θ) over `rows`.
double gmm_mean_nll(const Gmm& gmm, const GraspSet& set, const std::vector<std::int64_t>& rows);
// Mean −log p(θ_r | type_r) of the grasp prior (version 2: each row under its type's mixture).
double gmm_mean_nll(const GraspGmm& gmm, const GraspSet& set, const std::vector<std::int64_t>& rows);
// Throws "<what>: the data holds grasp vector version 1, the model takes version 2; convert the
// file with `voxgrasp upgrade-h5 FILE`" (or, the other way round, asks for retraining) unless the
// versions agree.
void check_grasp_vector_version(int model_version, int data_version, const std::string& what);

}  // namespace voxgrasp
