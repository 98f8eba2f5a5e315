#include "engine/learning/ppo.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// A contextual bandit with a known optimum: the best action for state s is
// a*(s) = M s + c. Rewards: -|a - a*|^2, or TeachMe's L_p3 shape exp(-2 |a - a*|).
Eigen::Vector2d Optimum(const Eigen::Vector2d& s) {
  Eigen::Matrix2d M;
  M << 0.5, -0.3, 0.2, 0.4;
  return M * s + Eigen::Vector2d(0.3, -0.2);
}

Eigen::MatrixXd RandomStates(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd s(n, 2);
  for (int i = 0; i < n; ++i) s.row(i) << u(rng), u(rng);
  return s;
}

GaussianPolicy BanditPolicy(std::uint64_t seed) {
  GaussianPolicySpec spec;
  spec.state_dim = 2;
  spec.action_dim = 2;
  return GaussianPolicy(spec, seed);
}

PpoOptions BanditOptions() {
  PpoOptions o;
  o.lr = 3e-3;
  o.epochs = 4;
  o.entropy_coef = 0.0;
  o.weight_decay = 0.0;
  return o;
}

// |act(s) - a*(s)| on a 7 x 7 grid over [-0.9, 0.9]^2: {mean, worst}.
std::pair<double, double> GridError(const GaussianPolicy& policy) {
  double worst = 0.0, sum = 0.0;
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) {
      const Eigen::Vector2d s(-0.9 + 0.3 * i, -0.9 + 0.3 * j);
      const double e = (policy.act(s) - Optimum(s)).norm();
      worst = std::max(worst, e);
      sum += e;
    }
  return {sum / 49.0, worst};
}

TEST(Ppo, ConvergesToTheBanditOptimum) {
  TB_SKIP_WITHOUT_TORCH();
  for (bool exponential : {false, true}) {
    PpoTrainer trainer(BanditPolicy(1), BanditOptions(), 2);
    std::mt19937 rng(3);
    const double before = GridError(trainer.policy()).first;
    PpoStats stats;
    for (int update = 0; update < 200; ++update) {
      const Eigen::MatrixXd states = RandomStates(64, rng);
      // 4 actions per state, scored against that state's optimum (state_rows).
      stats = trainer.sampleAndUpdate(
          states,
          [&](const Eigen::MatrixXd& actions, const std::vector<int>& rows) {
            Eigen::VectorXd r(actions.rows());
            for (int i = 0; i < actions.rows(); ++i) {
              const double d = (actions.row(i).transpose() - Optimum(states.row(rows[i]).transpose())).norm();
              r[i] = exponential ? std::exp(-2.0 * d) : -d * d;
            }
            return r;
          },
          4);
    }
    EXPECT_GT(before, 0.3) << "the untrained policy should be far from the optimum";
    const auto [mean_error, worst_error] = GridError(trainer.policy());
    EXPECT_LT(mean_error, 0.04) << (exponential ? "exp(-2 d)" : "-d^2");
    EXPECT_LT(worst_error, 0.1) << (exponential ? "exp(-2 d)" : "-d^2");
    EXPECT_LT(trainer.policy().logStd().maxCoeff(), std::log(0.3)) << "exploration narrows";
    EXPECT_EQ(stats.samples, 256);
    EXPECT_EQ(stats.gradient_steps, 4 * 4);
  }
}

// One gradient step on the whole batch: at its start the ratio is 1, so the
// clipped surrogate is -mean(normalised advantage) = 0, and the value loss is
// mean((V(s) - r)^2) of the policy before the step.
TEST(Ppo, OneStepStatsAtRatioOne) {
  TB_SKIP_WITHOUT_TORCH();
  PpoOptions o = BanditOptions();
  o.epochs = 1;
  o.minibatch_size = 1000;
  PpoTrainer trainer(BanditPolicy(4), o, 5);
  std::mt19937 rng(6);
  const Eigen::MatrixXd s = RandomStates(100, rng);
  const Eigen::MatrixXd a = trainer.sample(s);
  const Eigen::VectorXd r = -(a - s).rowwise().squaredNorm();
  const double value_loss = (trainer.policy().valueBatch(s) - r).squaredNorm() / 100.0;
  const PpoStats stats = trainer.update(s, a, r);
  EXPECT_EQ(stats.gradient_steps, 1);
  EXPECT_NEAR(stats.policy_loss, 0.0, 1e-6);
  EXPECT_NEAR(stats.value_loss, value_loss, 1e-5 * value_loss);
  EXPECT_NEAR(stats.mean_reward, r.mean(), 1e-12);
  EXPECT_NEAR(stats.entropy, 2 * 0.5 * (1 + std::log(2 * M_PI)), 0.05);  // log_std near 0
}

bool SameParameters(const GaussianPolicy& a, const GaussianPolicy& b) {
  const auto pa = a.parameters(), pb = b.parameters();
  for (std::size_t i = 0; i < pa.size(); ++i)
    if (pa[i].values != pb[i].values) return false;
  return pa.size() == pb.size();
}

TEST(Ppo, SameSeedAndDataGiveBitIdenticalWeights) {
  TB_SKIP_WITHOUT_TORCH();
  auto run = [](std::uint64_t trainer_seed) {
    PpoTrainer trainer(BanditPolicy(7), PpoOptions{}, trainer_seed);
    std::mt19937 rng(8);
    for (int update = 0; update < 3; ++update) {
      const Eigen::MatrixXd s = RandomStates(300, rng);
      const Eigen::MatrixXd a = trainer.sample(s);
      trainer.update(s, a, -(a - s).rowwise().squaredNorm());
    }
    return trainer;
  };
  const PpoTrainer a = run(9), b = run(9), c = run(10);
  EXPECT_TRUE(SameParameters(a.policy(), b.policy()));
  EXPECT_FALSE(SameParameters(a.policy(), c.policy()));
}

TEST(Ppo, RejectsBadBatches) {
  TB_SKIP_WITHOUT_TORCH();
  PpoTrainer trainer(BanditPolicy(1), PpoOptions{}, 1);
  const Eigen::MatrixXd s = Eigen::MatrixXd::Zero(4, 2), a = Eigen::MatrixXd::Zero(4, 2);
  EXPECT_THROW(trainer.update(s, a, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Eigen::VectorXd r = Eigen::VectorXd::Zero(4);
  r[2] = std::nan("");
  EXPECT_THROW(trainer.update(s, a, r), std::invalid_argument);
  EXPECT_THROW(trainer.update(s, Eigen::MatrixXd::Zero(4, 3), Eigen::VectorXd::Zero(4)), std::invalid_argument);
  PpoOptions bad;
  bad.clip = 0.0;
  EXPECT_THROW(PpoTrainer(BanditPolicy(1), bad, 1), std::invalid_argument);
}

}  // namespace
}  // namespace tb
