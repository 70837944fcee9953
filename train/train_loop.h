// The epoch loop shared by the network trainers (autoencoder, classifier, MDN): learning-rate
// schedule by epoch, shuffle order from Rng::stream(seed, epoch) (never a running generator),
// mini-batches, validation, the per-epoch CSV row and curves, a checkpoint every epoch, and
// stopping at a batch boundary when asked (SIGINT). A resumed run continues from the last
// checkpoint — mid-epoch when it was stopped mid-epoch — and reaches the same final model,
// bitwise, as an uninterrupted run with the same seed and thread count.
//
// The checkpoint (checkpoints/last.h5, kind "train/<model kind>") holds every model parameter and
// buffer as "model:<name>", the optimizer state as "optim:0000", ..., and in its config_yaml the
// loop position (epoch, batch), the optimizer step count, the partial epoch loss, the best
// validation loss and the model's own config.
//
// Data parallel (`replicas`: MPI ranks under `train --mpi`): every replica runs this loop on the
// same model; replica r of n computes the rows [⌊r·b/n⌋, ⌊(r+1)·b/n⌋) of each batch of b rows,
// the gradients of (its rows / b) × its mean loss are summed over the replicas (so they are the
// gradients of the whole batch's mean loss) and every replica takes the same optimizer step.
// Batch norm's statistics are the whole batch's (the tape sums them over the replicas). Rank 0
// validates and writes every file (checkpoints, metrics, curves, model, log); the checkpoint
// holds nothing of the replica count, so a run resumes at any count. Every batch must give every
// replica a row.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "core/replicas.h"
#include "core/tape.h"
#include "nn/module.h"
#include "nn/schedule.h"
#include "train/optimizer_settings.h"
#include "train/run_folder.h"

namespace voxgrasp {

// Which weights become the model (run.model_path()) when training completes.
enum class ModelSelect {
  kBest,  // the epoch with the lowest validation loss (checkpoints/best.h5); the last without validation data
  kLast,  // the last epoch's
};
const char* model_select_name(ModelSelect s);  // "best", "last"
// Throws "<what> is 'x', expected best or last" for any other name.
ModelSelect parse_model_select(const std::string& name, const std::string& what = "train: select");

struct TrainLoopOptions {
  int epochs = 1;
  int batch_size = 64;
  std::uint64_t seed = 0;  // shuffle of epoch e: Rng::stream(seed, e)
  bool progress = true;    // progress bar / lines on stderr
  // Stop (as if interrupted) after this many batches in this call; -1: never. For tests.
  std::int64_t stop_after_batches = -1;
  ModelSelect select = ModelSelect::kBest;

  bool IsValid(std::string* why) const;
  void validate() const;
};

// One model's training, as the loop sees it.
class TrainTask {
 public:
  virtual ~TrainTask() = default;
  virtual std::string kind() const = 0;         // "autoencoder", "classifier", "mdn"
  virtual std::int64_t train_rows() const = 0;  // training examples
  virtual Module<float>& model() = 0;
  virtual Optimizer<float>& optimizer() = 0;
  virtual std::string model_config_yaml() const = 0;
  // The parameter gradients (zeroed first) of weight × the mean loss over training examples
  // `batch` (indices in [0, train_rows())), model in training mode, on tape(); returns the mean
  // loss (unweighted). The loop then steps optimizer(). weight is 1 for a whole batch, the
  // slice's share of the batch (rows / batch rows) for one data-parallel replica.
  virtual double batch_gradients(const std::vector<std::int64_t>& batch, double weight) = 0;
  // The tape batch_gradients records on (the loop gives it the replicas, if any).
  virtual Tape<float>& tape() = 0;
  // Validation metric names; the first is a loss (lower is better) that picks best.h5. Empty when
  // there is no validation data.
  virtual std::vector<std::string> val_columns() const = 0;
  // The metrics on the validation data (model in eval mode), same order as val_columns().
  virtual std::vector<double> validate() = 0;
};

struct TrainLoopSummary {
  bool completed = false;    // every epoch ran
  bool interrupted = false;  // stopped at a batch boundary; resume with --resume
  int epochs_done = 0;       // complete epochs
  double last_train_loss = 0.0;
  double best_val_loss = 0.0;  // NaN when there is no validation data
  int best_epoch = -1;         // 0-based; -1 without validation data
  int model_epoch = -1;        // 0-based epoch whose weights are the model; -1 until it is written
  std::string model_choice;    // "best validation epoch 9/90 (loss 0.34)" or "last epoch 90/90"
  double seconds = 0.0;
  std::string str() const;
};

// Runs (or, with resume, continues from run.last_checkpoint()) the loop. On completion writes the
// model chosen by options.select to run.model_path(), logs the choice and records it in
// run.file("model.yaml") (select, epoch, epochs, val_loss). `stop` (may be null) is polled between
// batches (with replicas: any replica's stop stops them all at the same batch). `replicas` null:
// this process trains alone.
TrainLoopSummary run_train_loop(TrainTask& task, const TrainLoopOptions& options, const LrSchedule& schedule,
                                RunFolder& run, bool resume, const std::atomic<bool>* stop,
                                const Replicas* replicas = nullptr);

// tape.backward(loss) seeded with `weight` instead of 1 (exactly backward(loss) for weight 1).
void backward_weighted(Tape<float>& tape, const Var<float>& loss, double weight);

// Saves / loads the loop checkpoint format described above (kind "train/<task kind>").
struct TrainPosition {
  int epoch = 0;           // the epoch to run next (or being run)
  std::int64_t batch = 0;  // the next batch of that epoch
  long steps = 0;          // optimizer steps so far
  double loss_sum = 0.0;   // Σ batch loss × batch rows over the epoch's finished batches
  std::int64_t loss_rows = 0;
  double best_val_loss = 0.0;
  int best_epoch = -1;
};
void save_train_checkpoint(const std::string& path, TrainTask& task, const TrainPosition& pos);
TrainPosition load_train_checkpoint(const std::string& path, TrainTask& task);

// The training examples' shuffle order for an epoch: a permutation of [0, n).
std::vector<std::int64_t> epoch_order(std::int64_t n, std::uint64_t seed, int epoch);

}  // namespace voxgrasp
