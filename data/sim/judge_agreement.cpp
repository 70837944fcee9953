// Judge agreement statistics; see judge_agreement.h.
#include "data/sim/judge_agreement.h"

#include <cstdio>

namespace voxgrasp {

void JudgeAgreement::add(bool quasi_static_held, bool mujoco_held) {
  if (quasi_static_held && mujoco_held) ++both_held;
  else if (quasi_static_held) ++only_quasi_static;
  else if (mujoco_held) ++only_mujoco;
  else ++neither;
}

void JudgeAgreement::add(const JudgeAgreement& o) {
  both_held += o.both_held;
  only_quasi_static += o.only_quasi_static;
  only_mujoco += o.only_mujoco;
  neither += o.neither;
}

double JudgeAgreement::quasi_static_rate() const {
  return total() > 0 ? static_cast<double>(both_held + only_quasi_static) / total() : 0.0;
}

double JudgeAgreement::mujoco_rate() const {
  return total() > 0 ? static_cast<double>(both_held + only_mujoco) / total() : 0.0;
}

double JudgeAgreement::agreement() const {
  return total() > 0 ? static_cast<double>(both_held + neither) / total() : 0.0;
}

double JudgeAgreement::kappa() const {
  if (total() == 0) return 0.0;
  const double a = quasi_static_rate(), b = mujoco_rate();
  const double expected = a * b + (1.0 - a) * (1.0 - b);
  if (expected >= 1.0) return agreement() >= 1.0 ? 1.0 : 0.0;
  return (agreement() - expected) / (1.0 - expected);
}

std::string JudgeAgreement::str() const {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%lld grasps: agreement %.3f, kappa %.3f; held quasi-static %.3f, MuJoCo %.3f",
                static_cast<long long>(total()), agreement(), kappa(), quasi_static_rate(), mujoco_rate());
  return buf;
}

}  // namespace voxgrasp
