#include "engine/learning/ddpg.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/learning/exploration_noise.h"
#include "engine/learning/replay_buffer.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

// A 1-D control problem with a known optimal policy: s' = s + a, reward -s'^2,
// episodes of 10 steps from s0 ~ U(-1, 1). Reaching 0 at once and staying there
// is optimal for any gamma, so a*(s) = -s (inside the box [-2, 1]: the box's
// centre -0.5 and half-range 1.5 exercise the tanh scaling).
DdpgSpec ControlSpec() {
  DdpgSpec spec;
  spec.state_dim = 1;
  spec.action_low = {-2.0};
  spec.action_high = {1.0};
  return spec;
}

DdpgOptions ControlOptions() {
  DdpgOptions o;  // gamma 0.99, tau 0.005, lr 1e-4 / 1e-3, batch 64
  o.noise.sigma = 0.2;
  return o;
}

void RunEpisodes(DdpgAgent& agent, int episodes, std::mt19937& rng) {
  std::uniform_real_distribution<double> start(-1.0, 1.0);
  for (int e = 0; e < episodes; ++e) {
    agent.resetNoise();
    Eigen::VectorXd s(1);
    s << start(rng);
    for (int t = 0; t < 10; ++t) {
      const Eigen::VectorXd a = agent.explore(s);
      const Eigen::VectorXd s2 = (s + a).cwiseMax(-3.0).cwiseMin(3.0);
      agent.observe(s, a, -s2.squaredNorm(), s2, t == 9);
      agent.update();
      s = s2;
    }
  }
}

TEST(Ddpg, LearnsTheOptimalActionOfA1DControlProblem) {
  TB_SKIP_WITHOUT_TORCH();
  DdpgAgent agent(ControlSpec(), ControlOptions(), 1);
  std::mt19937 rng(2);
  // |mu(s) - a*(s)| over s = -0.8, -0.7, ..., 0.8: {mean, worst}.
  auto error = [&] {
    double worst = 0.0, sum = 0.0;
    for (int i = 0; i <= 16; ++i) {
      const double s = -0.8 + 0.1 * i, e = std::abs(agent.act(Eigen::VectorXd::Constant(1, s))[0] + s);
      worst = std::max(worst, e);
      sum += e / 17.0;
    }
    return std::make_pair(sum, worst);
  };
  const double before = error().first;
  RunEpisodes(agent, 300, rng);
  const auto [mean, worst] = error();
  EXPECT_GT(before, 0.3);
  // DDPG's critic is an approximation: within 3 % (mean) and 7 % (worst) of the
  // action range 3 (seeds 1-6 of this setup: mean 0.035-0.08, worst 0.09-0.19).
  EXPECT_LT(mean, 0.1);
  EXPECT_LT(worst, 0.2);
  // Q of the optimal action beats Q of a poor one.
  const Eigen::VectorXd s = Eigen::VectorXd::Constant(1, 0.5);
  EXPECT_GT(agent.q(s, Eigen::VectorXd::Constant(1, -0.5)), agent.q(s, Eigen::VectorXd::Constant(1, 0.5)));
}

TEST(Ddpg, ActionsStayInTheBox) {
  TB_SKIP_WITHOUT_TORCH();
  DdpgOptions o = ControlOptions();
  o.noise.sigma = 5.0;  // would leave the box without the clip
  DdpgAgent agent(ControlSpec(), o, 3);
  for (double s = -50; s <= 50; s += 5) {
    const double a = agent.act(Eigen::VectorXd::Constant(1, s))[0];
    const double e = agent.explore(Eigen::VectorXd::Constant(1, s))[0];
    EXPECT_GE(a, -2.0);
    EXPECT_LE(a, 1.0);
    EXPECT_GE(e, -2.0);
    EXPECT_LE(e, 1.0);
  }
}

