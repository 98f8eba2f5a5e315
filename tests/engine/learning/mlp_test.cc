#include "engine/learning/mlp.h"

#include <cmath>
#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

Eigen::MatrixXd RandomMatrix(int rows, int cols, unsigned seed, double scale = 1.0) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) m(i, j) = u(rng);
  return m;
}

NamedTensor Tensor(const std::string& name, std::vector<std::int64_t> shape, std::vector<float> v) {
  return {name, std::move(shape), std::move(v)};
}

bool SameParameters(const Mlp& a, const Mlp& b) {
  const auto pa = a.parameters(), pb = b.parameters();
  if (pa.size() != pb.size()) return false;
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (pa[i].name != pb[i].name || pa[i].values != pb[i].values) return false;  // bitwise
  return true;
}

TEST(Mlp, WithoutTorchThrowsAClearUserError) {
  if (TorchAvailable()) GTEST_SKIP() << "built with libtorch; this checks the TB_WITH_TORCH=OFF stub";
  try {
    Mlp net(MlpSpec::Make(2, {4}, 1, Activation::kTanh), 1);
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("TB_WITH_TORCH=OFF"), std::string::npos);
  }
}

// A 2-3-1 network with hand-picked weights against the same sum written out in
// double: W1 x + b1 -> tanh (or relu) -> W2 h + b2.
TEST(Mlp, ForwardMatchesTheLayersWrittenOut) {
  TB_SKIP_WITHOUT_TORCH();
  for (Activation act : {Activation::kTanh, Activation::kRelu}) {
    Mlp net(MlpSpec::Make(2, {3}, 1, act), 7);
    net.setParameters({Tensor("layers.0.weight", {3, 2}, {0.5f, -1.0f, 0.25f, 2.0f, -0.75f, 0.1f}),
                       Tensor("layers.0.bias", {3}, {0.1f, -0.2f, 0.3f}),
                       Tensor("layers.1.weight", {1, 3}, {1.5f, -0.5f, 0.25f}),
                       Tensor("layers.1.bias", {1}, {-0.05f})});
    Eigen::Matrix<double, 3, 2> w1;
    w1 << 0.5, -1.0, 0.25, 2.0, -0.75, 0.1;
    const Eigen::Vector3d b1(0.1, -0.2, 0.3), w2(1.5, -0.5, 0.25);
    const Eigen::MatrixXd x = RandomMatrix(5, 2, 3, 2.0);
    const Eigen::MatrixXd y = net.forward(x);
    ASSERT_EQ(y.rows(), 5);
    ASSERT_EQ(y.cols(), 1);
    for (int r = 0; r < 5; ++r) {
      Eigen::Vector3d h = w1 * x.row(r).transpose() + b1;
      for (int k = 0; k < 3; ++k) h[k] = act == Activation::kTanh ? std::tanh(h[k]) : std::max(0.0, h[k]);
      EXPECT_NEAR(y(r, 0), w2.dot(h) - 0.05, 1e-6) << "row " << r;
    }
  }
}

TEST(Mlp, InitialisedLikePyTorchLinearFromTheSeed) {
  TB_SKIP_WITHOUT_TORCH();
  const MlpSpec spec = MlpSpec::Make(64, {64}, 5, Activation::kTanh);
  const Mlp a(spec, 42), b(spec, 42), c(spec, 43);
  EXPECT_TRUE(SameParameters(a, b));
  EXPECT_FALSE(SameParameters(a, c));
  const auto p = a.parameters();
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0].name, "layers.0.weight");
  EXPECT_EQ(p[0].shape, (std::vector<std::int64_t>{64, 64}));
  EXPECT_EQ(p[3].name, "layers.1.bias");
  // U(-1/sqrt(64), 1/sqrt(64)): bound 0.125, variance 0.125^2 / 3.
  double sum2 = 0.0, max_abs = 0.0;
  for (float v : p[0].values) {
    sum2 += double(v) * v;
    max_abs = std::max(max_abs, std::abs(double(v)));
  }
  EXPECT_LE(max_abs, 0.125);
  EXPECT_GT(max_abs, 0.12);
  EXPECT_NEAR(sum2 / p[0].values.size(), 0.125 * 0.125 / 3.0, 0.1 * 0.125 * 0.125 / 3.0);
}

