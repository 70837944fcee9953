// Checkpoints: save → load → identical outputs bit for bit; wrong kind, missing, reshaped or
// extra tensors, truncated and non-HDF5 files each give one clear error.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "nn/checkpoint.h"
#include "nn/gmm.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "nn/optim.h"
#include "nn/voxel_autoencoder.h"
#include "tests/expect_error.h"

namespace voxgrasp {
namespace {

namespace fs = std::filesystem;

std::string temp_path(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("voxgrasp_test_nn_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

TensorF random_tensor(const Shape& s, std::uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  TensorF t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = static_cast<float>(rng.uniform(lo, hi));
  return t;
}

TensorF voxels(Index b, std::uint64_t seed) {
  Rng rng(seed);
  TensorF t(Shape{b, 1, 12, 12, 12});
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.bernoulli(0.3) ? 1.0f : 0.0f;
  return t;
}

bool bitwise_equal(const TensorF& a, const TensorF& b) {
  return a.shape() == b.shape() && std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<size_t>(a.size())) == 0;
}

// A small autoencoder with a few training steps (so batch-norm running statistics are non-trivial).
std::unique_ptr<VoxelAutoencoder<float>> trained_autoencoder() {
  auto ae = std::make_unique<VoxelAutoencoder<float>>(AutoencoderConfig::small());
  SgdOptions so;
  so.lr = 0.05;
  so.momentum = 0.9;
  Sgd<float> opt(ae->parameters(), so);
  TapeF tape;
  const TensorF x = voxels(4, 1);
  for (int i = 0; i < 3; ++i) {
    tape.clear();
    opt.zero_grad();
    tape.backward(ae->loss(tape.constant(x), tape.constant(x)));
    opt.step();
  }
  return ae;
}

// Eval-mode output on `tape` (cleared first). Outputs to be compared bit for bit are computed on
// the same tape, so the activations live in the same (reused) buffers: core's vectorised
// transcendental ops (ELU, ...) currently give last-bit differences depending on the buffer's
// address alignment, which is not what these tests are about.
TapeF& shared_tape() {
  static TapeF tape;
  return tape;
}

TensorF eval_output(VoxelAutoencoder<float>& ae, const TensorF& x) {
  ae.eval();
  TapeF& tape = shared_tape();
  tape.clear();
  NoGradGuard<float> ng(tape);
  return ae.forward(tape.constant(x)).value();
}

// Every parameter and buffer of b equals a's bit for bit.
void expect_same_state(Module<float>& a, Module<float>& b) {
  auto pa = a.parameters(), pb = b.parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i]->name, pb[i]->name);
    EXPECT_TRUE(bitwise_equal(pa[i]->value, pb[i]->value)) << pa[i]->name;
  }
  auto ba = a.buffers(), bb = b.buffers();
  ASSERT_EQ(ba.size(), bb.size());
  for (size_t i = 0; i < ba.size(); ++i) EXPECT_TRUE(bitwise_equal(ba[i]->value, bb[i]->value)) << ba[i]->name;
}

TEST(Checkpoint, AutoencoderRoundTripIsBitExact) {
  auto ae = trained_autoencoder();
  const std::string path = temp_path("ae.h5");
  save_checkpoint(path, VoxelAutoencoder<float>::kKind, ae->config_yaml(), *ae);
  const CheckpointInfo info = read_checkpoint_info(path);
  EXPECT_EQ(info.kind, "autoencoder");
  EXPECT_EQ(info.format_version, kCheckpointFormatVersion);
  EXPECT_EQ(info.names.size(), ae->parameters().size() + ae->buffers().size());
  // Rebuild from the stored config with another seed, so the weights must come from the file.
  AutoencoderConfig cfg = autoencoder_config_from_yaml(info.config_yaml);
  cfg.encoder.seed = 99;
  cfg.decoder.seed = 98;
  VoxelAutoencoder<float> back(cfg);
  const TensorF x = voxels(2, 7);
  EXPECT_FALSE(bitwise_equal(eval_output(*ae, x), eval_output(back, x)));
  load_checkpoint(path, VoxelAutoencoder<float>::kKind, back);
  expect_same_state(*ae, back);
  EXPECT_TRUE(bitwise_equal(eval_output(*ae, x), eval_output(back, x)));
  // Buffers came back too.
  const auto* rv = back.find_buffer("encoder.conv1_norm.running_var");
  ASSERT_NE(rv, nullptr);
  EXPECT_TRUE(bitwise_equal(rv->value, ae->find_buffer("encoder.conv1_norm.running_var")->value));
  std::vector<std::string> roles(info.roles.begin(), info.roles.end());
  EXPECT_NE(std::find(roles.begin(), roles.end(), "buffer"), roles.end());
}

