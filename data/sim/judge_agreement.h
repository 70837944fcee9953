// Agreement of two judges on the same grasps (the quasi-static simulator and the MuJoCo physics
// judge): the 2×2 counts, the fraction of grasps they agree on, and Cohen's κ = (p_o − p_e) /
// (1 − p_e), p_e the agreement expected by chance from each judge's own held rate.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace voxgrasp {

struct JudgeAgreement {
  std::int64_t both_held = 0;          // held by both
  std::int64_t quasi_static_only = 0;  // held quasi-statically, not in MuJoCo
  std::int64_t mujoco_only = 0;        // held in MuJoCo only
  std::int64_t neither = 0;

  void add(bool quasi_static_held, bool mujoco_held);
  std::int64_t pairs() const { return both_held + quasi_static_only + mujoco_only + neither; }
  double quasi_static_rate() const;  // held fraction by the quasi-static judge (0 without pairs)
  double mujoco_rate() const;
  double agreement() const;  // (both_held + neither) / pairs (0 without pairs)
  // False without pairs or when p_e = 1 (both judges give one and the same verdict to every
  // grasp: κ is 0/0).
  bool kappa_defined() const;
  double kappa() const;  // 0 when undefined
  // "N grasps: agreement 0.810, kappa 0.520; held quasi-static 0.400, MuJoCo 0.350"
  std::string str() const;
};

// pairs: (held by the quasi-static simulator, held by MuJoCo), one per grasp judged by both.
JudgeAgreement judge_agreement(const std::vector<std::pair<bool, bool>>& pairs);

}  // namespace voxgrasp
