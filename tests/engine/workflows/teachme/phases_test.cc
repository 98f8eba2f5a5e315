// The three phases against independent references: VAEs reconstruct their
// training sets within a stated error; PPO on L_p2 moves a policy towards the
// known optimum (a clean frame's teacher pose has L_p2 = 1); PPO on L_p3
// towards a known target; the same seed and data give bit-identical weights;
// an asynchronous phase-3 update equals the synchronous one.
#include "engine/workflows/teachme/phases.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "engine/skeleton/calibration.h"
#include "tests/engine/workflows/teachme/teachme_test_util.h"

namespace tb {
namespace {

double Rms(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return std::sqrt((a - b).squaredNorm() / double(a.size())); }

double Spread(const Eigen::MatrixXd& x) {  // RMS distance of the data from its mean: what a model that learned nothing misses by
  return Rms(x, x.colwise().mean().replicate(x.rows(), 1));
}

// The VAEs of the small pretrain on their own training data: psi_r(rho_r(x))
// within 0.1 rad RMS per joint, where the data lie 0.52 rad (RMS) from their
// mean (what a model that learned nothing would miss by); the skeleton VAE
// within 3 cm against a spread of 14.5 cm (its beta of 1e-3 alone blurs by
// about sqrt(beta / 2) = 2.2 cm, see PretrainOptions).
TEST(TeachMePhase1, VaesReconstructTheirTrainingSets) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  const TeachMeModels& m = SmallModels();
  const PretrainOptions o = SmallPretrainOptions();
  const NaoReferenceSet ref = GenerateNaoReferenceMotions(NaoArmKinematics(TestNao()), o.nao_reference);
  const double nao_rms = Rms(m.nao_vae.reconstruct(ref.poses), ref.poses);
  EXPECT_GT(Spread(ref.poses), 0.4);
  EXPECT_LT(nao_rms, 0.1);
  GeneratedFrameSetOptions g;
  g.first_subject = TeachMeSubjects::kTrainFirst;
  g.subjects = TeachMeSubjects::kTrainCount;
  g.frames_per_class = 500;
  g.seed = o.seed * 1000 + 11;
  const SkeletonFrameSet train = GenerateFrameSet(TestNao(), g);
  const double sk_rms = Rms(m.skeleton_vae.reconstruct(train.features), train.features);
  EXPECT_GT(Spread(train.features), 0.05);
  EXPECT_LT(sk_rms, 0.03);
  std::printf("reconstruction RMS: NAO %.4f rad (spread %.4f), skeleton %.4f m (spread %.4f)\n", nao_rms,
              Spread(ref.poses), sk_rms, Spread(train.features));
  // the manifest says the same
  EXPECT_NE(m.manifest.phase1_json.find("reconstruction_rms"), std::string::npos);
}

// One clean frame (no jitter): its teacher pose has L_p2 = 1 exactly. From a
// fresh policy, PPO on L_p2 through the small model's psi_r raises the mean
// action's L_p2 from where it starts to near that optimum.
TEST(TeachMePhase2, PpoOnLp2ApproachesTheKnownOptimum) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  const TeachMeModels& m = SmallModels();
  SkeletonGeneratorOptions g;
  g.motion = SkeletonMotion::kSaluting;
  g.frames = 40;
  g.subject = 7;
  g.jitter_m = 0;
  g.glitch_rate = 0;
  g.passer_by_probability = 0;
  g.empty_start_probability = 0;
  const GeneratedClip clip = GenerateSkeletonClip(TestNao(), g);
  SkeletonJoints calibrated;
  ASSERT_EQ(CalibrateSkeleton(ExtractMainBody(clip.clip).frames[20].joints, calibrated), CalibrationStatus::kOk);
  Lp2Reward reward(TestNao());
  ASSERT_NEAR(reward.evaluate(calibrated, clip.teacher.row(20).transpose()).L_p2, 1.0, 1e-6);

  Eigen::MatrixXd x(1, kSkeletonFeatureCount);
  SkeletonFeatures(calibrated, x.row(0));
  const Eigen::MatrixXd z = m.skeleton_vae.encode(x);
  PpoOptions o = Phase2PpoOptions();
  o.lr = 1e-3;  // one state: a larger step than the paper's 1e-4 for a short test
  Phase2Trainer trainer(TestNao(), m.nao_vae, GaussianPolicy(MappingPolicySpec(), 5), z, {calibrated}, o, 256, 9);
  auto lp2_of_mean = [&] {
    return reward.evaluate(calibrated, m.nao_vae.decode(trainer.policy().actBatch(z)).row(0).transpose()).L_p2;
  };
  const double before = lp2_of_mean();
  for (int i = 0; i < 30; ++i) trainer.step();
  const double after = lp2_of_mean();
  EXPECT_GT(after, before + 0.1);
  EXPECT_GT(after, 0.85) << "the optimum is 1";
  EXPECT_EQ(trainer.frames(), 30 * 256);
}

