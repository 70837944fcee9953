#include "train/optimizer_settings.h"

#include <cmath>

#include "core/error.h"

namespace voxgrasp {

bool OptimizerSettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (type != "sgd" && type != "adam") return fail("optimizer.type is '" + type + "', expected sgd or adam");
  if (!(lr > 0)) return fail("optimizer.lr must be > 0");
  if (!(momentum >= 0 && momentum < 1)) return fail("optimizer.momentum must be in [0, 1)");
  if (nesterov && momentum == 0) return fail("optimizer.nesterov needs momentum > 0");
  if (!(beta1 >= 0 && beta1 < 1 && beta2 >= 0 && beta2 < 1)) return fail("optimizer.beta1/beta2 must be in [0, 1)");
  if (!(eps > 0)) return fail("optimizer.eps must be > 0");
  if (!(weight_decay >= 0)) return fail("optimizer.weight_decay must be >= 0");
  if (decoupled && type != "adam") return fail("optimizer.decoupled (AdamW) needs type adam");
  if (schedule != "constant" && schedule != "step" && schedule != "multistep")
    return fail("optimizer.schedule is '" + schedule + "', expected constant, step or multistep");
  if (schedule == "step" && step_size < 1) return fail("optimizer.step_size must be >= 1");
  if (!(gamma > 0)) return fail("optimizer.gamma must be > 0");
  return true;
}

void OptimizerSettings::validate() const {
  std::string why;
  VG_CHECK(IsValid(&why), why);
}

std::unique_ptr<LrSchedule> OptimizerSettings::make_schedule() const {
  validate();
  if (schedule == "step") return std::make_unique<StepLr>(lr, step_size, gamma);
  if (schedule == "multistep") return std::make_unique<MultiStepLr>(lr, milestones, gamma);
  return std::make_unique<ConstantLr>(lr);
}

std::unique_ptr<Optimizer<float>> make_training_optimizer(const OptimizerSettings& s,
                                                          std::vector<Parameter<float>*> params) {
  s.validate();
  if (s.type == "sgd") {
    SgdOptions o;
    o.lr = s.lr;
    o.momentum = s.momentum;
    o.nesterov = s.nesterov;
    o.weight_decay = s.weight_decay;
    return std::make_unique<Sgd<float>>(std::move(params), o);
  }
  AdamOptions o;
  o.lr = s.lr;
  o.beta1 = s.beta1;
  o.beta2 = s.beta2;
  o.eps = s.eps;
  o.weight_decay = s.weight_decay;
  o.decoupled = s.decoupled;
  return std::make_unique<Adam<float>>(std::move(params), o);
}

}  // namespace voxgrasp
