// TeachMe's three learning phases (TeachMe, n.d., §III-C..E, §IV-A), on the learning
// layer (engine/learning) and the rewards (rewards.h).
//
// Phase 1 trains the skeleton VAE on calibrated skeleton frames and the NAO VAE
// on the synthetic reference motions (batch 128, l2 reconstruction + KL).
// Phase 2 trains the mapping policy pi_xi: z_s -> z_r with PPO on one-step
// episodes: state z_s = rho_s(x_s), action z_r, reward L_p2 of the FK of
// psi_r(z_r) (clamped to the NAO limits) against the calibrated skeleton.
// Phase 3 starts from pi_xi* and runs PPO with reward L_p3 on taught frames.
//
// Everything is seeded; on one thread the same seed and data give
// bit-identical weights.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/async_update.h"
#include "engine/learning/ppo.h"
#include "engine/learning/vae.h"
#include "engine/model/robot_model.h"
#include "engine/workflows/teachme/datasets.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/reference_motions.h"
#include "engine/workflows/teachme/rewards.h"

namespace tb {

// ---- phase 1 -------------------------------------------------------------------

struct VaePhaseOptions {
  int epochs = 10;
  VaeTrainOptions train;  // batch 128 (the paper), beta, lr
};

struct VaePhaseResult {
  int epochs = 0, steps = 0;
  VaeStats last_epoch;        // means over the last epoch's batches
  double reconstruction_rms = 0.0;  // RMS of decode(encode(x)) - x over the data, per value (m or rad)
};

// Trains `vae` in place, one progress call per epoch.
VaePhaseResult TrainVaePhase(Vae& vae, const Eigen::MatrixXd& data, const VaePhaseOptions& options,
                             std::uint64_t seed, const std::function<void(int epoch, const VaeStats&)>& on_epoch = {});

// ---- phase 2 -------------------------------------------------------------------

// The paper's phase-2 PPO: batch 2048, 10 epochs, clip 0.2, entropy 0.005,
// lr 1e-4, weight decay 1e-5.
PpoOptions Phase2PpoOptions();
inline constexpr int kPhase2Batch = 2048;

struct Phase2BatchStats {
  long frames = 0;            // frames used so far (states drawn)
  double mean_L_p2 = 0.0;     // of the batch's sampled actions
  double mean_L_p2_of_mean = 0.0;  // of the policy means on the same states (before the update)
  double clamped_fraction = 0.0;   // share of sampled poses with a joint clamped to the limits
  PpoStats ppo;
};

// One-step episodes on the frames of a training set: each batch draws
// `batch` states (a shuffled pass over the set, reshuffled when it runs out),
// samples z_r, decodes psi_r(z_r), clamps to the NAO limits, scores L_p2 and
// runs one PPO update. Buffers are sized once.
class Phase2Trainer {
 public:
  // `z_s`: rho_s of `calibrated` (rows match). The decoder is copied.
  Phase2Trainer(const RobotModel& nao, const Vae& nao_vae, GaussianPolicy policy, Eigen::MatrixXd z_s,
                std::vector<SkeletonJoints> calibrated, const PpoOptions& options, int batch, std::uint64_t seed);

  Phase2BatchStats step();
  long frames() const { return frames_; }
  const GaussianPolicy& policy() const { return trainer_.policy(); }
  // Clamped sampled poses so far, per joint (kNaoArmJointNames order).
  const std::vector<long>& clampCounts() const { return clamp_counts_; }

