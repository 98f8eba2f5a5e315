#include "engine/learning/vae.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// NAO-like training poses: two joint patterns over a phase (10 joint angles, rad),
// like TeachMe's reference motions, with 0.01 rad noise. The data's own spread
// (about 0.45 rad per joint) is what a model that learned nothing would miss by.
Eigen::MatrixXd JointPatterns(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
  std::normal_distribution<double> noise(0.0, 0.01);
  Eigen::MatrixXd x(n, 10);
  for (int i = 0; i < n; ++i) {
    const double p = phase(rng), pattern = i % 2 ? 1.0 : -1.0;
    for (int j = 0; j < 10; ++j)
      x(i, j) = 0.6 * std::sin(p + 0.6 * j) + 0.3 * pattern * std::cos(0.5 * j) + noise(rng);
  }
  return x;
}

VaeSpec NaoVaeSpec() {
  VaeSpec spec;  // TeachMe's layer sizes
  spec.input_dim = 10;
  spec.latent_dim = 5;
  return spec;
}

double RmsError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return std::sqrt((a - b).squaredNorm() / static_cast<double>(a.size()));
}

TEST(Vae, ShapesAndNames) {
  TB_SKIP_WITHOUT_TORCH();
  VaeSpec spec = NaoVaeSpec();
  spec.input_dim = 75;
  const Vae vae(spec, 1);
  std::vector<std::string> names;
  for (const NamedTensor& t : vae.parameters()) names.push_back(t.name + ShapeText(t.shape));
  EXPECT_EQ(names, (std::vector<std::string>{
                       "encoder.layers.0.weight[200, 75]", "encoder.layers.0.bias[200]",
                       "encoder.layers.1.weight[100, 200]", "encoder.layers.1.bias[100]",
                       "encoder.layers.2.weight[50, 100]", "encoder.layers.2.bias[50]",
                       "mean_head.weight[5, 50]", "mean_head.bias[5]", "log_var_head.weight[5, 50]",
                       "log_var_head.bias[5]", "decoder.layers.0.weight[50, 5]", "decoder.layers.0.bias[50]",
                       "decoder.layers.1.weight[100, 50]", "decoder.layers.1.bias[100]",
                       "decoder.layers.2.weight[200, 100]", "decoder.layers.2.bias[200]",
                       "decoder.layers.3.weight[75, 200]", "decoder.layers.3.bias[75]"}));
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(3, 75);
  EXPECT_EQ(vae.encode(x).cols(), 5);
  EXPECT_EQ(vae.decode(vae.encode(x)).cols(), 75);
  EXPECT_EQ(vae.reconstruct(x), vae.decode(vae.encode(x)));
}

// With the heads' weights zeroed, q(z|x) = N(b_mean, exp(b_log_var)) for every x and
// the KL term is -0.5 sum_k (1 + b_log_var - b_mean^2 - exp(b_log_var)).
TEST(Vae, KlTermIsTheClosedForm) {
  TB_SKIP_WITHOUT_TORCH();
  Vae vae(NaoVaeSpec(), 2);
  auto p = vae.parameters();
  const std::vector<float> bm = {0.5f, -1.0f, 0.0f, 2.0f, 0.25f}, bv = {0.0f, -1.0f, 0.5f, 1.0f, -2.0f};
  for (NamedTensor& t : p) {
    if (t.name == "mean_head.weight" || t.name == "log_var_head.weight") std::fill(t.values.begin(), t.values.end(), 0.f);
    if (t.name == "mean_head.bias") t.values = bm;
    if (t.name == "log_var_head.bias") t.values = bv;
  }
  vae.setParameters(p);
  double kl = 0.0;
  for (int k = 0; k < 5; ++k) kl += -0.5 * (1.0 + bv[k] - bm[k] * bm[k] - std::exp(bv[k]));
  const Eigen::MatrixXd x = JointPatterns(16, 1);
  EXPECT_NEAR((vae.encode(x).row(3).transpose() - Eigen::Map<const Eigen::VectorXf>(bm.data(), 5).cast<double>()).norm(), 0.0, 1e-7);
  VaeTrainer trainer(vae, VaeTrainOptions{}, 3);
  const VaeStats stats = trainer.step(x);
  EXPECT_NEAR(stats.kl, kl, 1e-5);
  EXPECT_NEAR(stats.loss, stats.reconstruction + kl, 1e-4);
  EXPECT_EQ(stats.batches, 1);
}

TEST(Vae, ReconstructsItsTrainingSet) {
  TB_SKIP_WITHOUT_TORCH();
  const Eigen::MatrixXd data = JointPatterns(512, 4);
  const double spread = std::sqrt((data.rowwise() - data.colwise().mean()).squaredNorm() / data.size());
  // Batch 128 and lr 1e-3 as TeachMe; beta 0.01 (a Gaussian decoder of variance 0.005
  // rad^2 per joint): beta 1 would ask for only ~0.5 rad^2 and blur the poses.
  VaeTrainOptions o;
  o.beta = 0.01;
  VaeTrainer trainer(Vae(NaoVaeSpec(), 5), o, 6);
  const double before = RmsError(trainer.vae().reconstruct(data), data);
  VaeStats last;
  for (int epoch = 0; epoch < 200; ++epoch) last = trainer.trainEpoch(data);
  const double after = RmsError(trainer.vae().reconstruct(data), data);
  EXPECT_GT(spread, 0.4);
  EXPECT_GT(before, 0.3);
  EXPECT_LT(after, 0.05) << "rad RMS per joint (the data spread is " << spread << ")";
  EXPECT_EQ(last.batches, 4);
  EXPECT_GT(last.kl, 0.0);
}

TEST(Vae, SameSeedAndDataGiveBitIdenticalWeights) {
  TB_SKIP_WITHOUT_TORCH();
  const Eigen::MatrixXd data = JointPatterns(300, 7);
  auto run = [&](std::uint64_t seed) {
    VaeTrainer trainer(Vae(NaoVaeSpec(), 8), VaeTrainOptions{}, seed);
    for (int epoch = 0; epoch < 3; ++epoch) trainer.trainEpoch(data);
    return trainer.vae().parameters();
  };
  const auto a = run(9), b = run(9), c = run(10);
  bool same_ab = true, same_ac = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same_ab = same_ab && a[i].values == b[i].values;
    same_ac = same_ac && a[i].values == c[i].values;
  }
  EXPECT_TRUE(same_ab);
  EXPECT_FALSE(same_ac);
}

}  // namespace
}  // namespace tb