TEST(Checkpoint, ClassifierAndMdnRoundTripsAreBitExact) {
  GraspSuccessNet<float> net(GraspNetConfig::small());
  // Non-trivial input statistics, so that the round trip must carry them.
  const Index object_dim = net.config().encoder.latent + net.config().condition_dim();
  net.set_statistics(random_tensor(Shape{object_dim}, 11), random_tensor(Shape{object_dim}, 12, 0.5, 2.0),
                     random_tensor(Shape{14}, 13), random_tensor(Shape{14}, 14, 0.01, 2.0));
  Mdn<float> mdn(MdnConfig::small());
  const Index mdn_obj = mdn.config().encoder.latent + mdn.config().condition_dim();
  mdn.set_statistics(random_tensor(Shape{mdn_obj}, 15), random_tensor(Shape{mdn_obj}, 16, 0.5, 2.0),
                     random_tensor(Shape{14}, 17), random_tensor(Shape{14}, 18, 0.01, 2.0));
  const std::string pc = temp_path("clf.h5"), pm = temp_path("mdn.h5");
  save_checkpoint(pc, GraspSuccessNet<float>::kKind, net.config_yaml(), net);
  save_checkpoint(pm, Mdn<float>::kKind, mdn.config_yaml(), mdn);
  GraspNetConfig gc = grasp_net_config_from_checkpoint_yaml(read_checkpoint_info(pc).config_yaml);
  gc.seed = 1234;
  GraspSuccessNet<float> net2(gc);
  load_checkpoint(pc, "classifier", net2);
  MdnConfig mc = mdn_config_from_checkpoint_yaml(read_checkpoint_info(pm).config_yaml);
  mc.seed = 4321;
  Mdn<float> mdn2(mc);
  load_checkpoint(pm, "mdn", mdn2);
  const TensorF vox = voxels(3, 2), size = random_tensor(Shape{3, 4}, 3), theta = random_tensor(Shape{3, 14}, 4);
  net.eval();
  net2.eval();
  mdn.eval();
  mdn2.eval();
  expect_same_state(net, net2);
  expect_same_state(mdn, mdn2);
  TapeF& tape = shared_tape();
  tape.clear();
  const TensorF a = net.forward(tape.constant(vox), tape.constant(size), tape.constant(theta)).value();
  tape.clear();
  const TensorF b = net2.forward(tape.constant(vox), tape.constant(size), tape.constant(theta)).value();
  EXPECT_TRUE(bitwise_equal(a, b));
  tape.clear();
  auto oa = mdn.forward(tape.constant(vox), tape.constant(size));
  const TensorF ma = oa.means.value(), la = oa.log_scales.value(), ga = oa.logits.value();
  tape.clear();
  auto ob = mdn2.forward(tape.constant(vox), tape.constant(size));
  EXPECT_TRUE(bitwise_equal(ma, ob.means.value()));
  EXPECT_TRUE(bitwise_equal(la, ob.log_scales.value()));
  EXPECT_TRUE(bitwise_equal(ga, ob.logits.value()));
}

// A config YAML as a checkpoint written before `key` existed has it.
std::string yaml_without(const std::string& yaml, const char* key) {
  YAML::Node n = YAML::Load(yaml);
  n.remove(key);
  return YAML::Dump(n);
}

