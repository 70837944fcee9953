#include "train/train_loop.h"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/progress.h"
#include "core/random.h"
#include "nn/checkpoint.h"
#include "train/csv_log.h"
#include "train/plots.h"

namespace voxgrasp {

bool TrainLoopOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (epochs < 1) return fail("epochs must be >= 1 (got " + std::to_string(epochs) + ")");
  if (batch_size < 2) return fail("batch_size must be >= 2 (batch norm; got " + std::to_string(batch_size) + ")");
  return true;
}

void TrainLoopOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "train: " << why);
}

std::string TrainLoopSummary::str() const {
  std::ostringstream os;
  os << (completed ? "completed" : interrupted ? "interrupted" : "stopped") << " after " << epochs_done
     << " epochs, train loss " << last_train_loss;
  if (best_epoch >= 0) os << ", best validation loss " << best_val_loss << " (epoch " << best_epoch << ")";
  os << ", " << format_duration(seconds);
  return os.str();
}

std::vector<std::int64_t> epoch_order(std::int64_t n, std::uint64_t seed, int epoch) {
  std::vector<std::int64_t> order(static_cast<size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(epoch));
  for (std::int64_t i = n - 1; i > 0; --i) std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(rng.integer(0, i))]);
  return order;
}

namespace {

std::string train_kind(const TrainTask& task) { return "train/" + task.kind(); }

// Batches per epoch: full batches plus the remainder when it has at least 2 rows (batch norm).
std::int64_t batches_per_epoch(std::int64_t n, int batch) {
  std::int64_t b = n / batch;
  if (n % batch >= 2) ++b;
  return b;
}

}  // namespace

void save_train_checkpoint(const std::string& path, TrainTask& task, const TrainPosition& pos) {
  std::map<std::string, Tensor<float>> tensors;
  std::vector<std::string> buffers;
  for (const Parameter<float>* p : task.model().parameters()) tensors["model:" + p->name] = p->value;
  for (const Buffer<float>* b : task.model().buffers()) {
    tensors["model:" + b->name] = b->value;
    buffers.push_back("model:" + b->name);
  }
  const auto state = task.optimizer().state();
  for (size_t i = 0; i < state.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "optim:%04zu", i);
    tensors[name] = *state[i];
  }
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "epoch" << YAML::Value << pos.epoch;
  e << YAML::Key << "batch" << YAML::Value << pos.batch;
  e << YAML::Key << "steps" << YAML::Value << pos.steps;
  e << YAML::Key << "loss_sum" << YAML::Value << pos.loss_sum;
  e << YAML::Key << "loss_rows" << YAML::Value << pos.loss_rows;
  e << YAML::Key << "best_val_loss" << YAML::Value << pos.best_val_loss;
  e << YAML::Key << "best_epoch" << YAML::Value << pos.best_epoch;
  e << YAML::Key << "optimizer_tensors" << YAML::Value << state.size();
  e << YAML::Key << "model_config" << YAML::Value << YAML::Literal << task.model_config_yaml();
  e << YAML::EndMap;
  save_tensors<float>(path, train_kind(task), e.c_str(), tensors, buffers);
}