// Adam's first step is lr * g / (|g| + eps) whatever g is (the bias-corrected
// moments are g and g^2), and weight decay adds wd * w to g first. For a 1-1 linear
// net w x + b on (x, y) = (2, 3) from w = 0.5, b = 0.1: dL/dw = 2 (1.1 - 3) 2 = -7.6,
// dL/db = -3.8; with wd = 20 the w gradient turns to -7.6 + 20 * 0.5 = 2.4 > 0.
TEST(Adam, FirstStepIsLrTimesTheSignOfTheDecayedGradient) {
  TB_SKIP_WITHOUT_TORCH();
  for (double wd : {0.0, 20.0}) {
    Mlp net(MlpSpec::Make(1, {}, 1, Activation::kIdentity), 1);
    net.setParameters({Tensor("layers.0.weight", {1, 1}, {0.5f}), Tensor("layers.0.bias", {1}, {0.1f})});
    Adam adam(AdamOptions{0.01, wd});
    const double loss = adam.stepMse(net, Eigen::MatrixXd::Constant(1, 1, 2.0), Eigen::MatrixXd::Constant(1, 1, 3.0));
    EXPECT_NEAR(loss, 1.9 * 1.9, 1e-5);
    const auto p = net.parameters();
    EXPECT_NEAR(p[0].values[0], wd == 0.0 ? 0.51 : 0.49, 1e-6) << "wd " << wd;
    EXPECT_NEAR(p[1].values[0], 0.11, 1e-6) << "wd " << wd;  // -3.8 + 20 * 0.1 = -1.8 < 0
    EXPECT_EQ(adam.steps(), 1);
  }
}

// Three steps against Adam written out in double (Kingma & Ba 2015, Alg. 1, with
// PyTorch's L2 weight decay) for the same 1-1 net and sample.
TEST(Adam, MatchesTheAlgorithmWrittenOut) {
  TB_SKIP_WITHOUT_TORCH();
  const double lr = 0.05, wd = 0.1, b1 = 0.9, b2 = 0.999, eps = 1e-8, x = 2.0, y = 3.0;
  Mlp net(MlpSpec::Make(1, {}, 1, Activation::kIdentity), 1);
  net.setParameters({Tensor("layers.0.weight", {1, 1}, {0.5f}), Tensor("layers.0.bias", {1}, {0.1f})});
  Adam adam(AdamOptions{lr, wd});
  double p[2] = {0.5, 0.1}, m[2] = {0, 0}, v[2] = {0, 0};
  for (int t = 1; t <= 3; ++t) {
    adam.stepMse(net, Eigen::MatrixXd::Constant(1, 1, x), Eigen::MatrixXd::Constant(1, 1, y));
    const double r = p[0] * x + p[1] - y;
    const double g[2] = {2 * r * x + wd * p[0], 2 * r + wd * p[1]};
    for (int i = 0; i < 2; ++i) {
      m[i] = b1 * m[i] + (1 - b1) * g[i];
      v[i] = b2 * v[i] + (1 - b2) * g[i] * g[i];
      const double mh = m[i] / (1 - std::pow(b1, t)), vh = v[i] / (1 - std::pow(b2, t));
      p[i] -= lr * mh / (std::sqrt(vh) + eps);
    }
    const auto q = net.parameters();
    EXPECT_NEAR(q[0].values[0], p[0], 2e-6) << "step " << t;
    EXPECT_NEAR(q[1].values[0], p[1], 2e-6) << "step " << t;
  }
}

// y = A x + c is in the span of one linear layer: Adam recovers A and c.
TEST(Adam, FitsAKnownLinearMap) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::Matrix<double, 2, 3> A;
  A << 0.8, -0.3, 0.5, -1.2, 0.4, 0.9;
  const Eigen::Vector2d c(0.25, -0.6);
  const Eigen::MatrixXd x = RandomMatrix(256, 3, 11);
  const Eigen::MatrixXd y = (x * A.transpose()).rowwise() + c.transpose();
  Mlp net(MlpSpec::Make(3, {}, 2, Activation::kIdentity), 5);
  Adam adam(AdamOptions{0.02});
  double loss = 0.0;
  for (int i = 0; i < 1500; ++i) loss = adam.stepMse(net, x, y);
  EXPECT_LT(loss, 1e-8);
  const auto p = net.parameters();
  for (int r = 0; r < 2; ++r) {
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[0].values[r * 3 + k], A(r, k), 1e-3);
    EXPECT_NEAR(p[1].values[r], c[r], 1e-3);
  }
}

TEST(Adam, LearnsXor) {
  TB_SKIP_WITHOUT_TORCH();
  Eigen::MatrixXd x(4, 2), y(4, 1);
  x << 0, 0, 0, 1, 1, 0, 1, 1;
  y << 0, 1, 1, 0;
  Mlp net(MlpSpec::Make(2, {8}, 1, Activation::kTanh), 3);
  Adam adam(AdamOptions{0.05});
  double loss = 1.0;
  for (int i = 0; i < 1000; ++i) loss = adam.stepMse(net, x, y);
  EXPECT_LT(loss, 1e-4);
  const Eigen::MatrixXd out = net.forward(x);
  for (int r = 0; r < 4; ++r) EXPECT_NEAR(out(r, 0), y(r, 0), 0.02) << "row " << r;
}

