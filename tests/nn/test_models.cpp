// Models: full-size shapes and names, gradchecks of each small variant end to end (parameters and
// inputs), frozen encoders, config YAML round trips.
#include <gtest/gtest.h>

#include <omp.h>
#include <yaml-cpp/yaml.h>

#include "core/error.h"
#include "core/gradcheck.h"
#include "core/ops_reduce.h"
#include "nn/gmm.h"
#include "nn/gmm_tape.h"
#include "nn/grasp_net.h"
#include "nn/mdn.h"
#include "nn/voxel_autoencoder.h"

namespace voxgrasp {
namespace {

TensorD random_tensor(const Shape& s, std::uint64_t seed, double lo = -1.0, double hi = 1.0) {
  Rng rng(seed);
  TensorD t(s);
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.uniform(lo, hi);
  return t;
}

TensorD random_voxels(Index b, Index g, std::uint64_t seed) {
  Rng rng(seed);
  TensorD t(Shape{b, 1, g, g, g});
  for (Index i = 0; i < t.size(); ++i) t[i] = rng.bernoulli(0.3) ? 1.0 : 0.0;
  return t;
}

// The small variants' tensors are tiny: thread wake-ups would dominate the thousands of forward
// passes of a gradcheck (badly so on a loaded machine), so those tests run single-threaded.
class SingleThread {
 public:
  SingleThread() : old_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SingleThread() { omp_set_num_threads(old_); }