TrainPosition load_train_checkpoint(const std::string& path, TrainTask& task) {
  CheckpointInfo info;
  auto tensors = load_tensors<float>(path, train_kind(task), &info);
  YAML::Node y = YAML::Load(info.config_yaml);
  TrainPosition pos;
  try {
    pos.epoch = y["epoch"].as<int>();
    pos.batch = y["batch"].as<std::int64_t>();
    pos.steps = y["steps"].as<long>();
    pos.loss_sum = y["loss_sum"].as<double>();
    pos.loss_rows = y["loss_rows"].as<std::int64_t>();
    pos.best_val_loss = y["best_val_loss"].as<double>();
    pos.best_epoch = y["best_epoch"].as<int>();
    const std::string cfg = y["model_config"].as<std::string>();
    VG_CHECK(cfg == task.model_config_yaml(),
             "checkpoint " << path << ": its network config differs from this job's (resume with the "
                                      "config the run was started with; a run started before the "
                                      "networks standardised their inputs needs network."
                                      "standardize_inputs: false, or standardize: false for an MDN)");
  } catch (const YAML::Exception& ex) {
    VG_FAIL("checkpoint " << path << ": bad training state (" << ex.what() << ")");
  }
  auto take = [&](const std::string& name, Tensor<float>& dst) {
    auto it = tensors.find(name);
    VG_CHECK(it != tensors.end(), "checkpoint " << path << ": missing tensor '" << name << "'");
    VG_CHECK(it->second.shape() == dst.shape(), "checkpoint " << path << ": tensor '" << name << "' has shape "
                                                              << it->second.shape() << ", expected " << dst.shape());
    dst = it->second;
    tensors.erase(it);
  };
  // Check everything before changing anything: copy into temporaries first.
  std::vector<Tensor<float>> values;
  std::vector<Tensor<float>*> targets;
  for (Parameter<float>* p : task.model().parameters()) targets.push_back(&p->value);
  for (Buffer<float>* b : task.model().buffers()) targets.push_back(&b->value);
  std::vector<std::string> names;
  for (Parameter<float>* p : task.model().parameters()) names.push_back("model:" + p->name);
  for (Buffer<float>* b : task.model().buffers()) names.push_back("model:" + b->name);
  auto state = task.optimizer().state();
  for (size_t i = 0; i < state.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "optim:%04zu", i);
    names.push_back(name);
    targets.push_back(state[i]);
  }
  for (size_t i = 0; i < targets.size(); ++i) {
    values.emplace_back(targets[i]->shape());
    take(names[i], values.back());
  }
  VG_CHECK(tensors.empty(), "checkpoint " << path << ": unexpected tensor '" << tensors.begin()->first << "'");
  for (size_t i = 0; i < targets.size(); ++i) *targets[i] = std::move(values[i]);
  task.optimizer().set_steps(pos.steps);
  return pos;
}

