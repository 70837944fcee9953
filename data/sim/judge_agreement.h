// Agreement of two judges on the same grasps (the quasi-static simulator and the MuJoCo physics
// judge): the 2×2 confusion counts, the fraction of grasps they agree on, and Cohen's κ (the
// agreement beyond what their two success rates give by chance).
#pragma once

#include <cstdint>
#include <string>

namespace voxgrasp {

struct JudgeAgreement {
  std::int64_t both_held = 0;          // held by both
  std::int64_t only_quasi_static = 0;  // held quasi-statically, not in MuJoCo
  std::int64_t only_mujoco = 0;        // held in MuJoCo only
  std::int64_t neither = 0;

  void add(bool quasi_static_held, bool mujoco_held);
  void add(const JudgeAgreement& other);
  std::int64_t total() const { return both_held + only_quasi_static + only_mujoco + neither; }
  double quasi_static_rate() const;  // held fraction by the quasi-static judge (0 when empty)
  double mujoco_rate() const;
  double agreement() const;  // (both_held + neither) / total (0 when empty)
  // Cohen's κ = (p_o − p_e) / (1 − p_e), p_e from the two judges' rates; 1 when p_e = 1 and they
  // agree on everything, 0 when empty.
  double kappa() const;
  // "N grasps: agreement 0.81, kappa 0.52; held quasi-static 0.40, MuJoCo 0.35"
  std::string str() const;
};

}  // namespace voxgrasp
