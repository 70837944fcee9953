// Learning-rate schedules.
#include "nn/schedule.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"

namespace voxgrasp {
namespace {
void check_base(double lr, const char* who) {
  VG_CHECK(lr >= 0.0 && std::isfinite(lr), who << ": lr " << lr << ", expected >= 0");
}
}  // namespace

ConstantLr::ConstantLr(double base_lr) : base_(base_lr) { check_base(base_lr, "constant lr"); }

std::string ConstantLr::str() const {
  std::ostringstream os;
  os << "constant lr " << base_;
  return os.str();
}

StepLr::StepLr(double base_lr, int step_size, double gamma) : base_(base_lr), gamma_(gamma), step_(step_size) {
  check_base(base_lr, "step lr");
  VG_CHECK(step_size > 0, "step lr: step_size " << step_size << ", expected > 0");
  VG_CHECK(gamma > 0.0, "step lr: gamma " << gamma << ", expected > 0");
}

double StepLr::lr(int epoch) const { return base_ * std::pow(gamma_, std::max(epoch, 0) / step_); }

std::string StepLr::str() const {
  std::ostringstream os;
  os << "lr " << base_ << " x" << gamma_ << " every " << step_ << " epochs";
  return os.str();
}

MultiStepLr::MultiStepLr(double base_lr, std::vector<int> milestones, double gamma)
    : base_(base_lr), gamma_(gamma), milestones_(std::move(milestones)) {
  check_base(base_lr, "multistep lr");
  VG_CHECK(gamma > 0.0, "multistep lr: gamma " << gamma << ", expected > 0");
  VG_CHECK(std::is_sorted(milestones_.begin(), milestones_.end()), "multistep lr: milestones must be increasing");
}

double MultiStepLr::lr(int epoch) const {
  const auto passed = std::upper_bound(milestones_.begin(), milestones_.end(), epoch) - milestones_.begin();
  return base_ * std::pow(gamma_, static_cast<double>(passed));
}

std::string MultiStepLr::str() const {
  std::ostringstream os;
  os << "lr " << base_ << " x" << gamma_ << " at epochs";
  for (int m : milestones_) os << " " << m;
  return os.str();
}

std::unique_ptr<LrSchedule> lr_schedule_from_yaml(const YAML::Node& node) {
  try {
    const double lr = node["lr"] ? node["lr"].as<double>() : 1e-3;
    const std::string kind = node["schedule"] ? node["schedule"].as<std::string>() : "constant";
    const double gamma = node["gamma"] ? node["gamma"].as<double>() : 0.1;
    if (kind == "constant") return std::make_unique<ConstantLr>(lr);
    if (kind == "step") {
      VG_CHECK(node["step_size"], "lr schedule 'step' needs step_size");
      return std::make_unique<StepLr>(lr, node["step_size"].as<int>(), gamma);
    }
    if (kind == "multistep") {
      VG_CHECK(node["milestones"], "lr schedule 'multistep' needs milestones");
      return std::make_unique<MultiStepLr>(lr, node["milestones"].as<std::vector<int>>(), gamma);
    }
    VG_FAIL("lr schedule '" << kind << "' is unknown, expected constant, step or multistep");
  } catch (const YAML::Exception& e) {
    VG_FAIL("lr schedule: " << e.what());
  }
}

}  // namespace voxgrasp
