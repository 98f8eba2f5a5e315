// engine/learning timings. Baseline: a plain Eigen forward pass of TeachMe's 2x64
// tanh actor (5 -> 64 -> 64 -> 5, float) on 64 states; report the others as ratios
// against it. Targets: a phase-3 PPO update (64 taught frames, 2 epochs) under
// 50 ms; GRU generation of 180 samples (5 GRU + 5 dense layers) under 5 ms.
#include <random>

#include <benchmark/benchmark.h>

#include "engine/learning/ddpg.h"
#include "engine/learning/gru_regressor.h"
#include "engine/learning/ppo.h"
#include "engine/learning/vae.h"

namespace {

using namespace tb;

Eigen::MatrixXd Random(int rows, int cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::MatrixXd m(rows, cols);
  for (int i = 0; i < m.size(); ++i) m.data()[i] = u(rng);
  return m;
}

GaussianPolicySpec TeachMePolicy() {
  GaussianPolicySpec spec;
  spec.state_dim = 5;
  spec.action_dim = 5;
  return spec;
}

// Baseline: the 2x64 tanh actor's forward pass in Eigen (float, column-major batch).
void BM_EigenMlpForwardBaseline(benchmark::State& state) {
  const int batch = static_cast<int>(state.range(0));
  const Eigen::MatrixXf w0 = Eigen::MatrixXf::Random(64, 5), w1 = Eigen::MatrixXf::Random(64, 64);
  const Eigen::MatrixXf w2 = Eigen::MatrixXf::Random(5, 64);
  const Eigen::VectorXf b0 = Eigen::VectorXf::Random(64), b1 = Eigen::VectorXf::Random(64);
  const Eigen::VectorXf b2 = Eigen::VectorXf::Random(5);
  const Eigen::MatrixXf x = Eigen::MatrixXf::Random(5, batch);
  Eigen::MatrixXf h0(64, batch), h1(64, batch), y(5, batch);
  for (auto _ : state) {
    h0.noalias() = w0 * x;
    h0 = (h0.colwise() + b0).array().tanh().matrix();
    h1.noalias() = w1 * h0;
    h1 = (h1.colwise() + b1).array().tanh().matrix();
    y.noalias() = w2 * h1;
    y.colwise() += b2;
    benchmark::DoNotOptimize(y.data());
  }
}
BENCHMARK(BM_EigenMlpForwardBaseline)->Arg(64)->Arg(2048)->Unit(benchmark::kMicrosecond);

// The same forward pass through libtorch (GaussianPolicy::actBatch, double in/out).
void BM_PolicyAct(benchmark::State& state) {
  const GaussianPolicy policy(TeachMePolicy(), 1);
  const Eigen::MatrixXd s = Random(static_cast<int>(state.range(0)), 5, 2);
  for (auto _ : state) benchmark::DoNotOptimize(policy.actBatch(s));
}
BENCHMARK(BM_PolicyAct)->Arg(1)->Arg(64)->Arg(2048)->Unit(benchmark::kMicrosecond);

// args: samples, epochs (64 x 2: TeachMe phase 3, lr 1e-3; 2048 x 10: phase 2).
void BM_PpoUpdate(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  PpoOptions o;
  o.epochs = static_cast<int>(state.range(1));
  o.lr = n == 64 ? 1e-3 : 1e-4;
  PpoTrainer trainer(GaussianPolicy(TeachMePolicy(), 1), o, 2);
  const Eigen::MatrixXd s = Random(n, 5, 3);
  const Eigen::MatrixXd a = trainer.sample(s);
  const Eigen::VectorXd r = (-2.0 * (a - s).rowwise().norm().array()).exp().matrix();
  for (auto _ : state) {
    PpoTrainer copy = trainer;  // the same update every iteration
    benchmark::DoNotOptimize(copy.update(s, a, r));
  }
}
BENCHMARK(BM_PpoUpdate)->Args({64, 2})->Args({2048, 10})->Unit(benchmark::kMillisecond);

// Copying the trainer (what BM_PpoUpdate and updateAsync add to an update).
void BM_PpoTrainerCopy(benchmark::State& state) {
  const PpoTrainer trainer(GaussianPolicy(TeachMePolicy(), 1), PpoOptions{}, 2);
  for (auto _ : state) {
    PpoTrainer copy = trainer;
    benchmark::DoNotOptimize(&copy);
  }
}
BENCHMARK(BM_PpoTrainerCopy)->Unit(benchmark::kMicrosecond);

// One VAE step on a batch of 128: arg = input size (10: NAO poses, 75: skeletons).
void BM_VaeStep(benchmark::State& state) {
  VaeSpec spec;
  spec.input_dim = static_cast<int>(state.range(0));
  spec.latent_dim = 5;
  VaeTrainer trainer(Vae(spec, 1), VaeTrainOptions{}, 2);
  const Eigen::MatrixXd batch = Random(128, spec.input_dim, 3);
  for (auto _ : state) benchmark::DoNotOptimize(trainer.step(batch));
}
BENCHMARK(BM_VaeStep)->Arg(10)->Arg(75)->Unit(benchmark::kMillisecond);

// One DDPG update (batch 64, 2x64 actor and critic) plus the explore() of the step:
// AMI's state {F_m(i), i / N}, action {alpha, w'}.
void BM_DdpgStep(benchmark::State& state) {
  DdpgSpec spec;
  spec.state_dim = 2;
  spec.action_low = {0.5, 0.03};
  spec.action_high = {1.5, 0.4};
  DdpgAgent agent(spec, DdpgOptions{}, 1);
  const Eigen::MatrixXd s = Random(1000, 2, 2);
  for (int i = 0; i + 1 < 1000; ++i)
    agent.observe(s.row(i).transpose(), agent.explore(s.row(i).transpose()), -0.1, s.row(i + 1).transpose(), false);
  const Eigen::VectorXd s0 = s.row(0).transpose();
  for (auto _ : state) {
    benchmark::DoNotOptimize(agent.explore(s0));
    benchmark::DoNotOptimize(agent.update());
  }
}
BENCHMARK(BM_DdpgStep)->Unit(benchmark::kMicrosecond);

// The Multi-Joint AMI paper's generator: 5 GRU layers (64) + 5 dense layers, 180 samples.
void BM_GruGenerate180(benchmark::State& state) {
  GruSpec spec;
  spec.input_dim = 6;
  spec.output_dim = 4;
  const GruRegressor gru(spec, 1);
  const Eigen::VectorXd input = Random(6, 1, 2);
  for (auto _ : state) benchmark::DoNotOptimize(gru.generate(input, 180));
}
BENCHMARK(BM_GruGenerate180)->Unit(benchmark::kMillisecond);

// One training step of that GRU on 4 sequences of 180 samples.
void BM_GruTrainStep(benchmark::State& state) {
  GruSpec spec;
  spec.input_dim = 6;
  spec.output_dim = 4;
  GruTrainer trainer(GruRegressor(spec, 1), GruTrainOptions{});
  const Eigen::MatrixXd inputs = Random(4, 6, 2);
  const std::vector<Eigen::MatrixXd> targets(4, Random(180, 4, 3));
  for (auto _ : state) benchmark::DoNotOptimize(trainer.step(inputs, targets));
}
BENCHMARK(BM_GruTrainStep)->Unit(benchmark::kMillisecond);

}  // namespace
