// Judge names.
#include "data/sim/judge_choice.h"

#include "core/error.h"

namespace voxgrasp {

JudgeChoice judge_choice_from_string(const std::string& name, const std::string& what) {
  if (name == "quasi_static") return JudgeChoice::kQuasiStatic;
  if (name == "mujoco") return JudgeChoice::kMujoco;
  if (name == "both") return JudgeChoice::kBoth;
  throw Error(what + " '" + name + "' (expected quasi_static, mujoco or both)");
}

const char* judge_choice_name(JudgeChoice judge) {
  switch (judge) {
    case JudgeChoice::kQuasiStatic: return "quasi_static";
    case JudgeChoice::kMujoco: return "mujoco";
    case JudgeChoice::kBoth: return "both";
  }
  return "?";
}

}  // namespace voxgrasp