// After one update, each target parameter is (1 - tau) old_target + tau new_online.
TEST(Ddpg, TargetsFollowBySoftUpdates) {
  TB_SKIP_WITHOUT_TORCH();
  DdpgOptions o = ControlOptions();
  o.warmup = 4;
  o.batch_size = 4;
  DdpgAgent agent(ControlSpec(), o, 4);
  for (int i = 0; i < 4; ++i)
    agent.observe(Eigen::VectorXd::Constant(1, 0.1 * i), Eigen::VectorXd::Constant(1, -0.1), -0.01 * i,
                  Eigen::VectorXd::Constant(1, 0.1 * i - 0.1), i == 3);
  const auto before = agent.parameters();
  EXPECT_TRUE(agent.update().updated);
  const auto after = agent.parameters();
  int checked = 0;
  for (const NamedTensor& t : after) {
    for (const char* net : {"actor.", "critic."}) {
      if (t.name.rfind(net, 0) != 0) continue;
      const std::string target = std::string(net).substr(0, std::string(net).size() - 1) + "_target." + t.name.substr(std::string(net).size());
      const NamedTensor* old_target = FindTensor(before, target);
      const NamedTensor* new_target = FindTensor(after, target);
      ASSERT_TRUE(old_target && new_target) << target;
      for (std::size_t k = 0; k < t.values.size(); ++k)
        EXPECT_NEAR(new_target->values[k], (1 - o.tau) * old_target->values[k] + o.tau * t.values[k], 1e-7);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);  // 3 layers x (weight, bias) x 2 networks
}

TEST(Ddpg, SameSeedAndTransitionsGiveBitIdenticalWeights) {
  TB_SKIP_WITHOUT_TORCH();
  auto run = [](std::uint64_t seed) {
    DdpgAgent agent(ControlSpec(), ControlOptions(), seed);
    std::mt19937 rng(5);
    RunEpisodes(agent, 12, rng);
    return agent.parameters();
  };
  const auto a = run(6), b = run(6), c = run(7);
  bool ab = true, ac = true;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ab = ab && a[i].values == b[i].values;
    ac = ac && a[i].values == c[i].values;
  }
  EXPECT_TRUE(ab);
  EXPECT_FALSE(ac);
}

TEST(ReplayBuffer, RingAndUniformSampling) {
  ReplayBuffer buffer(3, 1, 1);
  for (int i = 0; i < 5; ++i)
    buffer.add(Eigen::VectorXd::Constant(1, i), Eigen::VectorXd::Constant(1, -i), i, Eigen::VectorXd::Constant(1, i + 1), false);
  EXPECT_EQ(buffer.size(), 3);
  std::mt19937_64 rng(1);
  TransitionBatch batch;
  buffer.sample(3000, rng, batch);
  int counts[5] = {0, 0, 0, 0, 0};
  for (int i = 0; i < 3000; ++i) {
    const int s = static_cast<int>(batch.states(i, 0));
    ++counts[s];
    EXPECT_EQ(batch.next_states(i, 0), s + 1);
    EXPECT_EQ(batch.rewards[i], s);
  }
  EXPECT_EQ(counts[0] + counts[1], 0);  // overwritten
  for (int s = 2; s < 5; ++s) EXPECT_NEAR(counts[s], 1000, 100);  // ~5.5 standard deviations
}

// OU with theta dt = 1 forgets at once: x = sigma N(0, 1), like Gaussian noise;
// its stationary std is sigma / sqrt(2 theta - theta^2 dt) for the Euler step.
TEST(ExplorationNoise, OrnsteinUhlenbeckHasItsStationarySpread) {
  NoiseOptions o;
  o.kind = NoiseKind::kOrnsteinUhlenbeck;
  o.sigma = 0.2;
  o.theta = 0.15;
  ExplorationNoise noise(o, 1);
  std::mt19937_64 rng(1);
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < 1000; ++i) noise.sample(rng);
  for (int i = 0; i < n; ++i) sum2 += std::pow(noise.sample(rng)[0], 2);
  const double expected = 0.2 / std::sqrt(2 * 0.15 - 0.15 * 0.15);
  EXPECT_NEAR(std::sqrt(sum2 / n), expected, 0.03 * expected);
  noise.reset();
  std::mt19937_64 a(9), b(9);
  ExplorationNoise g1(NoiseOptions{}, 2), g2(NoiseOptions{}, 2);
  EXPECT_EQ(g1.sample(a), g2.sample(b));
}

}  // namespace
}  // namespace tb
