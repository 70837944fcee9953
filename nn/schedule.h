// Learning-rate schedules by epoch (0-based): constant, step (× gamma every step_size epochs),
// multi-step (× gamma at each milestone). The paper's schedules: autoencoder lr 1e-3 × 0.1 at
// epochs 20 and 80; classifier and MDN lr 1e-3 × 0.1 every 30 epochs.
//
//   MultiStepLr sched(1e-3, {20, 80}, 0.1);
//   for (int epoch = 0; epoch < 100; ++epoch) { opt.set_lr(sched.lr(epoch)); ... }
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace voxgrasp {

class LrSchedule {
 public:
  virtual ~LrSchedule() = default;
  virtual double lr(int epoch) const = 0;
  virtual std::string str() const = 0;
};

class ConstantLr : public LrSchedule {
 public:
  explicit ConstantLr(double base_lr);
  double lr(int epoch) const override { return base_; }
  std::string str() const override;

 private:
  double base_;
};

// lr = base · gamma^floor(epoch / step_size).
class StepLr : public LrSchedule {
 public:
  StepLr(double base_lr, int step_size, double gamma = 0.1);
  double lr(int epoch) const override;
  std::string str() const override;

 private:
  double base_, gamma_;
  int step_;
};

// lr = base · gamma^(number of milestones <= epoch).
class MultiStepLr : public LrSchedule {
 public:
  MultiStepLr(double base_lr, std::vector<int> milestones, double gamma = 0.1);
  double lr(int epoch) const override;
  std::string str() const override;

 private:
  double base_, gamma_;
  std::vector<int> milestones_;
};

// From YAML: {lr: 1e-3, schedule: step, step_size: 30, gamma: 0.1} or
// {lr: 1e-3, schedule: multistep, milestones: [20, 80], gamma: 0.1} or {lr: 1e-3} (constant).
// Keys other than lr, schedule, step_size, milestones, gamma are ignored (they belong to the
// optimizer section the caller reads).
std::unique_ptr<LrSchedule> lr_schedule_from_yaml(const YAML::Node& node);

}  // namespace voxgrasp