// PPO on L_p3 from a fresh policy towards a pose psi_r can express exactly,
// x_gt = psi_r(z*): L_p3 of the mean action rises towards 1.
TEST(TeachMePhase3, PpoOnLp3ApproachesAReachablePose) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  const TeachMeModels& m = SmallModels();
  Eigen::MatrixXd z_star(1, 5);
  z_star << 0.8, -0.5, 0.3, 1.0, -0.7;
  const Eigen::MatrixXd x_gt = m.nao_vae.decode(z_star);
  const Eigen::MatrixXd z_s = Eigen::MatrixXd::Constant(1, 5, 0.2);
  Phase3Trainer trainer(m.nao_vae, GaussianPolicy(MappingPolicySpec(), 3), Phase3Options{}, 4);
  const Eigen::MatrixXd batch_z = z_s.replicate(64, 1), batch_x = x_gt.replicate(64, 1);
  const Phase3UpdateStats first = trainer.update(batch_z, batch_x);
  Phase3UpdateStats last = first;
  for (int i = 0; i < 40; ++i) last = trainer.update(batch_z, batch_x);
  EXPECT_EQ(first.samples, 64 * kPhase3ActionsPerFrame);
  EXPECT_GT(last.mean_L_p3_after, first.mean_L_p3_before + 0.2);
  EXPECT_GT(last.mean_L_p3_after, 0.8) << "the optimum is 1 at z*";
  std::printf("L_p3 of the mean action: %.3f -> %.3f\n", first.mean_L_p3_before, last.mean_L_p3_after);
}

TEST(TeachMePhase3, AsyncUpdateEqualsSyncBitForBit) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  const TeachMeModels& m = SmallModels();
  const Eigen::MatrixXd z = Eigen::MatrixXd::Random(64, 5), x = Eigen::MatrixXd::Random(64, 10);
  Phase3Trainer sync(m.nao_vae, m.policy, Phase3Options{}, 11);
  const Phase3Trainer start = sync;
  sync.update(z, x);
  sync.update(z * 0.5, x);
  AsyncUpdate<Phase3UpdateResult> job = start.updateAsync(z, x);
  Phase3UpdateResult r = job.take();
  AsyncUpdate<Phase3UpdateResult> job2 = r.trainer.updateAsync(z * 0.5, x);
  const Phase3UpdateResult r2 = job2.take();
  const auto a = sync.policy().parameters(), b = r2.trainer.policy().parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values, b[i].values) << a[i].name;
  // the trainer it was started from is untouched
  EXPECT_EQ(start.policy().actBatch(z), m.policy.actBatch(z));
}

// Two pretrains with the same seed and options: every weight bit-identical; another seed differs.
TEST(TeachMePretrain, SameSeedSameWeights) {
  TB_SKIP_WITHOUT_TORCH_TEACHME();
  PretrainOptions o = PretrainOptionsForFrames(4096, 5);
  o.skeleton_waving_frames = o.skeleton_saluting_frames = 300;
  o.nao_reference.waving_frames = 400;
  o.nao_reference.saluting_frames = 200;
  o.skeleton_vae.epochs = 2;
  o.nao_vae.epochs = 2;
  const TeachMeModels a = Pretrain(TestNao(), o), b = Pretrain(TestNao(), o);
  auto all = [](const TeachMeModels& m) {
    std::vector<NamedTensor> t = m.skeleton_vae.parameters();
    for (auto& p : m.nao_vae.parameters()) t.push_back(p);
    for (auto& p : m.policy.parameters()) t.push_back(p);
    return t;
  };
  const auto ta = all(a), tb = all(b);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) EXPECT_EQ(ta[i].values, tb[i].values) << ta[i].name;
  o.seed = 6;
  const auto tc = all(Pretrain(TestNao(), o));
  EXPECT_NE(ta.back().values, tc.back().values);
}

TEST(TeachMePretrain, FramesScaleTheBudget) {
  const PretrainOptions full = PretrainOptionsForFrames(500000);
  EXPECT_EQ(full.phase2_frames, 500000);
  EXPECT_EQ(full.skeleton_waving_frames, 40000);
  EXPECT_EQ(full.skeleton_saluting_frames, 32000);
  EXPECT_EQ(full.nao_reference.waving_frames, 20000);
  EXPECT_EQ(full.nao_reference.saluting_frames, 10000);
  EXPECT_EQ(full.phase2_batch, 2048);
  EXPECT_EQ(full.phase2.epochs, 10);
  EXPECT_DOUBLE_EQ(full.phase2.lr, 1e-4);
  EXPECT_DOUBLE_EQ(full.phase2.weight_decay, 1e-5);
  EXPECT_DOUBLE_EQ(full.phase2.entropy_coef, 0.005);
  EXPECT_DOUBLE_EQ(full.phase2.clip, 0.2);
  EXPECT_EQ(full.skeleton_vae.train.batch_size, 128);
  const PretrainOptions small = PretrainOptionsForFrames(20000);
  EXPECT_LT(small.skeleton_waving_frames, full.skeleton_waving_frames);
  EXPECT_EQ(small.phase2_frames, 20000);
  const PpoOptions p3 = Phase3PpoOptions();
  EXPECT_DOUBLE_EQ(p3.lr, 1e-3);
  EXPECT_EQ(p3.epochs, 2);
  EXPECT_DOUBLE_EQ(p3.clip, 0.2);
}

}  // namespace
}  // namespace tb
