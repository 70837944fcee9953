// Judge agreement statistics; see judge_agreement.h.
#include "data/sim/judge_agreement.h"

#include <cstdio>

namespace voxgrasp {

void JudgeAgreement::add(bool quasi_static_held, bool mujoco_held) {
  if (quasi_static_held && mujoco_held) ++both_held;
  else if (quasi_static_held) ++quasi_static_only;
  else if (mujoco_held) ++mujoco_only;
  else ++neither;
}

double JudgeAgreement::quasi_static_rate() const {
  return pairs() > 0 ? static_cast<double>(both_held + quasi_static_only) / pairs() : 0.0;
}

double JudgeAgreement::mujoco_rate() const {
  return pairs() > 0 ? static_cast<double>(both_held + mujoco_only) / pairs() : 0.0;
}

double JudgeAgreement::agreement() const {
  return pairs() > 0 ? static_cast<double>(both_held + neither) / pairs() : 0.0;
}

namespace {

double chance_agreement(const JudgeAgreement& a) {
  const double q = a.quasi_static_rate(), m = a.mujoco_rate();
  return q * m + (1.0 - q) * (1.0 - m);
}

}  // namespace

bool JudgeAgreement::kappa_defined() const { return pairs() > 0 && chance_agreement(*this) < 1.0 - 1e-12; }

double JudgeAgreement::kappa() const {
  if (!kappa_defined()) return 0.0;
  const double chance = chance_agreement(*this);
  return (agreement() - chance) / (1.0 - chance);
}

std::string JudgeAgreement::str() const {
  char kappa_text[32] = "-";
  if (kappa_defined()) std::snprintf(kappa_text, sizeof kappa_text, "%.3f", kappa());
  char buf[192];
  std::snprintf(buf, sizeof buf, "%lld grasps: agreement %.3f, kappa %s; held quasi-static %.3f, MuJoCo %.3f",
                static_cast<long long>(pairs()), agreement(), kappa_text, quasi_static_rate(), mujoco_rate());
  return buf;
}

JudgeAgreement judge_agreement(const std::vector<std::pair<bool, bool>>& pairs) {
  JudgeAgreement a;
  for (const auto& [qs, mj] : pairs) a.add(qs, mj);
  return a;
}

}  // namespace voxgrasp