TEST(Checkpoint, ClassifierConfigWithoutStandardizeKeyLoadsAsBefore) {
  GraspNetConfig old = GraspNetConfig::small();
  old.standardize_inputs = false;
  GraspSuccessNet<float> net(old);
  EXPECT_EQ(net.find_buffer("config.input.mean"), nullptr);
  // A checkpoint written before the key existed: its config YAML has no standardize_inputs.
  const std::string yaml = yaml_without(net.config_yaml(), "standardize_inputs");
  EXPECT_FALSE(grasp_net_config_from_checkpoint_yaml(yaml).standardize_inputs);
  // A training config without the key gets the default: standardised inputs.
  EXPECT_TRUE(grasp_net_config_from_yaml(yaml).standardize_inputs);
  const std::string path = temp_path("old_clf.h5");
  save_checkpoint(path, GraspSuccessNet<float>::kKind, yaml, net);
  GraspSuccessNet<float> back(grasp_net_config_from_checkpoint_yaml(read_checkpoint_info(path).config_yaml));
  load_checkpoint(path, "classifier", back);
  expect_same_state(net, back);
  // Shapes that would fit a standardised classifier: the error is the missing layers.
  const Index object_dim = old.encoder.latent + old.size_dim;
  EXPECT_NE(test::error_message_of([&] {
              back.set_statistics(TensorF(Shape{object_dim}), TensorF::ones(Shape{object_dim}), TensorF(Shape{14}),
                                  TensorF::ones(Shape{14}));
            }).find("needs standardize_inputs: true"),
            std::string::npos);
}

TEST(Checkpoint, MdnConfigWithoutStandardizeKeyLoadsAsBefore) {
  MdnConfig old = MdnConfig::small();
  old.standardize = false;
  Mdn<float> mdn(old);
  EXPECT_EQ(mdn.find_buffer("theta.mean"), nullptr);
  const std::string yaml = yaml_without(mdn.config_yaml(), "standardize");
  EXPECT_FALSE(mdn_config_from_checkpoint_yaml(yaml).standardize);
  EXPECT_TRUE(mdn_config_from_yaml(yaml).standardize);
  const std::string path = temp_path("old_mdn.h5");
  save_checkpoint(path, Mdn<float>::kKind, yaml, mdn);
  Mdn<float> back(mdn_config_from_checkpoint_yaml(read_checkpoint_info(path).config_yaml));
  load_checkpoint(path, "mdn", back);
  expect_same_state(mdn, back);
}

// An MDN that sees only the grasp type round-trips: its narrower object branch is rebuilt from the
// checkpoint's config; a checkpoint written before the key loads as an MDN of the whole object.
TEST(Checkpoint, MdnInputsRoundTrip) {
  MdnConfig c = MdnConfig::small();
  c.inputs = MdnInputs::kType;
  Mdn<float> mdn(c);
  const std::string path = temp_path("type_mdn.h5");
  save_checkpoint(path, Mdn<float>::kKind, mdn.config_yaml(), mdn);
  const MdnConfig read = mdn_config_from_checkpoint_yaml(read_checkpoint_info(path).config_yaml);
  EXPECT_EQ(read.inputs, MdnInputs::kType);
  Mdn<float> back(read);
  load_checkpoint(path, "mdn", back);
  expect_same_state(mdn, back);
  EXPECT_EQ(
      mdn_config_from_checkpoint_yaml(yaml_without(Mdn<float>(MdnConfig::small()).config_yaml(), "inputs")).inputs,
      MdnInputs::kObject);
}

TEST(Checkpoint, WrongKindIsOneClearError) {
  GraspSuccessNet<float> net(GraspNetConfig::small());
  Mdn<float> mdn(MdnConfig::small());
  const std::string path = temp_path("kind.h5");
  save_checkpoint(path, "mdn", mdn.config_yaml(), mdn);
  EXPECT_EQ(test::error_message_of([&] { load_checkpoint(path, "classifier", net); }),
            "checkpoint " + path + ": kind is 'mdn', expected 'classifier'");
}

// The classifier's tensors as a name → tensor map.
std::map<std::string, TensorF> tensors_of(Module<float>& m) {
  std::map<std::string, TensorF> t;
  for (auto* p : m.parameters()) t[p->name] = p->value;
  for (auto* b : m.buffers()) t[b->name] = b->value;
  return t;
}

