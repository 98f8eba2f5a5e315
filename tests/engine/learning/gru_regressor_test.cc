#include "engine/learning/gru_regressor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

double Sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

TEST(GruRegressor, DefaultsAreFiveGruAndFiveDenseLayers) {
  TB_SKIP_WITHOUT_TORCH();
  GruSpec spec;
  spec.input_dim = 6;
  spec.output_dim = 4;
  const GruRegressor gru(spec, 1);
  const auto p = gru.parameters();
  ASSERT_EQ(p.size(), 5u * 4u + 5u * 2u);
  EXPECT_EQ(p[0].name + ShapeText(p[0].shape), "gru.weight_ih_l0[192, 6]");
  EXPECT_EQ(p[1].name + ShapeText(p[1].shape), "gru.weight_hh_l0[192, 64]");
  EXPECT_EQ(p[4].name + ShapeText(p[4].shape), "gru.weight_ih_l1[192, 64]");
  EXPECT_EQ(p[19].name + ShapeText(p[19].shape), "gru.bias_hh_l4[192]");
  EXPECT_EQ(p[28].name + ShapeText(p[28].shape), "dense.layers.4.weight[4, 64]");
  EXPECT_EQ(gru.generate(Eigen::VectorXd::Zero(6), 180).rows(), 180);
}

// One layer of 2 hidden units, input 1, one identity dense layer, weights set by
// hand; the outputs against PyTorch's GRU equations written out in double.
TEST(GruRegressor, GenerateFollowsTheGruEquations) {
  TB_SKIP_WITHOUT_TORCH();
  GruSpec spec;
  spec.input_dim = 1;
  spec.output_dim = 1;
  spec.gru_layers = 1;
  spec.gru_hidden = 2;
  spec.dense_hidden = {};
  spec.dense_activation = Activation::kIdentity;
  GruRegressor gru(spec, 1);
  // Rows: r0 r1 z0 z1 n0 n1.
  const std::vector<float> w_ih = {0.5f, -0.3f, 0.8f, 0.1f, -0.6f, 0.9f};
  const std::vector<float> w_hh = {0.2f, -0.1f, 0.4f, 0.3f, -0.5f, 0.6f, 0.7f, -0.2f, 0.1f, 0.9f, -0.4f, 0.3f};
  const std::vector<float> b_ih = {0.05f, -0.1f, 0.2f, 0.0f, 0.1f, -0.2f};
  const std::vector<float> b_hh = {-0.05f, 0.1f, 0.0f, 0.15f, -0.1f, 0.3f};
  gru.setParameters({{"gru.weight_ih_l0", {6, 1}, w_ih}, {"gru.weight_hh_l0", {6, 2}, w_hh},
                     {"gru.bias_ih_l0", {6}, b_ih}, {"gru.bias_hh_l0", {6}, b_hh},
                     {"dense.layers.0.weight", {1, 2}, {1.5f, -0.5f}}, {"dense.layers.0.bias", {1}, {0.25f}}});
  const double x = 0.7;
  const Eigen::MatrixXd y = gru.generate(Eigen::VectorXd::Constant(1, x), 4);
  double h[2] = {0.0, 0.0};
  for (int t = 0; t < 4; ++t) {
    double gh[6];
    for (int i = 0; i < 6; ++i) gh[i] = w_hh[2 * i] * h[0] + w_hh[2 * i + 1] * h[1] + b_hh[i];
    double next[2];
    for (int j = 0; j < 2; ++j) {
      const double r = Sigmoid(w_ih[j] * x + b_ih[j] + gh[j]);
      const double z = Sigmoid(w_ih[2 + j] * x + b_ih[2 + j] + gh[2 + j]);
      const double n = std::tanh(w_ih[4 + j] * x + b_ih[4 + j] + r * gh[4 + j]);
      next[j] = (1 - z) * n + z * h[j];
    }
    h[0] = next[0], h[1] = next[1];
    EXPECT_NEAR(y(t, 0), 1.5 * h[0] - 0.5 * h[1] + 0.25, 1e-6) << "step " << t;
  }
}

// Two joints of a periodic motion (60 samples a cycle, as the multi-joint AMI paper segments them):
// y1 = A sin(2 pi f t / 60), y2 = 0.5 A cos(2 pi f t / 60), from the input (A, f).
std::vector<Eigen::MatrixXd> Targets(const Eigen::MatrixXd& inputs, int steps) {
  std::vector<Eigen::MatrixXd> out;
  for (int i = 0; i < inputs.rows(); ++i) {
    Eigen::MatrixXd y(steps, 2);
    for (int t = 0; t < steps; ++t) {
      const double phase = 2 * M_PI * inputs(i, 1) * t / 60.0;
      y(t, 0) = inputs(i, 0) * std::sin(phase);
      y(t, 1) = 0.5 * inputs(i, 0) * std::cos(phase);
    }
    out.push_back(y);
  }
  return out;
}

GruSpec SmallSpec() {
  GruSpec spec;
  spec.input_dim = 2;
  spec.output_dim = 2;
  spec.gru_layers = 2;
  spec.gru_hidden = 32;
  spec.dense_hidden = {32};
  return spec;
}

