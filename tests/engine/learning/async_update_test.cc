#include "engine/learning/async_update.h"

#include <random>
#include <thread>

#include <gtest/gtest.h>

#include "engine/learning/ppo.h"
#include "engine/learning/vae.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

bool SameValues(const std::vector<NamedTensor>& a, const std::vector<NamedTensor>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].values != b[i].values) return false;
  return true;
}

struct Batch {
  Eigen::MatrixXd states, actions;
  Eigen::VectorXd rewards;
};

Batch MakeBatch(PpoTrainer& trainer, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Batch b;
  b.states.resize(64, 5);
  for (int i = 0; i < b.states.size(); ++i) b.states.data()[i] = u(rng);
  b.actions = trainer.sample(b.states);
  b.rewards = (-2.0 * (b.actions - b.states).rowwise().norm().array()).exp().matrix();
  return b;
}

PpoTrainer Phase3Trainer() {
  GaussianPolicySpec spec;
  spec.state_dim = 5;
  spec.action_dim = 5;
  PpoOptions o;
  o.lr = 1e-3;
  o.epochs = 2;
  return PpoTrainer(GaussianPolicy(spec, 1), o, 2);
}

// The background update gives exactly the foreground one, however the caller polls
// it and whatever it does meanwhile with its own trainer.
TEST(AsyncUpdate, PpoUpdateInTheBackgroundEqualsTheForegroundOne) {
  TB_SKIP_WITHOUT_TORCH();
  PpoTrainer trainer = Phase3Trainer();
  const Batch batch = MakeBatch(trainer, 3);
  PpoTrainer foreground = trainer;
  const PpoStats fg_stats = foreground.update(batch.states, batch.actions, batch.rewards);
  const auto before = trainer.policy().parameters();

  for (int mode = 0; mode < 3; ++mode) {
    AsyncUpdate<PpoUpdateResult> job = trainer.updateAsync(batch.states, batch.actions, batch.rewards);
    EXPECT_TRUE(job.valid());
    if (mode == 0) job.wait();  // take at once
    if (mode == 1)
      while (!job.ready()) {  // keep using the trainer meanwhile
        trainer.policy().actBatch(batch.states);
      }
    if (mode == 2) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    PpoUpdateResult result = job.take();
    EXPECT_FALSE(job.valid());
    EXPECT_TRUE(SameValues(result.trainer.policy().parameters(), foreground.policy().parameters())) << "mode " << mode;
    EXPECT_EQ(result.stats.policy_loss, fg_stats.policy_loss);
    EXPECT_TRUE(SameValues(trainer.policy().parameters(), before)) << "the caller's trainer is untouched";
  }
  // Swapped in, the next update continues from the new Adam state and stream too.
  PpoTrainer swapped = trainer.updateAsync(batch.states, batch.actions, batch.rewards).take().trainer;
  const Batch next = MakeBatch(swapped, 4);
  const Batch next_fg = MakeBatch(foreground, 4);
  EXPECT_EQ(next.actions, next_fg.actions);
  swapped.update(next.states, next.actions, next.rewards);
  foreground.update(next_fg.states, next_fg.actions, next_fg.rewards);
  EXPECT_TRUE(SameValues(swapped.policy().parameters(), foreground.policy().parameters()));
}

TEST(AsyncUpdate, WorkerExceptionsReachTheCaller) {
  TB_SKIP_WITHOUT_TORCH();
  PpoTrainer trainer = Phase3Trainer();
  Batch batch = MakeBatch(trainer, 5);
  batch.rewards[7] = std::nan("");
  auto job = trainer.updateAsync(batch.states, batch.actions, batch.rewards);
  EXPECT_THROW(job.take(), std::invalid_argument);
  EXPECT_THROW(job.take(), std::logic_error);
}

TEST(AsyncUpdate, AnyCopyableWork) {
  TB_SKIP_WITHOUT_TORCH();
  VaeSpec spec;
  spec.input_dim = 10;
  spec.latent_dim = 5;
  VaeTrainer trainer(Vae(spec, 1), VaeTrainOptions{}, 2);
  const Eigen::MatrixXd data = Eigen::MatrixXd::Random(200, 10);
  auto job = StartAsync([copy = trainer, data]() mutable {
    copy.trainEpoch(data);
    return copy;
  });
  trainer.trainEpoch(data);
  EXPECT_TRUE(SameValues(job.take().vae().parameters(), trainer.vae().parameters()));
}

}  // namespace
}  // namespace tb
