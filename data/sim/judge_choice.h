// Which judge grades a grasp: the quasi-static simulator (grasp_simulator.h), the MuJoCo physics
// judge (physics_judge.h), or both side by side.
#pragma once

#include <string>

namespace voxgrasp {

enum class JudgeChoice { kQuasiStatic, kMujoco, kBoth };

// "quasi_static", "mujoco" or "both"; otherwise throws "<what> 'x' (expected quasi_static, ...)".
JudgeChoice judge_choice_from_string(const std::string& name, const std::string& what);
const char* judge_choice_name(JudgeChoice judge);
inline bool uses_quasi_static(JudgeChoice j) { return j != JudgeChoice::kMujoco; }
inline bool uses_mujoco(JudgeChoice j) { return j != JudgeChoice::kQuasiStatic; }

}  // namespace voxgrasp
