#include "engine/learning/gaussian_policy.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// All weights zero, so the action mean is the actor's last bias and V(s) the
// critic's last bias whatever the state.
GaussianPolicy ConstantPolicy(const Eigen::Vector2d& mean, const Eigen::Vector2d& log_std, double value) {
  GaussianPolicySpec spec;
  spec.state_dim = 3;
  spec.action_dim = 2;
  spec.hidden = {4};
  GaussianPolicy policy(spec, 1);
  std::vector<NamedTensor> p = policy.parameters();
  for (NamedTensor& t : p) std::fill(t.values.begin(), t.values.end(), 0.f);
  for (NamedTensor& t : p) {
    if (t.name == "actor.layers.1.bias") t.values = {float(mean[0]), float(mean[1])};
    if (t.name == "critic.layers.1.bias") t.values = {float(value)};
    if (t.name == "log_std") t.values = {float(log_std[0]), float(log_std[1])};
  }
  policy.setParameters(p);
  return policy;
}

TEST(GaussianPolicy, DefaultsAreTeachMesMappingPolicy) {
  TB_SKIP_WITHOUT_TORCH();
  GaussianPolicySpec spec;
  spec.state_dim = 5;
  spec.action_dim = 5;
  const GaussianPolicy policy(spec, 3);
  std::vector<std::string> names;
  for (const NamedTensor& t : policy.parameters()) names.push_back(t.name + ShapeText(t.shape));
  EXPECT_EQ(names, (std::vector<std::string>{
                       "actor.layers.0.weight[64, 5]", "actor.layers.0.bias[64]",
                       "actor.layers.1.weight[64, 64]", "actor.layers.1.bias[64]",
                       "actor.layers.2.weight[5, 64]", "actor.layers.2.bias[5]",
                       "critic.layers.0.weight[64, 5]", "critic.layers.0.bias[64]",
                       "critic.layers.1.weight[64, 64]", "critic.layers.1.bias[64]",
                       "critic.layers.2.weight[1, 64]", "critic.layers.2.bias[1]", "log_std[5]"}));
  EXPECT_EQ(policy.logStd(), Eigen::VectorXd::Zero(5));
}

// log N(a; mu, sigma^2) = sum_k -0.5 ((a_k - mu_k) / sigma_k)^2 - ln sigma_k - 0.5 ln(2 pi).
TEST(GaussianPolicy, LogProbIsTheGaussianDensity) {
  TB_SKIP_WITHOUT_TORCH();
  const Eigen::Vector2d mu(0.5, -1.0), log_std(std::log(0.5), std::log(2.0));
  const GaussianPolicy policy = ConstantPolicy(mu, log_std, 0.75);
  Eigen::MatrixXd states = Eigen::MatrixXd::Random(3, 3), actions(3, 2);
  actions << 0.5, -1.0, 1.0, 0.0, -0.25, 3.0;
  const Eigen::VectorXd logp = policy.logProbBatch(states, actions);
  for (int r = 0; r < 3; ++r) {
    double expected = 0.0;
    for (int k = 0; k < 2; ++k) {
      const double sigma = std::exp(log_std[k]), z = (actions(r, k) - mu[k]) / sigma;
      expected += -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2 * M_PI);
    }
    EXPECT_NEAR(logp[r], expected, 1e-5) << "row " << r;
  }
  EXPECT_NEAR((policy.act(Eigen::Vector3d(1, 2, 3)) - mu).norm(), 0.0, 1e-7);
  EXPECT_NEAR(policy.valueBatch(states)[2], 0.75, 1e-7);
}

TEST(GaussianPolicy, SamplesHaveTheMeanAndStdAndFollowTheSeed) {
  TB_SKIP_WITHOUT_TORCH();
  const Eigen::Vector2d mu(0.5, -1.0), log_std(std::log(0.5), std::log(2.0));
  const GaussianPolicy policy = ConstantPolicy(mu, log_std, 0.0);
  const int n = 20000;
  const Eigen::MatrixXd states = Eigen::MatrixXd::Zero(n, 3);
  const Eigen::MatrixXd a = policy.sampleBatch(states, 17);
  for (int k = 0; k < 2; ++k) {
    const double sigma = std::exp(log_std[k]);
    const double mean = a.col(k).mean();
    const double sd = std::sqrt((a.col(k).array() - mean).square().sum() / (n - 1));
    EXPECT_NEAR(mean, mu[k], 4 * sigma / std::sqrt(n)) << k;  // 4 standard errors
    EXPECT_NEAR(sd, sigma, 0.03 * sigma) << k;                // about 6 standard errors
  }
  EXPECT_EQ(policy.sampleBatch(states, 17), a);
  EXPECT_NE(policy.sampleBatch(states, 18), a);
  EXPECT_EQ(policy.sample(Eigen::Vector3d::Zero(), 17), policy.sample(Eigen::Vector3d::Zero(), 17));
}

TEST(GaussianPolicy, CopiesAreDeepAndShapesAreChecked) {
  TB_SKIP_WITHOUT_TORCH();
  GaussianPolicySpec spec;
  spec.state_dim = 2;
  spec.action_dim = 1;
  spec.initial_log_std = -0.5;
  GaussianPolicy a(spec, 1);
  const GaussianPolicy b = a;
  auto p = a.parameters();
  for (NamedTensor& t : p)
    if (t.name == "log_std") t.values = {0.25f};
  a.setParameters(p);
  EXPECT_NEAR(a.logStd()[0], 0.25, 1e-7);
  EXPECT_NEAR(b.logStd()[0], -0.5, 1e-7);
  for (NamedTensor& t : p)
    if (t.name == "log_std") t.shape = {1, 1};
  EXPECT_THROW(a.setParameters(p, "p.pt"), UserError);
  EXPECT_THROW(a.actBatch(Eigen::MatrixXd::Zero(2, 3)), std::invalid_argument);
  spec.action_dim = 0;
  EXPECT_THROW(GaussianPolicy(spec, 1), UserError);
}

}  // namespace
}  // namespace tb
