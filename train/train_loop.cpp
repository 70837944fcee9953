#include "train/train_loop.h"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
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

const char* model_select_name(ModelSelect s) { return s == ModelSelect::kBest ? "best" : "last"; }

ModelSelect parse_model_select(const std::string& name, const std::string& what) {
  if (name == "best") return ModelSelect::kBest;
  if (name == "last") return ModelSelect::kLast;
  VG_FAIL(what << " is '" << name << "', expected best or last");
}

void TrainLoopOptions::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), "train: " << why);
}

std::string TrainLoopSummary::str() const {
  std::ostringstream os;
  os << (completed     ? "completed"
         : interrupted ? "interrupted"
                       : "stopped")
     << " after " << epochs_done << " epochs, train loss " << last_train_loss;
  if (best_epoch >= 0) os << ", best validation loss " << best_val_loss << " (epoch " << best_epoch + 1 << ")";
  if (!model_choice.empty()) os << ", model: " << model_choice;
  os << ", " << format_duration(seconds);
  return os.str();
}

std::vector<std::int64_t> epoch_order(std::int64_t n, std::uint64_t seed, int epoch) {
  std::vector<std::int64_t> order(static_cast<size_t>(n));
  for (std::int64_t i = 0; i < n; ++i) order[static_cast<size_t>(i)] = i;
  Rng rng = Rng::stream(seed, static_cast<std::uint64_t>(epoch));
  for (std::int64_t i = n - 1; i > 0; --i)
    std::swap(order[static_cast<size_t>(i)], order[static_cast<size_t>(rng.integer(0, i))]);
  return order;
}

namespace {

std::string train_kind(const TrainTask& task) { return "train/" + task.kind(); }

// Whether any replica's flag is set (a collective).
bool any_replica(const Replicas& replicas, bool flag) {
  double v = flag ? 1.0 : 0.0;
  replicas.sum(&v, 1);
  return v > 0.0;
}

// Runs rank 0's file writes `write` (alone: just runs it); a failure there (a full disk) ends
// every replica with rank 0's error.
template <typename Write>
void written_by_rank0(const Replicas* replicas, Write&& write) {
  run_then_agree(replicas, !replicas || replicas->rank() == 0, write);
}

// An error every replica meets at the same point (their models are equal): rank 0 reports it,
// the others end quietly.
[[noreturn]] void fail_together(const Replicas* replicas, const std::string& message) {
  if (replicas && replicas->rank() != 0) throw ReplicaFailure(message, true);
  VG_FAIL(message);
}

// Batches per epoch: full batches plus the remainder when it has at least 2 rows (batch norm).
std::int64_t batches_per_epoch(std::int64_t n, int batch) {
  std::int64_t b = n / batch;
  if (n % batch >= 2) ++b;
  return b;
}

// Refuses replica counts that would leave a replica without rows in some batch.
void check_replica_rows(const TrainTask& task, const TrainLoopOptions& options, std::int64_t n, int replicas) {
  const std::int64_t last = n % options.batch_size;
  VG_CHECK(options.batch_size >= replicas, "train " << task.kind() << ": batch_size " << options.batch_size
                                                    << " is smaller than the " << replicas
                                                    << " replicas (every replica computes a slice of each batch)");
  VG_CHECK(last < 2 || last >= replicas || n < options.batch_size,
           "train " << task.kind() << ": the last batch of each epoch has " << last << " rows (" << n
                    << " training examples, batch_size " << options.batch_size << "), fewer than the " << replicas
                    << " replicas: choose a batch_size that leaves 0, 1 or at least " << replicas << " rows over");
  VG_CHECK(n >= replicas, "train " << task.kind() << ": " << n << " training examples for " << replicas << " replicas");
}

// Sums every optimizer parameter's gradient over the replicas (one collective over all of them,
// packed into `flat`, kept by the caller between batches).
void sum_gradients(const std::vector<Parameter<float>*>& params, const Replicas& replicas, std::vector<float>& flat) {
  size_t total = 0;
  for (const Parameter<float>* p : params) total += static_cast<size_t>(p->grad.size());
  flat.resize(total);
  size_t at = 0;
  for (const Parameter<float>* p : params) {
    std::copy(p->grad.data(), p->grad.data() + p->grad.size(), flat.begin() + static_cast<std::ptrdiff_t>(at));
    at += static_cast<size_t>(p->grad.size());
  }
  replicas.sum(flat.data(), flat.size());
  at = 0;
  for (Parameter<float>* p : params) {
    std::copy(flat.begin() + static_cast<std::ptrdiff_t>(at),
              flat.begin() + static_cast<std::ptrdiff_t>(at + static_cast<size_t>(p->grad.size())), p->grad.data());
    at += static_cast<size_t>(p->grad.size());
  }
}

// One batch, rows [begin, end) of `order`, on data-parallel replicas: this replica's slice, the
// gradients summed over the replicas, the same step on every replica. Returns the batch's mean
// loss (the replicas' slice losses weighted by their rows).
double replica_step(TrainTask& task, const Replicas& replicas, const std::vector<std::int64_t>& order,
                    std::int64_t begin, std::int64_t end, std::vector<float>& gradients) {
  const std::int64_t rows = end - begin, n = replicas.size(), r = replicas.rank();
  const std::int64_t lo = begin + rows * r / n, hi = begin + rows * (r + 1) / n;
  const std::vector<std::int64_t> mine(order.begin() + lo, order.begin() + hi);
  const double weight = static_cast<double>(hi - lo) / static_cast<double>(rows);
  double loss = weight * task.batch_gradients(mine, weight);
  replicas.sum(&loss, 1);
  sum_gradients(task.optimizer().parameters(), replicas, gradients);
  task.optimizer().step();
  return loss;
}

}  // namespace

