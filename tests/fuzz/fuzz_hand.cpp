// Fuzzes the hand description (HandModel::from_strings, data/hand/hand_model.h): the URDF text,
// then a line "#--hand-yaml", then the hand YAML; an accepted hand's YAML also goes to
// load_heuristic_planner_options (through a temporary file). voxgrasp::Error is the expected rejection;
// anything else escaping, a crash or a sanitizer report is a finding. An accepted hand must place
// its links at finite poses for joint angles inside its limits.
#include <console_bridge/console.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include <Eigen/Geometry>

#include "core/error.h"
#include "data/hand/hand_model.h"
#include "data/hand/heuristic_planner.h"
#include "tests/fuzz/fuzz_input.h"

namespace {

const std::string kSeparator = "\n#--hand-yaml\n";

// Aborts (a finding) unless every link and shape pose of `hand` is finite at joint angles q.
void expect_finite_poses(const voxgrasp::HandModel& hand, const Eigen::VectorXd& q) {
  voxgrasp::HandWorkspace ws;
  hand.forward_kinematics(Eigen::Isometry3d::Identity(), q, &ws);
  for (const auto& t : ws.link_poses)
    if (!t.matrix().allFinite()) std::abort();
  for (const auto& t : ws.shape_poses)
    if (!t.matrix().allFinite()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);  // urdfdom's parse messages
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const size_t split = text.find(kSeparator);
  const std::string urdf = text.substr(0, split);
  const std::string yaml = split == std::string::npos ? std::string() : text.substr(split + kSeparator.size());
  try {
    const auto hand = voxgrasp::HandModel::from_strings(urdf, yaml, "<fuzz>");
    const Eigen::VectorXd lower = hand->lower_limits(), upper = hand->upper_limits();
    expect_finite_poses(*hand, lower);
    expect_finite_poses(*hand, upper);
    expect_finite_poses(*hand, 0.5 * (lower + upper));
    for (const auto& s : hand->shapes())
      if (!std::isfinite(s.bounding_radius) || s.bounding_radius < 0) std::abort();
    for (const auto& f : hand->fingers())
      for (double speed : f.speeds)
        if (!std::isfinite(speed) || speed <= 0) std::abort();
    for (const auto& p : hand->preshape())
      if (!std::isfinite(p.lower) || !std::isfinite(p.upper)) std::abort();
    const voxgrasp::PalmFrame& palm = hand->palm();
    for (const Eigen::Vector3d& v : {palm.normal, palm.fingers, palm.thumb})
      if (!v.allFinite() || std::abs(v.norm() - 1.0) > 1e-9) std::abort();
    if (!palm.center.allFinite()) std::abort();
    const std::string path =
        voxgrasp::fuzz::write_temp_file(reinterpret_cast<const uint8_t*>(yaml.data()), yaml.size(), ".yaml");
    voxgrasp::load_heuristic_planner_options(path, *hand);
  } catch (const voxgrasp::Error&) {
  }
  return 0;
}
