// Shared test helper: a models folder (the layout `voxgrasp plan` and `voxgrasp benchmark` read)
// with small random-weight classifier.h5 and mdn.h5 for 32³ grids.
#pragma once

#include <filesystem>

#include "nn/checkpoint.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"

namespace voxgrasp::test {

inline void write_random_plan_models(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  GraspNetConfig gc = GraspNetConfig::small();
  gc.encoder.grid = 32;
  GraspSuccessNet<float> net(gc);
  save_checkpoint((dir / "classifier.h5").string(), GraspSuccessNet<float>::kKind, net.config_yaml(), net);
  MdnConfig mc = MdnConfig::small();
  mc.encoder.grid = 32;
  Mdn<float> mdn(mc);
  save_checkpoint((dir / "mdn.h5").string(), Mdn<float>::kKind, mdn.config_yaml(), mdn);
}

}  // namespace voxgrasp::test