TrainLoopSummary run_train_loop(TrainTask& task, const TrainLoopOptions& options, const LrSchedule& schedule,
                                RunFolder& run, bool resume, const std::atomic<bool>* stop) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t n = task.train_rows();
  VG_CHECK(n >= 2, "train " << task.kind() << ": " << n << " training examples, need at least 2");
  const std::int64_t per_epoch = batches_per_epoch(n, options.batch_size);
  const std::vector<std::string> val_cols = task.val_columns();
  const bool has_val = !val_cols.empty();

  TrainPosition pos;
  pos.best_val_loss = std::numeric_limits<double>::quiet_NaN();
  if (resume) {
    VG_CHECK(run.has_checkpoint(), "train: --resume but " << run.last_checkpoint() << " does not exist");
    pos = load_train_checkpoint(run.last_checkpoint(), task);
    run.log("resuming " + task.kind() + " at epoch " + std::to_string(pos.epoch) + ", batch " +
            std::to_string(pos.batch) + " from " + run.last_checkpoint());
  }

  std::vector<std::string> columns{"epoch", "lr", "train_loss"};
  for (const auto& c : val_cols) columns.push_back("val_" + c);
  columns.push_back("seconds");
  if (!resume) std::remove(run.metrics_path().c_str());
  CsvLog csv(run.metrics_path(), columns);
  csv.drop_rows_after("epoch", pos.epoch - 1);

  TrainLoopSummary summary;
  summary.epochs_done = pos.epoch;
  summary.best_val_loss = pos.best_val_loss;
  summary.best_epoch = pos.best_epoch;

  std::unique_ptr<Progress> progress;
  if (options.progress) {
    progress = std::make_unique<Progress>(
        task.kind(), static_cast<std::int64_t>(options.epochs) * per_epoch * options.batch_size);
    progress->resume_from((static_cast<std::int64_t>(pos.epoch) * per_epoch + pos.batch) * options.batch_size);
  }
  std::int64_t batches_this_call = 0;
  bool stopped = false;

  for (int epoch = pos.epoch; epoch < options.epochs && !stopped; ++epoch) {
    const double lr = schedule.lr(epoch);
    task.optimizer().set_lr(lr);
    task.model().train(true);
    const std::vector<std::int64_t> order = epoch_order(n, options.seed, epoch);
    const auto te = std::chrono::steady_clock::now();
    for (std::int64_t b = pos.batch; b < per_epoch; ++b) {
      if ((stop && stop->load()) ||
          (options.stop_after_batches >= 0 && batches_this_call >= options.stop_after_batches)) {
        pos.epoch = epoch;
        pos.batch = b;
        pos.steps = task.optimizer().steps();
        save_train_checkpoint(run.last_checkpoint(), task, pos);
        run.log("interrupted at epoch " + std::to_string(epoch) + ", batch " + std::to_string(b) +
                "; saved " + run.last_checkpoint());
        stopped = true;
        break;
      }
      const std::int64_t begin = b * options.batch_size;
      const std::int64_t end = std::min<std::int64_t>(n, begin + options.batch_size);
      std::vector<std::int64_t> batch(order.begin() + begin, order.begin() + end);
      const double loss = task.train_batch(batch);
      VG_CHECK(std::isfinite(loss), "train " << task.kind() << ": loss is " << loss << " at epoch " << epoch
                                             << ", batch " << b << " (lower optimizer.lr?)");
      pos.loss_sum += loss * static_cast<double>(batch.size());
      pos.loss_rows += static_cast<std::int64_t>(batch.size());
      ++batches_this_call;
      if (options.progress) {
        std::ostringstream st;
        st << "epoch " << epoch + 1 << "/" << options.epochs << " loss " << pos.loss_sum / pos.loss_rows
           << " lr " << lr;
        progress->update((static_cast<std::int64_t>(epoch) * per_epoch + b + 1) * options.batch_size, st.str());
      }
    }
    if (stopped) break;
    const double train_loss = pos.loss_rows > 0 ? pos.loss_sum / static_cast<double>(pos.loss_rows) : 0.0;
    std::vector<double> val;
    if (has_val) {
      task.model().train(false);
      val = task.validate();
      task.model().train(true);
      VG_CHECK(val.size() == val_cols.size(), "train: validate() gave " << val.size() << " values for "
                                                                        << val_cols.size() << " columns");
      if (pos.best_epoch < 0 || val[0] < pos.best_val_loss) {
        pos.best_val_loss = val[0];
        pos.best_epoch = epoch;
        save_checkpoint(run.best_checkpoint(), task.kind(), task.model_config_yaml(), task.model());
      }
    }
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
    auto row = csv.row();
    row.set("epoch", epoch).set("lr", lr).set("train_loss", train_loss).set("seconds", secs);
    std::ostringstream line;
    line << task.kind() << " epoch " << epoch + 1 << "/" << options.epochs << ": lr " << lr << ", train loss "
         << train_loss;
    for (size_t i = 0; i < val.size(); ++i) {
      row.set("val_" + val_cols[i], val[i]);
      line << ", val " << val_cols[i] << " " << val[i];
    }
    row.write();
    run.log(line.str(), !options.progress);
    summary.last_train_loss = train_loss;
    pos.epoch = epoch + 1;
    pos.batch = 0;
    pos.loss_sum = 0.0;
    pos.loss_rows = 0;
    pos.steps = task.optimizer().steps();
    save_train_checkpoint(run.last_checkpoint(), task, pos);
    std::vector<std::string> ys{"train_loss"};
    if (has_val) ys.push_back("val_" + val_cols[0]);
    write_csv_curves_png(run.metrics_path(), run.curves_path(), task.kind() + " loss", "epoch", ys);
  }
  summary.epochs_done = pos.epoch;
  summary.best_val_loss = pos.best_val_loss;
  summary.best_epoch = pos.best_epoch;
  summary.interrupted = stopped;
  summary.completed = !stopped && pos.epoch >= options.epochs;
  if (summary.completed) {
    task.model().train(false);
    save_checkpoint(run.model_path(), task.kind(), task.model_config_yaml(), task.model());
    run.log("wrote " + run.model_path(), false);
  }
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress->finish(summary.str());
  return summary;
}

}  // namespace voxgrasp