// dLoss/dOut of the mean squared error is 2 (out - y) / (rows * cols): feeding that
// gradient must step exactly like stepMse.
TEST(Adam, OutputGradientStepEqualsTheMseStep) {
  TB_SKIP_WITHOUT_TORCH();
  const MlpSpec spec = MlpSpec::Make(3, {6}, 2, Activation::kRelu);
  Mlp a(spec, 9), b(spec, 9);
  Adam adam_a, adam_b;
  const Eigen::MatrixXd x = RandomMatrix(10, 3, 1), y = RandomMatrix(10, 2, 2);
  for (int i = 0; i < 3; ++i) {
    adam_a.stepMse(a, x, y);
    adam_b.stepOutputGradient(b, x, 2.0 * (b.forward(x) - y) / double(y.size()));
  }
  const auto pa = a.parameters(), pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i)
    for (std::size_t k = 0; k < pa[i].values.size(); ++k)
      EXPECT_NEAR(pa[i].values[k], pb[i].values[k], 1e-6) << pa[i].name;
}

TEST(Adam, SameSeedAndDataGiveBitIdenticalWeightsInAnyThread) {
  TB_SKIP_WITHOUT_TORCH();
  const MlpSpec spec = MlpSpec::Make(4, {32, 32}, 3, Activation::kTanh);
  const Eigen::MatrixXd x = RandomMatrix(200, 4, 21), y = RandomMatrix(200, 3, 22);
  auto train = [&](std::uint64_t seed) {
    Mlp net(spec, seed);
    Adam adam(AdamOptions{1e-3, 1e-5});
    for (int i = 0; i < 50; ++i) adam.stepMse(net, x, y);
    return net;
  };
  const Mlp first = train(1), second = train(1), other = train(2);
  Mlp in_thread(spec, 0);
  std::thread([&] { in_thread = train(1); }).join();
  EXPECT_TRUE(SameParameters(first, second));
  EXPECT_TRUE(SameParameters(first, in_thread));
  EXPECT_FALSE(SameParameters(first, other));
}

TEST(Mlp, CopiesAreDeep) {
  TB_SKIP_WITHOUT_TORCH();
  const MlpSpec spec = MlpSpec::Make(2, {4}, 1, Activation::kTanh);
  const Eigen::MatrixXd x = RandomMatrix(8, 2, 1), y = RandomMatrix(8, 1, 2);
  Mlp original(spec, 1);
  Adam adam;
  adam.stepMse(original, x, y);
  const Mlp before = original;
  Mlp copy = original;
  Adam adam_copy = adam;
  adam_copy.stepMse(copy, x, y);
  EXPECT_TRUE(SameParameters(original, before));
  EXPECT_FALSE(SameParameters(copy, before));
  adam.stepMse(original, x, y);  // the copied Adam continued exactly like the original
  EXPECT_TRUE(SameParameters(original, copy));
}

TEST(Mlp, RejectsBadShapesAndKeepsItsWeights) {
  TB_SKIP_WITHOUT_TORCH();
  Mlp net(MlpSpec::Make(2, {3}, 1, Activation::kTanh), 1);
  const Mlp before = net;
  EXPECT_THROW(net.forward(Eigen::MatrixXd::Zero(4, 3)), std::invalid_argument);
  auto p = net.parameters();
  p[2].shape = {3, 1};
  try {
    net.setParameters(p, "policy.pt");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "policy.pt: layers.1.weight: expected shape [1, 3], got [3, 1]");
  }
  EXPECT_TRUE(SameParameters(net, before));
  Adam adam;
  adam.stepMse(net, Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1));
  Mlp bigger(MlpSpec::Make(2, {5}, 1, Activation::kTanh), 1);
  EXPECT_THROW(adam.stepMse(bigger, Eigen::MatrixXd::Zero(2, 2), Eigen::MatrixXd::Zero(2, 1)),
               std::invalid_argument);
}

TEST(MlpSpec, ValidateNamesTheField) {
  try {
    Validate(MlpSpec{{4, 0, 2}, {Activation::kTanh, Activation::kIdentity}}, "actor.json");
    FAIL() << "expected UserError";
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "actor.json: sizes[1]: expected a positive layer size, got 0");
  }
  EXPECT_THROW(Validate(MlpSpec{{4, 2}, {}}), UserError);
  EXPECT_EQ(ParseActivation("relu", "x", "y"), Activation::kRelu);
  EXPECT_THROW(ParseActivation("sigmoid", "x", "y"), UserError);
}

}  // namespace
}  // namespace tb