void backward_weighted(Tape<float>& tape, const Var<float>& loss, double weight) {
  if (weight == 1.0) tape.backward(loss);
  else tape.backward(loss, Tensor<float>(loss.shape(), static_cast<float>(weight)));
}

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
    VG_CHECK(cfg == task.model_config_yaml(), "checkpoint "
                                                  << path
                                                  << ": its network config differs from this job's (resume with the "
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

namespace {

// The position to start from: with resume the last checkpoint's (logged to the run), else epoch 0
// with no best validation loss (NaN).
TrainPosition start_position(TrainTask& task, RunFolder& run, bool resume) {
  TrainPosition pos;
  pos.best_val_loss = std::numeric_limits<double>::quiet_NaN();
  if (resume) {
    VG_CHECK(run.has_checkpoint(), "train: --resume but " << run.last_checkpoint() << " does not exist");
    pos = load_train_checkpoint(run.last_checkpoint(), task);
    run.log("resuming " + task.kind() + " at epoch " + std::to_string(pos.epoch) + ", batch " +
            std::to_string(pos.batch) + " from " + run.last_checkpoint());
  }
  return pos;
}

// The metrics CSV's columns: epoch, lr, train_loss, val_<metric> per validation metric, seconds.
std::vector<std::string> metrics_columns(const std::vector<std::string>& val_cols) {
  std::vector<std::string> columns{"epoch", "lr", "train_loss"};
  for (const auto& c : val_cols) columns.push_back("val_" + c);
  columns.push_back("seconds");
  return columns;
}

// Progress over every epoch's examples (batches per epoch × batch size), resumed at pos; null
// when options.progress is off.
std::unique_ptr<Progress> make_progress(const TrainTask& task, const TrainLoopOptions& options, std::int64_t per_epoch,
                                        const TrainPosition& pos, bool writer) {
  std::unique_ptr<Progress> progress;
  if (options.progress && writer) {
    progress = std::make_unique<Progress>(task.kind(),
                                          static_cast<std::int64_t>(options.epochs) * per_epoch * options.batch_size);
    progress->resume_from((static_cast<std::int64_t>(pos.epoch) * per_epoch + pos.batch) * options.batch_size);
  }
  return progress;
}

// What the steps of one run_train_loop call's epochs share.
struct EpochLoop {
  TrainTask& task;
  const TrainLoopOptions& options;
  RunFolder& run;
  const std::atomic<bool>* stop;             // polled between batches; may be null
  const Replicas* replicas;                  // null when training alone
  std::int64_t n;                            // training examples
  std::int64_t per_epoch;                    // batches per epoch
  const std::vector<std::string>& val_cols;  // validation metrics; empty without validation data
  TrainPosition& pos;                        // where the loop is
  CsvLog* csv;                               // the metrics, a row per epoch; null on replicas but rank 0
  Progress* progress;                        // null when options.progress is off
  std::int64_t batches_this_call = 0;
  std::vector<float> gradients;  // the packed gradients summed over the replicas
};

// Whether to stop before the next batch: `stop` is set, or this call ran stop_after_batches.
bool stop_requested(const EpochLoop& loop) {
  return (loop.stop && loop.stop->load()) ||
         (loop.options.stop_after_batches >= 0 && loop.batches_this_call >= loop.options.stop_after_batches);
}

// Trains `epoch`'s batches from pos.batch on, at lr, over the shuffle `order` [n], summing the
// epoch's loss in pos. Returns false when asked to stop, after saving the position (batch b
// next) to the last checkpoint.
bool train_epoch(EpochLoop& loop, int epoch, double lr, const std::vector<std::int64_t>& order) {
  TrainTask& task = loop.task;
  const TrainLoopOptions& options = loop.options;
  TrainPosition& pos = loop.pos;
  for (std::int64_t b = pos.batch; b < loop.per_epoch; ++b) {
    bool stop = stop_requested(loop);
    if (loop.replicas) stop = any_replica(*loop.replicas, stop);
    if (stop) {
      pos.epoch = epoch;
      pos.batch = b;
      pos.steps = task.optimizer().steps();
      written_by_rank0(loop.replicas, [&] { save_train_checkpoint(loop.run.last_checkpoint(), task, pos); });
      loop.run.log("interrupted at epoch " + std::to_string(epoch) + ", batch " + std::to_string(b) + "; saved " +
                   loop.run.last_checkpoint());
      return false;
    }
    const std::int64_t begin = b * options.batch_size;
    const std::int64_t end = std::min<std::int64_t>(loop.n, begin + options.batch_size);
    double loss = 0.0;
    if (loop.replicas) {
      loss = replica_step(task, *loop.replicas, order, begin, end, loop.gradients);
    } else {
      loss = task.batch_gradients(std::vector<std::int64_t>(order.begin() + begin, order.begin() + end), 1.0);
      task.optimizer().step();
    }
    if (!std::isfinite(loss)) {
      std::ostringstream m;
      m << "train " << task.kind() << ": loss is " << loss << " at epoch " << epoch << ", batch " << b
        << " (lower optimizer.lr?)";
      fail_together(loop.replicas, m.str());
    }
    pos.loss_sum += loss * static_cast<double>(end - begin);
    pos.loss_rows += end - begin;
    ++loop.batches_this_call;
    if (options.progress) {
      std::ostringstream st;
      st << "epoch " << epoch + 1 << "/" << options.epochs << " loss " << pos.loss_sum / pos.loss_rows << " lr " << lr;
      loop.progress->update((static_cast<std::int64_t>(epoch) * loop.per_epoch + b + 1) * options.batch_size, st.str());
    }
  }
  return true;
}

// The validation metrics [val_cols] of `epoch`, model in eval mode (empty without validation
// data). A new best first metric (a loss) moves pos's best and writes best.h5.
std::vector<double> validate_epoch(EpochLoop& loop, int epoch) {
  std::vector<double> val;
  if (loop.val_cols.empty()) return val;
  TrainTask& task = loop.task;
  task.model().train(false);
  val = task.validate();
  task.model().train(true);
  VG_CHECK(val.size() == loop.val_cols.size(),
           "train: validate() gave " << val.size() << " values for " << loop.val_cols.size() << " columns");
  if (loop.pos.best_epoch < 0 || val[0] < loop.pos.best_val_loss) {
    loop.pos.best_val_loss = val[0];
    loop.pos.best_epoch = epoch;
    save_checkpoint(loop.run.best_checkpoint(), task.kind(), task.model_config_yaml(), task.model());
  }
  return val;
}

// Appends `epoch`'s row to the metrics CSV and logs its line (to the console too without a
// progress bar); secs is the epoch's time in seconds.
void log_epoch(EpochLoop& loop, int epoch, double lr, double train_loss, const std::vector<double>& val, double secs) {
  auto row = loop.csv->row();
  row.set("epoch", epoch).set("lr", lr).set("train_loss", train_loss).set("seconds", secs);
  std::ostringstream line;
  line << loop.task.kind() << " epoch " << epoch + 1 << "/" << loop.options.epochs << ": lr " << lr << ", train loss "
       << train_loss;
  for (size_t i = 0; i < val.size(); ++i) {
    row.set("val_" + loop.val_cols[i], val[i]);
    line << ", val " << loop.val_cols[i] << " " << val[i];
  }
  row.write();
  loop.run.log(line.str(), !loop.options.progress);
}

// Moves pos to the start of the epoch after `epoch`.
void next_epoch(EpochLoop& loop, int epoch) {
  TrainPosition& pos = loop.pos;
  pos.epoch = epoch + 1;
  pos.batch = 0;
  pos.loss_sum = 0.0;
  pos.loss_rows = 0;
  pos.steps = loop.task.optimizer().steps();
}

// Saves the last checkpoint (at pos) and redraws the loss curves from the metrics CSV.
void save_epoch(EpochLoop& loop) {
  save_train_checkpoint(loop.run.last_checkpoint(), loop.task, loop.pos);
  std::vector<std::string> ys{"train_loss"};
  if (!loop.val_cols.empty()) ys.push_back("val_" + loop.val_cols[0]);
  write_csv_curves_png(loop.run.metrics_path(), loop.run.curves_path(), loop.task.kind() + " loss", "epoch", ys);
}

// Writes the model options.select picks to the run's model path: the best validation epoch's
// (a copy of checkpoints/best.h5) or the last epoch's (the model now, in eval mode); logs the
// choice and records it in model.yaml. Fills summary's model_epoch and model_choice.
void write_final_model(TrainTask& task, RunFolder& run, const TrainLoopOptions& options, const TrainPosition& pos,
                       TrainLoopSummary* summary) {
  const bool best =
      options.select == ModelSelect::kBest && pos.best_epoch >= 0 && std::filesystem::exists(run.best_checkpoint());
  std::ostringstream choice;
  if (best) {
    std::filesystem::copy_file(run.best_checkpoint(), run.model_path(),
                               std::filesystem::copy_options::overwrite_existing);
    summary->model_epoch = pos.best_epoch;
    choice << "best validation epoch " << pos.best_epoch + 1 << "/" << options.epochs << " (loss " << pos.best_val_loss
           << ")";
  } else {
    task.model().train(false);
    save_checkpoint(run.model_path(), task.kind(), task.model_config_yaml(), task.model());
    summary->model_epoch = options.epochs - 1;
    choice << "last epoch " << options.epochs << "/" << options.epochs;
    if (options.select == ModelSelect::kBest) choice << " (no validation data)";
  }
  summary->model_choice = choice.str();
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "select" << YAML::Value << model_select_name(options.select);
  e << YAML::Key << "epoch" << YAML::Value << summary->model_epoch + 1 << YAML::Key << "epochs" << YAML::Value
    << options.epochs;
  if (best) e << YAML::Key << "val_loss" << YAML::Value << pos.best_val_loss;
  e << YAML::EndMap;
  std::ofstream(run.file("model.yaml")) << "# The weights in " << run.model_path() << " (1-based epochs)\n"
                                        << e.c_str() << "\n";
  run.log("wrote " + run.model_path() + ": " + summary->model_choice +
              " (select: " + model_select_name(options.select) + ")",
          false);
}

}  // namespace

TrainLoopSummary run_train_loop(TrainTask& task, const TrainLoopOptions& options, const LrSchedule& schedule,
                                RunFolder& run, bool resume, const std::atomic<bool>* stop, const Replicas* replicas) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const std::int64_t n = task.train_rows();
  VG_CHECK(n >= 2, "train " << task.kind() << ": " << n << " training examples, need at least 2");
  if (replicas) check_replica_rows(task, options, n, replicas->size());
  task.tape().set_replicas(replicas);
  const bool writer = !replicas || replicas->rank() == 0;
  VG_CHECK(writer == run.writer(), "train: the run folder's writer must be rank 0 of the replicas");
  const std::int64_t per_epoch = batches_per_epoch(n, options.batch_size);
  const std::vector<std::string> val_cols = task.val_columns();

  TrainPosition pos = start_position(task, run, resume);
  std::vector<std::string> columns = metrics_columns(val_cols);
  std::unique_ptr<CsvLog> csv;
  written_by_rank0(replicas, [&] {
    if (!resume) std::remove(run.metrics_path().c_str());
    csv = std::make_unique<CsvLog>(run.metrics_path(), columns);
    csv->drop_rows_after("epoch", pos.epoch - 1);
  });
  const std::unique_ptr<Progress> progress = make_progress(task, options, per_epoch, pos, writer);

  TrainLoopSummary summary;
  EpochLoop loop{task, options, run, stop, replicas, n, per_epoch, val_cols, pos, csv.get(), progress.get()};
  bool stopped = false;
  for (int epoch = pos.epoch; epoch < options.epochs && !stopped; ++epoch) {
    const double lr = schedule.lr(epoch);
    task.optimizer().set_lr(lr);
    task.model().train(true);
    const std::vector<std::int64_t> order = epoch_order(n, options.seed, epoch);
    const auto te = std::chrono::steady_clock::now();
    if (!train_epoch(loop, epoch, lr, order)) {
      stopped = true;
      break;
    }
    const double train_loss = pos.loss_rows > 0 ? pos.loss_sum / static_cast<double>(pos.loss_rows) : 0.0;
    summary.last_train_loss = train_loss;
    next_epoch(loop, epoch);
    // Rank 0 alone validates (the replicas' models are equal) and writes the epoch's files.
    written_by_rank0(replicas, [&] {
      const std::vector<double> val = validate_epoch(loop, epoch);
      const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - te).count();
      log_epoch(loop, epoch, lr, train_loss, val, secs);
      save_epoch(loop);
    });
  }
  summary.epochs_done = pos.epoch;
  summary.best_val_loss = pos.best_val_loss;
  summary.best_epoch = pos.best_epoch;
  summary.interrupted = stopped;
  summary.completed = !stopped && pos.epoch >= options.epochs;
  if (summary.completed) written_by_rank0(replicas, [&] { write_final_model(task, run, options, pos, &summary); });
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress->finish(summary.str());
  return summary;
}

}  // namespace voxgrasp
