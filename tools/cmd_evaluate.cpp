// `voxgrasp evaluate`: scores a trained model on held-out data.
//
//   voxgrasp evaluate --config configs/train/small/classifier.yaml      # the job's final model,
//                                                                        # its test objects
//   voxgrasp evaluate --model models/classifier.h5 --data grasps.h5 [--split split.yaml]
//                     [--part test|val|train|all] [--reliability FILE.png] [--json]
//
// classifier: Table 2 of the paper (rows Both, Side, Overhead; accuracy, precision, recall, F1 at
// 0.5), expected calibration error and a reliability diagram PNG; autoencoder: voxel metrics;
// mdn, gmm: mean negative log-likelihood of the successful grasps.
#include <omp.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/json_text.h"
#include "data/io/grasp_dataset.h"
#include "nn/checkpoint.h"
#include "nn/model_config.h"
#include "plan/plan_from_depth.h"
#include "tools/commands.h"
#include "tools/config.h"
#include "tools/train_settings.h"
#include "tools/training_objects.h"
#include "train/dataset_split.h"
#include "train/evaluate.h"
#include "train/feature_cache.h"
#include "train/plots.h"

namespace voxgrasp::tools {

namespace {

namespace fs = std::filesystem;

struct EvaluateArgs {
  ConfigArgs config;
  std::string model, data, split, part = "test", reliability;
  std::vector<std::string> ensemble;  // further classifiers: the ensemble's mean logit is scored
  bool json = false;
  int batch = 64;
};

std::string jnum(double v) { return json_number(v, 10); }
std::string jstr(const std::string& s) { return json_string(s); }

std::string metrics_json(const BinaryMetrics& m, std::int64_t count) {
  std::ostringstream os;
  os << "{\"count\": " << count;
  if (count > 0)
    os << ", \"accuracy\": " << jnum(m.accuracy) << ", \"precision\": " << jnum(m.precision)
       << ", \"recall\": " << jnum(m.recall) << ", \"f1\": " << jnum(m.f1) << ", \"iou\": " << jnum(m.iou)
       << ", \"positives\": " << m.positives;
  os << "}";
  return os.str();
}

SplitPart parse_part(const std::string& p) {
  if (p == "test") return SplitPart::kTest;
  if (p == "val") return SplitPart::kVal;
  if (p == "train") return SplitPart::kTrain;
  if (p == "all") return SplitPart::kAll;
  VG_FAIL("evaluate: --part is '" << p << "', expected test, val, train or all");
}

std::vector<std::int64_t> eval_rows(const std::string& split_path, SplitPart part,
                                    const std::vector<std::int32_t>& objects, std::string* what) {
  if (split_path.empty()) {
    *what = "all rows (no split given)";
    return DatasetSplit{}.rows(objects, SplitPart::kAll);
  }
  DatasetSplit split = read_split_yaml(split_path);
  *what = std::string(split_part_name(part)) + " objects of " + split_path;
  auto rows = split.rows(objects, part);
  VG_CHECK(!rows.empty(),
           "evaluate: no rows of the data belong to the " << split_part_name(part) << " objects of " << split_path);
  return rows;
}

// Encoder features of the grids of `rows`: from the training run's cache next to the model
// (out/<kind>/features.h5, when its key matches this data file and encoder), else computed for
// those rows only.
Tensor<float> eval_features(VoxelEncoder<float>& encoder, const std::string& model_path, const std::string& kind,
                            const std::string& data_path, const GraspSet& set, const std::vector<std::int64_t>& rows,
                            int batch) {
  const std::string cache = (fs::path(model_path).parent_path() / kind / "features.h5").string();
  Tensor<float> f;
  if (load_cached_features(cache, encoder_features_key(data_path, set.rows, encoder), set.rows, encoder.config().latent,
                           &f))
    return f;
  const GraspGridReader grids(data_path);
  return encoder_features_of_rows(encoder, grid_rows(grids), set.rows, set.grid, rows, batch);
}

// The evaluated objects that are training or validation objects of the model (by identity): a
// warning line for the text ("" when none) and their count for the JSON.
std::string training_object_warning(const std::string& data, const std::vector<std::int32_t>& object_of_row,
                                    const std::vector<std::int64_t>& rows, const std::string& model,
                                    const std::string& kind, std::size_t* count) {
  std::set<std::int64_t> objects;
  for (std::int64_t r : rows) objects.insert(object_of_row[static_cast<size_t>(r)]);
  const std::vector<std::string> found =
      training_objects_among(data, std::vector<std::int64_t>(objects.begin(), objects.end()), model, kind);
  *count = found.size();
  if (found.empty()) return "";
  std::ostringstream os;
  os << "warning: " << found.size() << " of the " << objects.size()
     << " evaluated objects are training or validation objects of this model (same SHA-256 and scale; first: "
     << found.front() << "): these scores are not on held-out objects\n";
  return os.str();
}

// The classifier's table per object source (the data file's object_source), when the evaluated
// rows come from more than one: "source NAME: N grasps" and its table each; "" otherwise.
// scores[k] belongs to rows[k].
std::string per_source_tables(const std::string& data, const GraspSet& set, const std::vector<std::int64_t>& rows,
                              const ClassifierScores& scores, std::ostringstream* json) {
  const GraspSetMeta meta = read_grasp_set_meta(data);
  if (meta.object_source.empty()) return "";
  std::map<std::string, ClassifierScores> by_source;
  for (size_t k = 0; k < rows.size(); ++k) {
    const std::string& src = meta.object_source[static_cast<size_t>(set.object[static_cast<size_t>(rows[k])])];
    ClassifierScores& s = by_source[src];
    s.probability.push_back(scores.probability[k]);
    s.label.push_back(scores.label[k]);
    s.type.push_back(scores.type[k]);
  }
  if (by_source.size() < 2) return "";
  std::ostringstream os;
  *json << ", \"sources\": {";
  bool first = true;
  for (const auto& [name, s] : by_source) {
    const ClassifierEvaluation e = summarize_classifier(s);
    os << "source " << name << ": " << s.label.size() << " grasps\n" << e.rows_str();
    *json << (first ? "" : ", ") << jstr(name) << ": {";
    for (size_t i = 0; i < e.table.size(); ++i)
      *json << (i ? ", " : "") << jstr(e.table[i].name) << ": " << metrics_json(e.table[i].metrics, e.table[i].count);
    *json << "}";
    first = false;
  }
  *json << "}";
  return os.str();
}

// A prior's mean NLL per object source, when the rows come from more than one: "source NAME: NLL
// nats over N successful grasps" lines ("" otherwise); `nll` scores a subset of rows.
std::string per_source_nll(const std::string& data, const GraspSet& set, const std::vector<std::int64_t>& rows,
                           const std::function<double(const std::vector<std::int64_t>&)>& nll,
                           std::ostringstream* json) {
  const GraspSetMeta meta = read_grasp_set_meta(data);
  if (meta.object_source.empty()) return "";
  std::map<std::string, std::vector<std::int64_t>> by_source;
  for (std::int64_t r : rows)
    by_source[meta.object_source[static_cast<size_t>(set.object[static_cast<size_t>(r)])]].push_back(r);
  if (by_source.size() < 2) return "";
  std::ostringstream os;
  *json << ", \"sources\": {";
  bool first = true;
  for (const auto& [name, part] : by_source) {
    const double v = nll(part);
    os << "source " << name << ": mean negative log-likelihood " << v << " nats over " << part.size()
       << " successful grasps\n";
    *json << (first ? "" : ", ") << jstr(name) << ": {\"rows\": " << part.size() << ", \"mean_nll\": " << jnum(v)
          << "}";
    first = false;
  }
  *json << "}";
  return os.str();
}

void run_evaluate(EvaluateArgs args) {
  if (!args.config.path.empty() || !args.config.overrides.empty()) {
    VG_CHECK(args.model.empty() && args.data.empty(), "evaluate: give either --config or --model/--data, not both");
    Config cfg = load_config(args.config);
    TrainJob job = read_train_job(cfg);
    const int threads = cfg.get<int>("threads", 0);
    if (finish_config(args.config, cfg)) return;
    if (threads > 0) omp_set_num_threads(threads);
    args.model = job.out + "/" + job.name() + ".h5";
    args.data = job.data;
    if (args.split.empty()) args.split = job.out + "/" + job.name() + "/split.yaml";
    if (args.reliability.empty() && job.model == "classifier")  // an ensemble's beside the model's own
      args.reliability =
          job.out + "/" + job.name() + (args.ensemble.empty() ? "/reliability.png" : "/reliability_ensemble.png");
  }
  VG_CHECK(!args.model.empty() && !args.data.empty(), "evaluate: give --config, or --model and --data");
  const SplitPart part = parse_part(args.part);
  CheckpointInfo info = read_checkpoint_info(args.model);
  VG_CHECK(args.ensemble.empty() || info.kind == "classifier", "evaluate: --ensemble needs a classifier --model; "
                                                                   << args.model << " is a '" << info.kind
                                                                   << "' checkpoint");
  std::string what;
  std::size_t seen_in_training = 0;  // evaluated objects the model trained or validated on
  std::ostringstream text, json;
  json << "{\"model\": " << jstr(args.model) << ", \"kind\": " << jstr(info.kind) << ", \"data\": " << jstr(args.data);

  if (info.kind == "autoencoder") {
    VoxelAutoencoder<float> ae(autoencoder_config_from_yaml(info.config_yaml));
    load_checkpoint(args.model, "autoencoder", ae);
    ReconstructionSet set = read_reconstruction_set(args.data);
    auto rows = eval_rows(args.split, part, set.object, &what);
    text << training_object_warning(args.data, set.object, rows, args.model, info.kind, &seen_in_training);
    AutoencoderEvaluation e = evaluate_autoencoder(ae, set, rows, args.batch);
    text << "autoencoder " << args.model << " on " << rows.size() << " grids (" << what << ")\n" << e.str();
    json << ", \"rows\": " << rows.size() << ", \"loss\": " << jnum(e.mean_loss)
         << ", \"voxels\": " << metrics_json(e.voxels.pooled, e.voxels.pooled.count)
         << ", \"mean_grid_iou\": " << jnum(e.voxels.mean_iou) << ", \"mean_grid_f1\": " << jnum(e.voxels.mean_f1);
  } else if (info.kind == "classifier" || info.kind == "mdn") {
    GraspSet set = read_grasp_set_without_grids(args.data);
    auto rows = eval_rows(args.split, part, set.object, &what);
    text << training_object_warning(args.data, set.object, rows, args.model, info.kind, &seen_in_training);
    if (info.kind == "classifier") {
      GraspSuccessNet<float> net(grasp_net_config_from_checkpoint_yaml(info.config_yaml));
      load_checkpoint(args.model, "classifier", net);
      // The ensemble's further members: classifiers on the same encoder.
      std::vector<std::unique_ptr<GraspSuccessNet<float>>> members;
      std::vector<GraspSuccessNet<float>*> nets{&net};
      for (const std::string& path : args.ensemble) {
        std::error_code ec;
        VG_CHECK(!std::filesystem::equivalent(path, args.model, ec),
                 "evaluate: --ensemble " << path << " is --model itself; give the other members");
        members.push_back(load_ensemble_member(path, net, args.model, "evaluate"));
        nets.push_back(members.back().get());
      }
      Tensor<float> f = eval_features(net.encoder(), args.model, info.kind, args.data, set, rows, args.batch);
      const ClassifierScores scores = classifier_scores(nets, set, f, rows);
      ClassifierEvaluation e = summarize_classifier(scores);
      text << "classifier " << args.model;
      if (!members.empty()) text << " (ensemble of " << nets.size() << ": the mean logit)";
      text << " on " << rows.size() << " grasps (" << what << "), threshold 0.5\n" << e.table_str();
      text << per_source_tables(args.data, set, rows, scores, &json);
      json << ", \"classifiers\": " << nets.size() << ", \"rows\": " << rows.size()
           << ", \"threshold\": 0.5, \"table\": {";
      for (size_t i = 0; i < e.table.size(); ++i)
        json << (i ? ", " : "") << jstr(e.table[i].name) << ": " << metrics_json(e.table[i].metrics, e.table[i].count);
      json << "}, \"ece\": " << jnum(e.calibration.ece) << ", \"mce\": " << jnum(e.calibration.mce)
           << ", \"loss\": " << jnum(e.mean_loss);
      if (!args.reliability.empty()) {
        write_reliability_png(args.reliability, e.calibration, "Grasp classifier (" + what + ")");
        text << "reliability diagram: " << args.reliability << "\n";
        json << ", \"reliability_png\": " << jstr(args.reliability);
      }
    } else {
      Mdn<float> mdn(mdn_config_from_checkpoint_yaml(info.config_yaml));
      load_checkpoint(args.model, "mdn", mdn);
      auto pos = positive_rows(set, rows);
      Tensor<float> f = eval_features(mdn.encoder(), args.model, info.kind, args.data, set, pos, args.batch);
      const double nll = mdn_mean_nll(mdn, set, f, pos);
      text << "mdn " << args.model << ": mean negative log-likelihood " << nll << " nats over " << pos.size()
           << " successful grasps (" << what << ")\n";
      text << per_source_nll(
          args.data, set, pos, [&](const std::vector<std::int64_t>& r) { return mdn_mean_nll(mdn, set, f, r); }, &json);
      json << ", \"rows\": " << pos.size() << ", \"mean_nll\": " << jnum(nll);
    }
  } else if (info.kind == "gmm") {
    const GraspGmm gmm = load_grasp_gmm(args.model);
    GraspSet set = read_grasp_set_without_grids(args.data);
    const auto rows = eval_rows(args.split, part, set.object, &what);
    text << training_object_warning(args.data, set.object, rows, args.model, info.kind, &seen_in_training);
    auto pos = positive_rows(set, rows);
    const double nll = gmm_mean_nll(gmm, set, pos);
    text << "gmm " << args.model << ": mean negative log-likelihood " << nll << " nats over " << pos.size()
         << " successful grasps (" << what << ")\n";
    text << per_source_nll(
        args.data, set, pos, [&](const std::vector<std::int64_t>& r) { return gmm_mean_nll(gmm, set, r); }, &json);
    json << ", \"rows\": " << pos.size() << ", \"mean_nll\": " << jnum(nll);
  } else {
    VG_FAIL("evaluate: " << args.model << " is a '" << info.kind
                         << "' checkpoint; expected a model file of kind autoencoder, classifier, mdn or gmm "
                            "(out/<model>.h5, not checkpoints/last.h5)");
  }
  json << ", \"rows_from\": " << jstr(what) << ", \"training_objects\": " << seen_in_training << "}";
  if (args.json) std::printf("%s\n", json.str().c_str());
  else std::fputs(text.str().c_str(), stdout);
}

}  // namespace

void setup_evaluate(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "Evaluate a trained model on held-out objects");
  add_config_options(cmd, &args->config);
  cmd->add_option("--model", args->model, "Model file (autoencoder.h5, classifier.h5, mdn.h5, gmm.h5)");
  cmd->add_option("--data", args->data, "reconstruction.h5 (autoencoder) or grasps.h5");
  cmd->add_option("--split", args->split, "split.yaml of the training run (default with --config: the run's)");
  cmd->add_option("--part", args->part, "Which objects of the split: test, val, train or all")->capture_default_str();
  cmd->add_option("--ensemble", args->ensemble,
                  "Further classifier.h5 files on the same encoder: score the ensemble's mean logit, as the planner "
                  "does with classifier_2.h5, classifier_3.h5, ... in its models folder");
  cmd->add_option("--reliability", args->reliability, "Reliability diagram PNG (classifier)");
  cmd->add_option("--batch", args->batch, "Batch size")->capture_default_str();
  cmd->add_flag("--json", args->json, "Machine-readable output");
  cmd->callback([args]() { run_evaluate(*args); });
}

}  // namespace voxgrasp::tools