 private:
  Lp2Reward reward_;
  Vae nao_vae_;
  PpoTrainer trainer_;
  Eigen::MatrixXd z_s_;
  std::vector<SkeletonJoints> calibrated_;
  int batch_;
  std::uint64_t shuffle_state_;
  std::vector<int> order_;
  size_t next_ = 0;
  long frames_ = 0;
  std::vector<long> clamp_counts_;
  Eigen::MatrixXd states_;
  std::vector<int> rows_;
};

// ---- phase 3 -------------------------------------------------------------------

// The paper's phase 3: lr 1e-3, 2 epochs, the rest as phase 2 (clip 0.2,
// entropy 0.005, weight decay 1e-5); batches of 64 taught frames.
PpoOptions Phase3PpoOptions();
inline constexpr int kPhase3Batch = 64;
// Sampled actions per taught frame in one update. L_p3 scores any action once a
// frame is taught, so extra samples cost no teaching time; 16 give each frame
// a spread of rewards to rank its actions by (1024 samples per 64-frame batch,
// 32 gradient steps in 2 epochs of minibatches of 64) and keep an update
// within the benchmark's 50 ms. Measured after 1024 taught frames: teacher error
// 0.112 / 0.097 / 0.092 / 0.086 rad for 1 / 4 / 16 / 64 actions (docs/teachme.md).
inline constexpr int kPhase3ActionsPerFrame = 16;

struct Phase3Options {
  PpoOptions ppo = Phase3PpoOptions();
  int actions_per_frame = kPhase3ActionsPerFrame;
  // The exploration the updates start from: the policy's log-std is set to
  // ln(initial_std) (<= 0: keep pi_xi*'s). Phase 2 ends nearly deterministic
  // (std ~0.06 after 500k frames), and PPO's clip lets the mean move only a
  // fraction of the std per update, so phase 3 would barely move.
  double initial_std = 0.3;
};

struct Phase3UpdateStats {
  int frames = 0, samples = 0;
  double mean_L_p3_sampled = 0.0;  // of the sampled actions
  double mean_L_p3_before = 0.0;   // of the policy means on the batch, before the update
  double mean_L_p3_after = 0.0;    // and after
  PpoStats ppo;
};

class Phase3Trainer;
struct Phase3UpdateResult;

// PPO on L_p3 = exp(-2 ||psi_r(z_r) - x_gt||) over taught frames, from a policy
// (pi_phi = pi_xi*). The Adam moments and the random stream carry over from
// update to update. Copies are deep.
class Phase3Trainer {
 public:
  Phase3Trainer(const Vae& nao_vae, GaussianPolicy policy, const Phase3Options& options, std::uint64_t seed);

  // One update on a batch of taught frames: z_s rows x 5, x_gt rows x 10.
  Phase3UpdateStats update(const Eigen::MatrixXd& z_s, const Eigen::MatrixXd& x_gt);
  // The same update on a copy, on a worker thread; returns at once. This trainer
  // is untouched; take() gives the trainer after the update (bit for bit what
  // update() here would give) and its stats.
  AsyncUpdate<Phase3UpdateResult> updateAsync(const Eigen::MatrixXd& z_s, const Eigen::MatrixXd& x_gt) const;

  const GaussianPolicy& policy() const { return trainer_.policy(); }
  const Phase3Options& options() const { return options_; }
  const Vae& naoVae() const { return nao_vae_; }

 private:
  Vae nao_vae_;
  Phase3Options options_;
  PpoTrainer trainer_;
};

struct Phase3UpdateResult {
  Phase3Trainer trainer;
  Phase3UpdateStats stats;
};

// ---- pretraining: phases 1 and 2 on generated data ---------------------------------

struct PretrainOptions {
  std::uint64_t seed = 1;
  long phase2_frames = 500000;  // the paper's 500k
  // phase 1 data: the paper's 40k + 32k skeleton frames, 20k + 10k NAO frames
  int skeleton_waving_frames = 40000;
  int skeleton_saluting_frames = 32000;
  NaoReferenceOptions nao_reference;
  VaePhaseOptions skeleton_vae, nao_vae;
  PpoOptions phase2 = Phase2PpoOptions();
  int phase2_batch = kPhase2Batch;
  int train_clip_frames = 90;

  PretrainOptions();
};

// The defaults with phase-2 frames `frames`; below 500k the phase-1 data and
// epochs shrink with it (never below a floor that still trains a usable VAE),
// so small budgets run in seconds.
PretrainOptions PretrainOptionsForFrames(long frames, std::uint64_t seed = 1);

// What the pretraining reports as it goes (stage "skeleton_vae", "nao_vae",
// "phase2", "data"), `fraction` of the stage done, and a line to print.
struct PretrainEvent {
  std::string stage;
  double fraction = 0.0;
  std::string line;  // "" for pure progress
};

TeachMeModels Pretrain(const RobotModel& nao, const PretrainOptions& options,
                       const std::function<void(const PretrainEvent&)>& on_event = {});

}  // namespace tb