 private:
  int old_;
};

TEST(Models, FullSizeAutoencoderShapes) {
  VoxelAutoencoder<float> ae(AutoencoderConfig{});
  auto* fc1 = ae.find_parameter("encoder.fc1.weight");
  ASSERT_NE(fc1, nullptr);
  EXPECT_EQ(fc1->shape(), Shape({343, 21952}));
  EXPECT_EQ(ae.find_parameter("encoder.fc2.weight")->shape(), Shape({100, 343}));
  EXPECT_EQ(ae.find_parameter("encoder.conv1.weight")->shape(), Shape({8, 1, 3, 3, 3}));
  EXPECT_EQ(ae.find_parameter("encoder.conv1.bias"), nullptr);  // no bias before a norm
  EXPECT_EQ(ae.find_parameter("encoder.conv4.weight")->shape(), Shape({64, 32, 3, 3, 3}));
  EXPECT_EQ(ae.find_parameter("decoder.fc1.weight")->shape(), Shape({343, 100}));
  EXPECT_EQ(ae.find_parameter("decoder.deconv1.weight")->shape(), Shape({64, 32, 3, 3, 3}));
  EXPECT_EQ(ae.find_parameter("decoder.deconv2.weight")->shape(), Shape({16, 8, 4, 4, 4}));
  EXPECT_EQ(ae.find_parameter("decoder.out.weight")->shape(), Shape({1, 8, 3, 3, 3}));
  EXPECT_NE(ae.find_buffer("encoder.conv2_norm.running_var"), nullptr);
  ae.eval();
  TapeF tape;
  NoGradGuard<float> ng(tape);
  auto x = tape.constant(random_voxels(2, 32, 1).cast<float>());
  auto z = ae.encoder().forward(x);
  EXPECT_EQ(z.shape(), Shape({2, 100}));
  auto logits = ae.decoder().forward(z);
  EXPECT_EQ(logits.shape(), Shape({2, 1, 32, 32, 32}));
  EXPECT_TRUE(logits.value().vec().allFinite());
}

TEST(Models, FullSizeHeadsShapes) {
  GraspNetConfig gc;
  GraspSuccessNet<float> net(gc);
  // [latent 100 ‖ size 3 ‖ grasp type 1] (grasp vector version 2).
  EXPECT_EQ(net.find_parameter("object.fc1.weight")->shape(), Shape({128, 104}));
  EXPECT_EQ(net.find_parameter("object.fc2.weight")->shape(), Shape({64, 128}));
  EXPECT_EQ(net.find_parameter("config.fc1.weight")->shape(), Shape({14, 14}));
  EXPECT_EQ(net.find_parameter("config.fc2.weight")->shape(), Shape({8, 14}));
  EXPECT_EQ(net.find_parameter("head.fc1.weight")->shape(), Shape({64, 72}));
  EXPECT_EQ(net.find_parameter("head.fc2.weight")->shape(), Shape({32, 64}));
  EXPECT_EQ(net.find_parameter("head.logit.weight")->shape(), Shape({1, 32}));
  // The frozen encoder is not trained.
  for (auto* p : net.trainable_parameters()) EXPECT_EQ(p->name.rfind("encoder.", 0), std::string::npos);
  Mdn<float> mdn(MdnConfig{});
  EXPECT_EQ(mdn.find_parameter("object.fc2.weight")->shape(), Shape({32, 128}));
  EXPECT_EQ(mdn.find_parameter("logits.weight")->shape(), Shape({2, 32}));
  EXPECT_EQ(mdn.find_parameter("means.weight")->shape(), Shape({28, 32}));
  EXPECT_EQ(mdn.find_parameter("log_scales.weight")->shape(), Shape({28, 32}));
}

TEST(Gradcheck, SmallAutoencoderEndToEnd) {
  SingleThread single;
  VoxelAutoencoder<double> ae(AutoencoderConfig::small());
  const TensorD target = random_voxels(2, 12, 2);
  const TensorD voxels = random_tensor(Shape{2, 1, 12, 12, 12}, 3, 0.0, 1.0);
  auto r = gradcheck(
      "autoencoder(small)",
      [&](TapeD& tape, const std::vector<VarD>& in) { return ae.loss(in[0], tape.constant(target)); },
      {{"voxels", voxels}}, ae.parameters());
  EXPECT_TRUE(r.ok) << r.str();
  EXPECT_GT(r.checked, 4000);
}

TEST(Gradcheck, SmallEncoderEvalMode) {
  SingleThread single;
  VoxelEncoder<double> enc(EncoderConfig::small());
  // Populate running statistics, then check the eval-mode function.
  {
    TapeD tape;
    enc.forward(tape.constant(random_voxels(3, 12, 4)));
  }
  enc.eval();
  auto r = gradcheck(
      "encoder(small, eval)", [&](TapeD&, const std::vector<VarD>& in) { return enc.forward(in[0]); },
      {{"voxels", random_tensor(Shape{1, 1, 12, 12, 12}, 5, 0.0, 1.0)}}, enc.parameters());
  EXPECT_TRUE(r.ok) << r.str();
}

TEST(Gradcheck, SmallGraspSuccessNet) {
  SingleThread single;
  GraspSuccessNet<double> net(GraspNetConfig::small());
  const TensorD feat = random_tensor(Shape{4, 6}, 6);
  const TensorD size = random_tensor(Shape{4, 4}, 7, 0.05, 0.3);
  const TensorD theta = random_tensor(Shape{4, 14}, 8);
  const TensorD labels(Shape{4, 1}, {1, 0, 0, 1});
  for (bool training : {true, false}) {
    net.train(training);
    auto r = gradcheck(
        "classifier(small)",
        [&](TapeD& tape, const std::vector<VarD>& in) {
          return net.loss(net.forward_features(in[0], in[1], in[2]), tape.constant(labels));
        },
        {{"features", feat}, {"size", size}, {"theta", theta}}, net.trainable_parameters());
    EXPECT_TRUE(r.ok) << (training ? "train: " : "eval: ") << r.str();
  }
}

TEST(GraspSuccessNet, LogitGradientMatchesGradcheckAndFrozenEncoder) {
  GraspSuccessNet<double> net(GraspNetConfig::small());
  net.eval();
  const TensorD feat = random_tensor(Shape{3, 6}, 9);
  const TensorD size = random_tensor(Shape{3, 4}, 10, 0.05, 0.3);
  const TensorD theta = random_tensor(Shape{3, 14}, 11);
  TapeD tape;
  TensorD logits;
  const TensorD g = net.logit_gradient(tape, feat, size, theta, &logits);
  ASSERT_EQ(g.shape(), Shape({3, 14}));
  ASSERT_EQ(logits.shape(), Shape({3}));
  // Row b's gradient by central differences of logit b.
  const double h = 1e-6;
  for (Index b = 0; b < 3; ++b)
    for (Index j = 0; j < 14; j += 3) {
      TensorD a = theta, c = theta;
      a[b * 14 + j] += h;
      c[b * 14 + j] -= h;
      TensorD la, lc;
      net.logit_gradient(tape, feat, size, a, &la);
      net.logit_gradient(tape, feat, size, c, &lc);
      EXPECT_NEAR(g[b * 14 + j], (la[b] - lc[b]) / (2 * h), 1e-6) << b << "," << j;
    }
  // Frozen (planning): same gradient, no parameter gradient work, safe to share across threads.
  net.zero_grad();
  const int calls_unfrozen = tape.backward_calls();
  net.set_requires_grad(false);
  TensorD frozen_logits;
  const TensorD g_frozen = net.logit_gradient(tape, feat, size, theta, &frozen_logits);
  EXPECT_LT(tape.backward_calls(), calls_unfrozen + 1);
  for (Index i = 0; i < g.size(); ++i) EXPECT_DOUBLE_EQ(g_frozen[i], g[i]);
  for (auto* p : net.parameters()) EXPECT_EQ(p->grad.vec().cwiseAbs().maxCoeff(), 0.0) << p->name;
  std::vector<TensorD> per_thread(4);
#pragma omp parallel for num_threads(2)
  for (int t = 0; t < 4; ++t) {
    TapeD own;
    per_thread[t] = net.logit_gradient(own, feat, size, theta);
  }
  // Equal up to rounding: core's vectorised ELU differs in the last bit with buffer alignment.
  for (const TensorD& pt : per_thread)
    for (Index i = 0; i < g.size(); ++i) EXPECT_NEAR(pt[i], g[i], 1e-13);
  net.set_requires_grad(true);
  // log_success = log σ(logit).
  tape.clear();
  auto ls = GraspSuccessNet<double>::log_success(tape.constant(TensorD(Shape{3, 1}, {-30.0, 0.0, 2.0})));
  EXPECT_NEAR(ls.value()[0], -30.0, 1e-12);
  EXPECT_NEAR(ls.value()[1], std::log(0.5), 1e-12);
  EXPECT_NEAR(ls.value()[2], std::log(1.0 / (1.0 + std::exp(-2.0))), 1e-12);
  // forward(voxels) = forward_features(encode(voxels)); the encoder gets no gradient.
  const TensorD vox = random_voxels(3, 12, 12);
  tape.clear();
  auto x = tape.constant(vox);
  auto th = tape.input(theta);
  auto out = net.forward(x, tape.constant(size), th);
  auto direct = net.forward_features(net.encode(x), tape.constant(size), th);
  for (Index i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(out.value()[i], direct.value()[i]);
  net.zero_grad();
  tape.backward(sum(out));
  for (auto* p : net.encoder().parameters()) EXPECT_EQ(p->grad.vec().cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(tape.grad(th).vec().cwiseAbs().maxCoeff(), 0.0);
  // train() keeps the encoder in eval mode.
  net.train();
  EXPECT_FALSE(net.encoder().is_training());
}

TEST(Gradcheck, SmallMdn) {
  SingleThread single;
  Mdn<double> mdn(MdnConfig::small());
  const TensorD feat = random_tensor(Shape{4, 6}, 13);
  const TensorD size = random_tensor(Shape{4, 4}, 14, 0.05, 0.3);
  const TensorD theta = random_tensor(Shape{4, 14}, 15);
  auto r = gradcheck(
      "mdn(small) nll",
      [&](TapeD&, const std::vector<VarD>& in) { return mdn.nll(mdn.forward_features(in[0], in[1]), in[2]); },
      {{"features", feat}, {"size", size}, {"theta", theta}}, mdn.trainable_parameters());
  EXPECT_TRUE(r.ok) << r.str();
  mdn.eval();
  auto r2 = gradcheck("mdn(small) log_density",
                      [&](TapeD& tape, const std::vector<VarD>& in) {
                        return mdn.log_density(mdn.forward_features(tape.constant(feat), tape.constant(size)), in[0]);
                      },
                      {{"theta", theta}});
  EXPECT_TRUE(r2.ok) << r2.str();
}

TEST(Mdn, LogDensityMatchesMixtureAndSampling) {
  Mdn<double> mdn(MdnConfig::small());
  mdn.eval();
  const TensorD feat = random_tensor(Shape{2, 6}, 16);
  const TensorD size = random_tensor(Shape{2, 4}, 17, 0.05, 0.3);
  const TensorD theta = random_tensor(Shape{2, 14}, 18);
  TapeD tape;
  auto mixes = mdn.mixtures(tape, feat, size);
  ASSERT_EQ(mixes.size(), 2u);
  tape.clear();
  auto lp = mdn.log_density(mdn.forward_features(tape.constant(feat), tape.constant(size)), tape.constant(theta));
  for (int b = 0; b < 2; ++b) {
    Eigen::VectorXd t(14);
    for (int j = 0; j < 14; ++j) t[j] = theta[b * 14 + j];
    EXPECT_NEAR(lp.value()[b], mixes[b].log_density(t), 1e-9);
    EXPECT_NEAR(mixes[b].weights.sum(), 1.0, 1e-12);
  }
  const DiagonalMixture& m = mixes[0];
  const int over = m.overhead_component();
  EXPECT_GE(m.means(over, 2), m.means(1 - over, 2));
  Rng rng(3);
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(14);
  const int n = 20000;
  for (int i = 0; i < n; ++i) mean += m.sample(over, rng);
  mean /= n;
  for (int j = 0; j < 14; ++j) EXPECT_NEAR(mean[j], m.means(over, j), 5 * m.scales(over, j) / std::sqrt(n)) << j;
}

// With standardize the mixture is predicted in standardised θ units: output layers that predict
// the constants m̂ = 1 and ŝ = 0.5 give every component mean + std and std · e^0.5; the
// statistics are tiled over the components.
TEST(Mdn, StandardisedOutputsAreInThetaUnits) {
  Mdn<double> mdn(MdnConfig::small());
  mdn.eval();
  ASSERT_NE(mdn.find_buffer("theta.mean"), nullptr);
  for (const char* layer : {"means", "log_scales"}) mdn.find_parameter(std::string(layer) + ".weight")->value.fill(0.0);
  mdn.find_parameter("means.bias")->value.fill(1.0);
  mdn.find_parameter("log_scales.bias")->value.fill(0.5);
  const Index obj = mdn.config().encoder.latent + mdn.config().condition_dim();
  const TensorD theta_mean = random_tensor(Shape{14}, 21), theta_std = random_tensor(Shape{14}, 22, 0.005, 2.0);
  mdn.set_statistics(random_tensor(Shape{obj}, 23), random_tensor(Shape{obj}, 24, 0.5, 2.0), theta_mean, theta_std);
  TapeD tape;
  auto mixes = mdn.mixtures(tape, random_tensor(Shape{1, 6}, 25), random_tensor(Shape{1, 4}, 26, 0.05, 0.3));
  const DiagonalMixture& m = mixes[0];
  ASSERT_EQ(m.components(), mdn.config().components);
  for (int k = 0; k < m.components(); ++k)
    for (int j = 0; j < 14; ++j) {
      EXPECT_NEAR(m.means(k, j), theta_mean[j] + theta_std[j], 1e-12) << k << "," << j;
      EXPECT_NEAR(m.scales(k, j), theta_std[j] * std::exp(0.5), 1e-12) << k << "," << j;
    }
  EXPECT_THROW(mdn.set_statistics(TensorD(Shape{obj}), TensorD(Shape{obj}), TensorD(Shape{13}), TensorD(Shape{13})),
               Error);
}

// inputs: the object branch sees [latent ‖ size ‖ type], [size ‖ type] or the type alone: the
// mixture then ignores what it does not see, and the statistics are sliced to match.
TEST(Mdn, InputsChooseWhatTheObjectBranchSees) {
  const TensorD latent_a = random_tensor(Shape{1, 6}, 31), latent_b = random_tensor(Shape{1, 6}, 32);
  TensorD cond_a = random_tensor(Shape{1, 4}, 33, 0.05, 0.3);
  cond_a[3] = 0.0;  // side
  TensorD cond_b = cond_a, cond_c = cond_a;
  cond_b[0] = 0.2;  // another size, the same type
  cond_c[3] = 1.0;  // overhead
  for (MdnInputs inputs : {MdnInputs::kObject, MdnInputs::kSize, MdnInputs::kType}) {
    MdnConfig c = MdnConfig::small();
    c.inputs = inputs;
    c.object_widths = {16, 16};  // wide enough that no input's effect dies in the ReLUs
    Mdn<double> mdn(c);
    mdn.eval();
    const Index full = c.encoder.latent + c.condition_dim();
    EXPECT_EQ(c.object_input_dim(), inputs == MdnInputs::kObject ? full : inputs == MdnInputs::kSize ? 4 : 1);
    mdn.set_statistics(random_tensor(Shape{full}, 34), random_tensor(Shape{full}, 35, 0.5, 2.0),
                       random_tensor(Shape{14}, 36), random_tensor(Shape{14}, 37, 0.05, 1.0));
    TapeD tape;
    const auto mean_of = [&](const TensorD& latent, const TensorD& cond) {
      return mdn.mixtures(tape, latent, cond).at(0).means;
    };
    const Eigen::MatrixXd base = mean_of(latent_a, cond_a);
    EXPECT_EQ((mean_of(latent_b, cond_a) - base).norm() > 1e-9, inputs == MdnInputs::kObject)
        << mdn_inputs_name(inputs);
    EXPECT_EQ((mean_of(latent_a, cond_b) - base).norm() > 1e-9, inputs != MdnInputs::kType) << mdn_inputs_name(inputs);
    EXPECT_GT((mean_of(latent_a, cond_c) - base).norm(), 1e-9) << mdn_inputs_name(inputs) << ": the type always counts";
    EXPECT_THROW(mdn.set_statistics(TensorD(Shape{c.object_input_dim() + (inputs == MdnInputs::kObject ? 1 : 0)}),
                                    TensorD(Shape{c.object_input_dim()}), TensorD(Shape{14}), TensorD(Shape{14})),
                 Error);
  }
  // YAML: read, written back, refused when unknown or without a type to see.
  EXPECT_EQ(mdn_config_from_yaml(std::string("inputs: type\n")).inputs, MdnInputs::kType);
  EXPECT_EQ(mdn_config_from_yaml(std::string("{}\n")).inputs, MdnInputs::kObject);
  MdnConfig sized = MdnConfig::small();
  sized.inputs = MdnInputs::kSize;
  EXPECT_EQ(mdn_config_from_yaml(to_yaml(sized)).inputs, MdnInputs::kSize);
  try {
    mdn_config_from_yaml(std::string("inputs: voxels\n"));
    FAIL() << "unknown inputs accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown inputs 'voxels' (expected object, size or type)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(mdn_config_from_yaml(std::string("inputs: type\ngrasp_vector_version: 1\n")), Error);
}

// draw_component picks, by weight, among the components on its side of the mid palm z.
TEST(MdnMixture, DrawComponentStaysInItsGroupByWeight) {
  DiagonalMixture m;
  m.weights = Eigen::Vector4d(0.1, 0.3, 0.2, 0.4);
  m.means = Eigen::MatrixXd::Zero(4, 14);
  m.means(0, 2) = 0.00;  // lower group: 0 and 1
  m.means(1, 2) = 0.02;
  m.means(2, 2) = 0.20;  // upper group: 2 and 3
  m.means(3, 2) = 0.15;
  m.scales = Eigen::MatrixXd::Ones(4, 14);
  Rng rng(5);
  int counts[4] = {0, 0, 0, 0};
  const int n = 20000;
  for (int i = 0; i < n; ++i) ++counts[m.draw_component(true, rng)];
  EXPECT_EQ(counts[0] + counts[1], 0);
  EXPECT_NEAR(counts[3] / double(n), 0.4 / 0.6, 0.02);
  for (int& c : counts) c = 0;
  for (int i = 0; i < n; ++i) ++counts[m.draw_component(false, rng)];
  EXPECT_EQ(counts[2] + counts[3], 0);
  EXPECT_NEAR(counts[1] / double(n), 0.3 / 0.4, 0.02);
}

TEST(Gradcheck, GmmLogDensityOnTape) {
  Rng rng(19);
  const int d = 14;
  Eigen::MatrixXd means(2, d);
  std::vector<Eigen::MatrixXd> covs;
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < d; ++j) means(k, j) = rng.uniform(-0.2, 0.2);
    Eigen::MatrixXd a(d, d);
    for (int i = 0; i < d; ++i)
      for (int j = 0; j < d; ++j) a(i, j) = rng.normal(0.0, 0.05);
    covs.push_back(a * a.transpose() + 0.01 * Eigen::MatrixXd::Identity(d, d));
  }
  const Gmm gmm(Eigen::Vector2d(0.3, 0.7), means, covs);
  TensorD theta = random_tensor(Shape{3, d}, 20, -0.2, 0.2);
  auto r =
      gradcheck("gmm_log_density", [&](TapeD&, const std::vector<VarD>& in) { return gmm_log_density(gmm, in[0]); },
                {{"theta", theta}});
  EXPECT_TRUE(r.ok) << r.str();
  TapeD tape;
  auto th = tape.input(theta);
  auto lp = gmm_log_density(gmm, th);
  tape.backward(sum(lp));
  Eigen::MatrixXd x(3, d);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < d; ++j) x(i, j) = theta[i * d + j];
  const Eigen::VectorXd expected = gmm.log_density(x);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(lp.value()[i], expected[i], 1e-9);
    // Central differences of the plain log-density.
    for (int j = 0; j < d; ++j) {
      Eigen::VectorXd a = x.row(i).transpose(), b = a;
      a[j] += 1e-6;
      b[j] -= 1e-6;
      const double num = (gmm.log_density(a) - gmm.log_density(b)) / 2e-6;
      EXPECT_NEAR(tape.grad(th)[i * d + j], num, 1e-6 * std::max(1.0, std::abs(num)));
    }
  }
}

// configs/models/*.yaml parse; the classifier and MDN take the autoencoder's encoder section.
TEST(ModelConfig, ShippedConfigsParse) {
  for (const char* name : {"full.yaml", "small.yaml"}) {
    const YAML::Node root = YAML::LoadFile(std::string(VOXGRASP_SOURCE_DIR) + "/configs/models/" + name);
    const AutoencoderConfig ac = autoencoder_config_from_yaml(root["autoencoder"]);
    GraspNetConfig gc = grasp_net_config_from_yaml(root["classifier"]);
    gc.encoder = ac.encoder;
    MdnConfig mc = mdn_config_from_yaml(root["mdn"]);
    mc.encoder = ac.encoder;
    EXPECT_TRUE(gc.IsValid(nullptr)) << name;
    EXPECT_TRUE(mc.IsValid(nullptr)) << name;
    if (std::string(name) == "full.yaml") {
      EXPECT_EQ(ac.encoder.flat_size(), 21952);
      EXPECT_EQ(ac.encoder.latent, 100);
      EXPECT_EQ(gc.head_widths, (std::vector<int>{64, 32}));
    }
  }
}

TEST(ModelConfig, YamlRoundTripAndUnknownKeys) {
  AutoencoderConfig ac = AutoencoderConfig::small();
  ac.encoder.norm = NormKind::Layer;
  ac.pos_weight = 2.5;
  const AutoencoderConfig back = autoencoder_config_from_yaml(to_yaml(ac));
  EXPECT_EQ(back.encoder.grid, 12);
  EXPECT_EQ(back.encoder.channels, ac.encoder.channels);
  EXPECT_EQ(back.encoder.norm, NormKind::Layer);
  EXPECT_EQ(back.decoder.channels, ac.decoder.channels);
  EXPECT_DOUBLE_EQ(back.pos_weight, 2.5);
  GraspNetConfig gc = GraspNetConfig::small();
  gc.activation = ActivationKind::Relu;
  const GraspNetConfig gback = grasp_net_config_from_yaml(to_yaml(gc));
  EXPECT_EQ(gback.head_widths, gc.head_widths);
  EXPECT_EQ(gback.activation, ActivationKind::Relu);
  const MdnConfig mback = mdn_config_from_yaml(to_yaml(MdnConfig::small()));
  EXPECT_EQ(mback.object_widths, MdnConfig::small().object_widths);
  try {
    grasp_net_config_from_yaml(std::string("object_width: [3]\n"));
    FAIL() << "unknown key accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'object_width'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(autoencoder_config_from_yaml(std::string("encoder: {grid: 30}\n")), Error);
  EXPECT_THROW(autoencoder_config_from_yaml(std::string("encoder: {channels: [1, 2]}\n")), Error);
}

}  // namespace
}  // namespace voxgrasp
