#include "train/evaluate.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/error.h"
#include "core/ops_loss.h"
#include "core/tape.h"
#include "data/io/reconstruction_dataset.h"
#include "nn/grasp_condition.h"
#include "train/batch.h"

namespace voxgrasp {

ReconstructionSet read_reconstruction_set(const std::string& path) {
  ReconstructionReader reader(path);
  ReconstructionSet s;
  s.grid = 32;
  s.rows = reader.size();
  std::vector<float> size;
  reader.read_batch(0, s.rows, &s.partial, &s.full, &size, &s.object);
  return s;
}

std::vector<std::int64_t> positive_rows(const GraspSet& set, const std::vector<std::int64_t>& rows) {
  std::vector<std::int64_t> out;
  for (auto r : rows)
    if (set.label[static_cast<size_t>(r)]) out.push_back(r);
  return out;
}

Eigen::MatrixXd config_matrix(const GraspSet& set, const std::vector<std::int64_t>& rows) {
  Eigen::MatrixXd x(static_cast<Index>(rows.size()), kGraspConfigDim);
  for (size_t i = 0; i < rows.size(); ++i)
    for (int d = 0; d < kGraspConfigDim; ++d)
      x(static_cast<Index>(i), d) = set.config[static_cast<size_t>(rows[i] * kGraspConfigDim + d)];
  return x;
}

ClassifierScores classifier_scores(GraspSuccessNet<float>& net, const GraspSet& set, const Tensor<float>& features,
                                   const std::vector<std::int64_t>& rows, int batch) {
  return classifier_scores(std::vector<GraspSuccessNet<float>*>{&net}, set, features, rows, batch);
}

ClassifierScores classifier_scores(const std::vector<GraspSuccessNet<float>*>& nets, const GraspSet& set,
                                   const Tensor<float>& features, const std::vector<std::int64_t>& rows, int batch) {
  VG_CHECK(!rows.empty(), "evaluate classifier: no rows to score");
  VG_CHECK(!nets.empty(), "evaluate classifier: no classifier");
  for (GraspSuccessNet<float>* net : nets)
    check_grasp_vector_version(net->config().grasp_vector_version, set.grasp_vector_version, "classifier");
  ClassifierScores s;
  std::vector<bool> was;
  for (GraspSuccessNet<float>* net : nets) {
    was.push_back(net->is_training());
    net->eval();
  }
  Tape<float> tape;
  double loss_sum = 0.0;
  const double members = static_cast<double>(nets.size());
  for (size_t start = 0; start < rows.size(); start += static_cast<size_t>(batch)) {
    const auto b = slice(rows, start, std::min(rows.size(), start + static_cast<size_t>(batch)));
    tape.clear();
    NoGradGuard<float> ng(tape);
    Var<float> f = tape.constant(gather_rows(features, b));
    Var<float> theta = tape.constant(gather_rows(set.config, kGraspConfigDim, b));
    std::vector<double> mean_logit(b.size(), 0.0);
    for (GraspSuccessNet<float>* net : nets) {
      const GraspNetConfig& c = net->config();
      Var<float> logits = net->forward_features(
          f, tape.constant(gather_grasp_condition(set.size, set.type, b, c.size_dim, c.grasp_vector_version)), theta);
      for (size_t i = 0; i < b.size(); ++i) mean_logit[i] += logits.value()[static_cast<Index>(i)] / members;
    }
    Tensor<float> z(Shape{static_cast<Index>(b.size()), 1});
    for (size_t i = 0; i < b.size(); ++i) z[static_cast<Index>(i)] = static_cast<float>(mean_logit[i]);
    Var<float> loss = nets[0]->loss(tape.constant(z), tape.constant(gather_labels(set.label, b)));
    loss_sum += static_cast<double>(loss.item()) * static_cast<double>(b.size());
    for (size_t i = 0; i < b.size(); ++i) {
      s.probability.push_back(1.0 / (1.0 + std::exp(-static_cast<double>(z[static_cast<Index>(i)]))));
      s.label.push_back(set.label[static_cast<size_t>(b[i])]);
      s.type.push_back(set.type[static_cast<size_t>(b[i])]);
    }
  }
  for (size_t k = 0; k < nets.size(); ++k) nets[k]->train(was[k]);
  s.mean_loss = loss_sum / static_cast<double>(rows.size());
  return s;
}

ClassifierEvaluation summarize_classifier(const ClassifierScores& s, double threshold, int bins) {
  ClassifierEvaluation e;
  e.mean_loss = s.mean_loss;
  const char* names[] = {"Both", "Side", "Overhead"};
  for (int which = -1; which <= 1; ++which) {
    BinaryCounts c;
    for (size_t i = 0; i < s.probability.size(); ++i)
      if (which < 0 || s.type[i] == which) c.add(s.probability[i] >= threshold, s.label[i] != 0);
    ClassifierTableRow row;
    row.name = names[which + 1];
    row.count = c.total();
    if (row.count > 0) row.metrics = binary_metrics(c);
    e.table.push_back(row);
  }
  e.calibration = calibration(s.probability, s.label, bins, CalibrationMode::kConfidence);
  return e;
}

std::string ClassifierEvaluation::rows_str() const {
  std::ostringstream os;
  char line[160];
  std::snprintf(line, sizeof line, "%-9s %8s %9s %10s %7s %7s\n", "", "count", "accuracy", "precision", "recall", "F1");
  os << line;
  for (const auto& r : table) {
    if (r.count == 0) {
      std::snprintf(line, sizeof line, "%-9s %8lld %9s %10s %7s %7s\n", r.name.c_str(), 0LL, "-", "-", "-", "-");
    } else {
      std::snprintf(line, sizeof line, "%-9s %8lld %9.3f %10.3f %7.3f %7.3f\n", r.name.c_str(),
                    static_cast<long long>(r.count), r.metrics.accuracy, r.metrics.precision, r.metrics.recall,
                    r.metrics.f1);
    }
    os << line;
  }
  return os.str();
}

std::string ClassifierEvaluation::table_str() const {
  char line[160];
  std::snprintf(line, sizeof line, "expected calibration error (10 bins): %.4f   mean loss: %.4f\n", calibration.ece,
                mean_loss);
  return rows_str() + line;
}

std::string AutoencoderEvaluation::str() const {
  std::ostringstream os;
  char line[200];
  std::snprintf(line, sizeof line,
                "voxels: accuracy %.4f  precision %.4f  recall %.4f  F1 %.4f  IoU %.4f  (grids %lld, mean "
                "grid IoU %.4f)  mean loss %.4f\n",
                voxels.pooled.accuracy, voxels.pooled.precision, voxels.pooled.recall, voxels.pooled.f1,
                voxels.pooled.iou, static_cast<long long>(voxels.grids), voxels.mean_iou, mean_loss);
  os << line;
  return os.str();
}

AutoencoderEvaluation evaluate_autoencoder(VoxelAutoencoder<float>& ae, const ReconstructionSet& set,
                                           const std::vector<std::int64_t>& rows, int batch) {
  VG_CHECK(!rows.empty(), "evaluate autoencoder: no rows to score");
  const bool was = ae.is_training();
  ae.eval();
  Tape<float> tape;
  const Index cells = static_cast<Index>(set.grid) * set.grid * set.grid;
  std::vector<BinaryCounts> per_grid;
  double loss_sum = 0.0;
  for (size_t start = 0; start < rows.size(); start += static_cast<size_t>(batch)) {
    const auto b = slice(rows, start, std::min(rows.size(), start + static_cast<size_t>(batch)));
    tape.clear();
    NoGradGuard<float> ng(tape);
    Var<float> target = tape.constant(gather_grids(set.full, set.grid, b));
    Var<float> logits = ae.forward(tape.constant(gather_grids(set.partial, set.grid, b)));
    Var<float> loss = sigmoid_cross_entropy(logits, target, Reduction::Mean, ae.config().pos_weight);
    loss_sum += static_cast<double>(loss.item()) * static_cast<double>(b.size());
    const Tensor<float>& z = logits.value();
    const Tensor<float>& t = target.value();
    for (size_t i = 0; i < b.size(); ++i) {
      BinaryCounts c;
      for (Index k = static_cast<Index>(i) * cells; k < static_cast<Index>(i + 1) * cells; ++k)
        c.add(z[k] >= 0.0f, t[k] > 0.5f);  // logit >= 0 <=> probability >= 0.5
      per_grid.push_back(c);
    }
  }
  ae.train(was);
  AutoencoderEvaluation e;
  e.mean_loss = loss_sum / static_cast<double>(rows.size());
  e.voxels = metrics_detail::finish_voxel_metrics(per_grid);
  return e;
}

double mdn_mean_nll(Mdn<float>& mdn, const GraspSet& set, const Tensor<float>& features,
                    const std::vector<std::int64_t>& rows, int batch) {
  VG_CHECK(!rows.empty(), "evaluate mdn: no (successful) grasps to score");
  check_grasp_vector_version(mdn.config().grasp_vector_version, set.grasp_vector_version, "mdn");
  const bool was = mdn.is_training();
  mdn.eval();
  Tape<float> tape;
  double sum = 0.0;
  for (size_t start = 0; start < rows.size(); start += static_cast<size_t>(batch)) {
    const auto b = slice(rows, start, std::min(rows.size(), start + static_cast<size_t>(batch)));
    tape.clear();
    NoGradGuard<float> ng(tape);
    MdnOutput<float> out =
        mdn.forward_features(tape.constant(gather_rows(features, b)),
                             tape.constant(gather_grasp_condition(set.size, set.type, b, mdn.config().size_dim,
                                                                  mdn.config().grasp_vector_version)));
    Var<float> nll = mdn.nll(out, tape.constant(gather_rows(set.config, kGraspConfigDim, b)));
    sum += static_cast<double>(nll.item()) * static_cast<double>(b.size());
  }
  mdn.train(was);
  return sum / static_cast<double>(rows.size());
}

double gmm_mean_nll(const Gmm& gmm, const GraspSet& set, const std::vector<std::int64_t>& rows) {
  VG_CHECK(!rows.empty(), "evaluate gmm: no (successful) grasps to score");
  return -gmm.mean_log_likelihood(config_matrix(set, rows));
}

double gmm_mean_nll(const GraspGmm& gmm, const GraspSet& set, const std::vector<std::int64_t>& rows) {
  VG_CHECK(!rows.empty(), "evaluate gmm: no (successful) grasps to score");
  check_grasp_vector_version(gmm.grasp_vector_version, set.grasp_vector_version, "gmm");
  if (gmm.grasp_vector_version < 2) return gmm_mean_nll(gmm.for_type(0), set, rows);  // one mixture for both
  double sum = 0.0;
  for (int t = 0; t < 2; ++t) {
    std::vector<std::int64_t> of_type;
    for (std::int64_t r : rows)
      if (set.type[static_cast<size_t>(r)] == t) of_type.push_back(r);
    if (!of_type.empty()) sum -= gmm.for_type(t).log_density(config_matrix(set, of_type)).sum();
  }
  return sum / static_cast<double>(rows.size());
}

void check_grasp_vector_version(int model_version, int data_version, const std::string& what) {
  if (model_version == data_version) return;
  if (data_version < model_version) {
    VG_FAIL(what << ": the data holds grasp vector version " << data_version << ", the model takes version "
                 << model_version << "; convert the file with `voxgrasp upgrade-h5 FILE`");
  }
  VG_FAIL(what << ": the model takes grasp vector version " << model_version << ", the data holds version "
               << data_version << "; retrain the model on this data");
}

}  // namespace voxgrasp