// The loss returned before a step, against eqs. 3-4 computed here from generate().
TEST(GruTrainer, LossIsShapePlusWeightedVelocityError) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::MatrixXd inputs(2, 2);
  inputs << 1.0, 1.0, 0.5, 2.0;
  const auto targets = Targets(inputs, 20);
  GruTrainOptions o;
  o.velocity_weight = 3.0;
  o.joint_weights = {0.7, 0.2};
  const GruRegressor model(SmallSpec(), 2);
  double shape = 0.0, velocity = 0.0;
  for (int i = 0; i < 2; ++i) {
    const Eigen::MatrixXd d = model.generate(inputs.row(i).transpose(), 20) - targets[i];
    for (int x = 0; x < 2; ++x) {
      shape += o.joint_weights[x] * d.col(x).squaredNorm() / 40.0;
      for (int t = 1; t < 20; ++t) velocity += o.joint_weights[x] * std::pow(d(t, x) - d(t - 1, x), 2) / 38.0;
    }
  }
  GruTrainer trainer(model, o);
  const GruLoss loss = trainer.step(inputs, targets);
  EXPECT_NEAR(loss.shape, shape, 1e-6 * shape);
  EXPECT_NEAR(loss.velocity, velocity, 1e-5 * velocity);
  EXPECT_NEAR(loss.total, shape + 3.0 * velocity, 1e-5 * loss.total);
}

double Rmse(const GruRegressor& model, const Eigen::MatrixXd& inputs, const std::vector<Eigen::MatrixXd>& targets) {
  double sum = 0.0, n = 0.0;
  for (int i = 0; i < inputs.rows(); ++i) {
    sum += (model.generate(inputs.row(i).transpose(), 60) - targets[i]).squaredNorm();
    n += targets[i].size();
  }
  return std::sqrt(sum / n);
}

TEST(GruTrainer, LearnsASyntheticPeriodicTarget) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::MatrixXd inputs(4, 2);
  inputs << 0.5, 1.0, 1.0, 1.0, 0.5, 2.0, 1.0, 2.0;
  const auto targets = Targets(inputs, 60);
  GruTrainOptions o;
  o.lr = 3e-3;
  GruTrainer trainer(GruRegressor(SmallSpec(), 3), o);
  const double before = Rmse(trainer.model(), inputs, targets);
  for (int i = 0; i < 600; ++i) trainer.step(inputs, targets);
  const double after = Rmse(trainer.model(), inputs, targets);
  EXPECT_GT(before, 0.4);  // the targets' own RMS is 0.45
  EXPECT_LT(after, 0.05) << "RMSE over both joints and all 4 motions";
}

TEST(GruTrainer, SameSeedAndDataGiveBitIdenticalWeights) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::MatrixXd inputs(2, 2);
  inputs << 1.0, 1.0, 0.5, 2.0;
  const auto targets = Targets(inputs, 30);
  auto run = [&](std::uint64_t seed) {
    GruTrainer trainer(GruRegressor(SmallSpec(), seed), GruTrainOptions{});
    for (int i = 0; i < 5; ++i) trainer.step(inputs, targets);
    return trainer.model().parameters();
  };
  const auto a = run(4), b = run(4), c = run(5);
  bool ab = true, ac = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab = ab && a[i].values == b[i].values;
    ac = ac && a[i].values == c[i].values;
  }
  EXPECT_TRUE(ab);
  EXPECT_FALSE(ac);
}

// Adam's first step moves each parameter by lr |g| / (|g| + eps): at most lr,
// and close to it wherever the gradient is not tiny. A rate set before the
// first step is the one used; it is the same step as a trainer built with it.
TEST(GruTrainer, SetLearningRateSizesTheNextAdamStep) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::MatrixXd inputs(2, 2);
  inputs << 1.0, 1.0, 0.5, 2.0;
  const auto targets = Targets(inputs, 30);
  const GruRegressor model(SmallSpec(), 7);
  GruTrainer trainer(model, GruTrainOptions{});  // lr 1e-3
  trainer.setLearningRate(2e-5);
  EXPECT_EQ(trainer.options().lr, 2e-5);
  trainer.step(inputs, targets);
  const auto before = model.parameters(), after = trainer.model().parameters();
  double largest = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i)
    for (std::size_t k = 0; k < before[i].values.size(); ++k)
      largest = std::max(largest, double(std::abs(after[i].values[k] - before[i].values[k])));
  EXPECT_LE(largest, 2e-5 * 1.01);
  EXPECT_GE(largest, 2e-5 * 0.9);
  GruTrainOptions o;
  o.lr = 2e-5;
  GruTrainer built(model, o);
  built.step(inputs, targets);
  const auto same = built.model().parameters();
  for (std::size_t i = 0; i < same.size(); ++i) EXPECT_EQ(same[i].values, after[i].values) << same[i].name;
  EXPECT_THROW(trainer.setLearningRate(0.0), std::invalid_argument);
  EXPECT_THROW(trainer.setLearningRate(NAN), std::invalid_argument);
}

}  // namespace
}  // namespace tb