TEST(Checkpoint, MissingReshapedAndExtraTensorsAreNamed) {
  GraspSuccessNet<float> net(GraspNetConfig::small());
  const std::string path = temp_path("bad.h5");
  const auto before = net.find_parameter("head.fc1.weight")->value;

  auto missing = tensors_of(net);
  ASSERT_EQ(missing.erase("head.fc1.weight"), 1u);
  save_tensors(path, "classifier", net.config_yaml(), missing);
  EXPECT_EQ(test::error_message_of([&] { load_checkpoint(path, "classifier", net); }),
            "checkpoint " + path + ": missing tensor 'head.fc1.weight'");

  auto reshaped = tensors_of(net);
  reshaped["head.fc1.weight"] = TensorF::zeros(Shape{5, 9});  // expected [5, 8]
  save_tensors(path, "classifier", net.config_yaml(), reshaped);
  EXPECT_EQ(test::error_message_of([&] { load_checkpoint(path, "classifier", net); }),
            "checkpoint " + path + ": tensor 'head.fc1.weight' has shape [5,9], expected [5,8]");

  auto extra = tensors_of(net);
  extra["head.fc9.weight"] = TensorF::zeros(Shape{2, 2});
  save_tensors(path, "classifier", net.config_yaml(), extra);
  EXPECT_NE(test::error_message_of([&] {
              load_checkpoint(path, "classifier", net);
            }).find("unexpected tensor 'head.fc9.weight'"),
            std::string::npos);
  // Failed loads left the module untouched.
  EXPECT_TRUE(bitwise_equal(net.find_parameter("head.fc1.weight")->value, before));
}

TEST(Checkpoint, TruncatedOrForeignFilesGiveOneError) {
  auto ae = trained_autoencoder();
  const std::string path = temp_path("trunc_src.h5");
  save_checkpoint(path, "autoencoder", ae->config_yaml(), *ae);
  const auto full_size = fs::file_size(path);
  for (double frac : {0.5, 0.9, 0.01}) {
    const std::string cut = temp_path("trunc.h5");
    fs::copy_file(path, cut, fs::copy_options::overwrite_existing);
    fs::resize_file(cut, static_cast<std::uintmax_t>(full_size * frac));
    VoxelAutoencoder<float> target(AutoencoderConfig::small());
    const std::string err = test::error_message_of([&] { load_checkpoint(cut, "autoencoder", target); });
    EXPECT_EQ(err.rfind("checkpoint " + cut + ": ", 0), 0u) << err;
    EXPECT_TRUE(err.find("truncated") != std::string::npos) << err;
  }
  const std::string text = temp_path("not_hdf5.h5");
  std::ofstream(text) << "encoder: {grid: 32}\n";
  VoxelAutoencoder<float> target(AutoencoderConfig::small());
  EXPECT_EQ(test::error_message_of([&] { load_checkpoint(text, "autoencoder", target); }),
            "checkpoint " + text + ": not a readable HDF5 file (missing, truncated or corrupt)");
  EXPECT_NE(
      test::error_message_of([&] { read_checkpoint_info(temp_path("does_not_exist.h5")); }).find("not a readable"),
      std::string::npos);
}

TEST(Checkpoint, GmmRoundTrip) {
  Rng rng(3);
  Eigen::MatrixXd x(500, 4);
  for (int i = 0; i < 500; ++i)
    for (int j = 0; j < 4; ++j) x(i, j) = rng.normal(i % 2 ? 1.0 : -1.0, 0.3);
  const Gmm g = Gmm::fit(x);
  const std::string path = temp_path("gmm.h5");
  save_gmm(path, g, "components: 2\n");
  EXPECT_EQ(read_checkpoint_info(path).kind, "gmm");
  const Gmm back = load_gmm(path);
  EXPECT_EQ(back.weights(), g.weights());
  EXPECT_EQ(back.means(), g.means());
  EXPECT_EQ(back.log_density(x), g.log_density(x));
  EXPECT_EQ(back.overhead_component(1), g.overhead_component(1));
  Mdn<float> mdn(MdnConfig::small());
  EXPECT_NE(test::error_message_of([&] { load_checkpoint(path, "mdn", mdn); }).find("kind is 'gmm', expected 'mdn'"),
            std::string::npos);
}

}  // namespace
}  // namespace voxgrasp
