// Shared fixtures of the training tests: a temp folder, tiny network configs and jobs.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>

#include "nn/checkpoint.h"
#include "nn/model_config.h"
#include "nn/voxel_autoencoder.h"
#include "toy_data.h"
#include "train/train_job.h"

namespace voxgrasp::test {

namespace fs = std::filesystem;

// A 32³ autoencoder with 2-channel convolutions: fast enough for tests.
inline const char* kTinyAutoencoderYaml =
    "encoder: {grid: 32, channels: [2, 2, 2, 2], fc: 8, latent: 6, seed: 1}\n"
    "decoder: {channels: [2, 2, 2, 2], seed: 2}\n";
inline const char* kTinyClassifierYaml = "{object_widths: [8, 6], config_widths: [8, 4], head_widths: [8, 4]}";
inline const char* kTinyMdnYaml = "{object_widths: [8, 6], components: 2}";

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("vg_train_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // An (untrained) tiny autoencoder checkpoint to serve as the frozen encoder.
  std::string write_tiny_autoencoder() {
    const std::string p = path("encoder/autoencoder.h5");
    fs::create_directories(dir_ / "encoder");
    VoxelAutoencoder<float> ae(autoencoder_config_from_yaml(std::string(kTinyAutoencoderYaml)));
    save_checkpoint(p, "autoencoder", ae.config_yaml(), ae);
    return p;
  }

  TrainJob job(const std::string& model, const std::string& data, const std::string& out, int epochs) {
    TrainJob j;
    j.model = model;
    j.data = data;
    j.out = out;
    j.loop.epochs = epochs;
    j.loop.batch_size = 16;
    j.loop.seed = 5;
    j.loop.progress = false;
    j.split.test_fraction = 0.2;
    j.split.val_fraction = 0.15;
    j.config_yaml = "model: " + model + "\n";
    if (model == "autoencoder") {
      j.network_yaml = kTinyAutoencoderYaml;
      j.optimizer.type = "sgd";
      j.optimizer.lr = 0.05;
      j.optimizer.schedule = "multistep";
      j.optimizer.milestones = {2};
    } else if (model == "classifier" || model == "mdn") {
      j.network_yaml = model == "classifier" ? kTinyClassifierYaml : kTinyMdnYaml;
      j.optimizer.type = "adam";
      j.optimizer.lr = 1e-2;
      j.optimizer.schedule = "step";
      j.optimizer.step_size = 2;
      j.optimizer.gamma = 0.5;
    }
    return j;
  }

  fs::path dir_;
};

// Every tensor of two checkpoint files equal, bit for bit.
inline ::testing::AssertionResult same_tensors(const std::string& a, const std::string& b) {
  auto ta = load_tensors<float>(a, "");
  auto tb = load_tensors<float>(b, "");
  if (ta.size() != tb.size())
    return ::testing::AssertionFailure() << a << " has " << ta.size() << " tensors, " << b << " has " << tb.size();
  for (const auto& [name, t] : ta) {
    auto it = tb.find(name);
    if (it == tb.end()) return ::testing::AssertionFailure() << b << " lacks '" << name << "'";
    if (it->second.shape() != t.shape() ||
        std::memcmp(it->second.data(), t.data(), sizeof(float) * static_cast<size_t>(t.size())) != 0)
      return ::testing::AssertionFailure() << "tensor '" << name << "' differs between " << a << " and " << b;
  }
  return ::testing::AssertionSuccess();
}

// Every tensor of two checkpoint files within `tol` relative (|a − b| ≤ tol · max(1, |a|)); the
// largest relative difference goes to *max_diff when given.
inline ::testing::AssertionResult close_tensors(const std::string& a, const std::string& b, double tol,
                                                double* max_diff = nullptr) {
  auto ta = load_tensors<float>(a, "");
  auto tb = load_tensors<float>(b, "");
  if (ta.size() != tb.size())
    return ::testing::AssertionFailure() << a << " has " << ta.size() << " tensors, " << b << " has " << tb.size();
  double worst = 0.0;
  std::string worst_name;
  for (const auto& [name, t] : ta) {
    auto it = tb.find(name);
    if (it == tb.end()) return ::testing::AssertionFailure() << b << " lacks '" << name << "'";
    if (it->second.shape() != t.shape())
      return ::testing::AssertionFailure() << "tensor '" << name << "' shapes differ";
    for (Index i = 0; i < t.size(); ++i) {
      const double d = std::abs(static_cast<double>(t[i]) - it->second[i]) / std::max(1.0, std::abs(double(t[i])));
      if (!(d <= worst)) {
        worst = d;
        worst_name = name;
      }
    }
  }
  if (max_diff) *max_diff = worst;
  if (!(worst <= tol))
    return ::testing::AssertionFailure() << "tensor '" << worst_name << "' differs by " << worst << " (relative) > "
                                         << tol << " between " << a << " and " << b;
  return ::testing::AssertionSuccess();
}

}  // namespace voxgrasp::test
