#include "engine/workflows/ami/ddpg_estimator.h"

#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "engine/workflows/ami/people.h"
#include "tests/engine/learning/torch_skip.h"

namespace tb {
namespace {

FourierSeries Elbow() {
  for (const FourierJoint& j : DefaultHammering().joints)
    if (j.name == kHammerJoint) return j.series;
  return {};
}

Eigen::VectorXd Subject(const std::string& id) {
  for (const SubjectSpec& s : GeneratedSubjectSpecs())
    if (s.id == id) return GenerateSubject(DefaultHammering(), s).angles.col(3);
  ADD_FAILURE() << "no subject " << id;
  return {};
}

double Mean(const std::vector<double>& v, size_t from, size_t to) {
  return std::accumulate(v.begin() + long(from), v.begin() + long(to), 0.0) / double(to - from);
}

TEST(FactorRollout, ConstantFactorsAreEquationTwo) {
  // Phase accumulation with constant factors is eq. (2): F_m(i) = a0 +
  // alpha g(w' i), the independent sampler SampleAdapted.
  const FourierSeries s = Elbow();
  FactorRollout r(s, SafeRange{});
  const Eigen::VectorXd ref = SampleAdapted(s, 1.3, 0.17, 50);
  for (int i = 1; i < 50; ++i) EXPECT_NEAR(r.step(1.3, 0.17), ref[i], 1e-12) << i;
  EXPECT_NEAR(r.theta(), 0.17 * 49, 1e-12);
  // A change of speed keeps the phase: theta adds the new w' per step.
  r.reset();
  r.step(1.0, 0.1);
  r.step(1.0, 0.3);
  EXPECT_NEAR(r.theta(), 0.4, 1e-15);
}

TEST(FactorRollout, AlphaStaysWithinTheJointLimits) {
  // Elbow 1.05 +- ~0.45 rad: with an upper limit of 1.3 rad, alpha may be at
  // most (1.3 - a0) / g_max whatever is asked.
  const FourierSeries s = Elbow();
  SafeRange range;
  range.position_upper = 1.3;
  FactorRollout r(s, range);
  const ShapeExtremes e = FindShapeExtremes(s);
  double used = 0.0;
  for (int i = 0; i < 200; ++i) EXPECT_LE(r.step(2.0, 0.11, &used), 1.3 + 1e-12);
  EXPECT_NEAR(used, (1.3 - s.a0) / e.g_max, 1e-12);
}

// DDPG (Taghavi et al., n.d., Tables 1-2) on the paper's fast subject S1 (alpha 1.1, w
// 0.31, Fig. 3) and slow subject S2 (w 0.06, Fig. 5), generated. The
// reference is the fast estimator, exact for constant factors. DDPG answers
// the person's average speed and shape along a tracking episode instead,
// which differ from the best constant fit by the person's lag and drift:
// over the generated groups (80 episodes, seed 1) |dw| <= 0.007 rad/sample
// and |d alpha| <= 0.19, so the tolerance is 0.01 rad/sample (3 % of S1's
// speed, 17 % of S2's) and 0.2 in alpha; the speed alone tells a fast
// subject from a slow one by 0.2 rad/sample.
void ExpectConvergence(const std::string& id) {
  const FourierSeries s = Elbow();
  const Eigen::VectorXd person = Subject(id);
  const SafeRange range;
  FastEstimator fast;
  const FactorEstimate f = fast.estimate(s, person, range);
  EstimatorSettings settings;
  settings.episodes = 80;
  settings.seed = 1;
  DdpgEstimator ddpg(settings);
  int calls = 0;
  ddpg.on_episode = [&](const AmiEpisode& e) { EXPECT_EQ(e.episode, ++calls); };
  const FactorEstimate d = ddpg.estimate(s, person, range);
  EXPECT_EQ(d.method, "ddpg");
  EXPECT_EQ(calls, 80);
  EXPECT_NEAR(d.w, f.w, 0.01) << id << ": fast alpha " << f.alpha << " w " << f.w;
  EXPECT_NEAR(d.alpha, f.alpha, 0.2) << id << ": fast alpha " << f.alpha << " w " << f.w;
  // The curves (Fig. 3): the episodic reward rises, the factors settle.
  ASSERT_EQ(d.curve_reward.size(), 80u);
  ASSERT_EQ(d.curve_alpha.size(), 80u);
  ASSERT_EQ(d.curve_w.size(), 80u);
  const double first = Mean(d.curve_reward, 0, 10), last = Mean(d.curve_reward, 70, 80);
  EXPECT_GT(last, 0.5 * first) << "the loss should at least halve: first 10 episodes " << first << ", last " << last;
  double spread = 0.0;
  const double w_last = Mean(d.curve_w, 70, 80);
  for (size_t k = 70; k < 80; ++k) spread = std::max(spread, std::abs(d.curve_w[k] - w_last));
  EXPECT_LT(spread, 0.01) << "w_ave should have settled";
  EXPECT_NEAR(w_last, d.w, 0.01);
}

TEST(DdpgEstimator, ConvergesToTheFastEstimatorOnAFastSubject) {
  TB_SKIP_WITHOUT_TORCH();
  ExpectConvergence("fast_01");
}

TEST(DdpgEstimator, ConvergesToTheFastEstimatorOnASlowSubject) {
  TB_SKIP_WITHOUT_TORCH();
  ExpectConvergence("slow_02");
}

TEST(DdpgFactorLearner, SameSeedSameCurvesBitForBit) {
  TB_SKIP_WITHOUT_TORCH();
  const FourierSeries s = Elbow();
  const Eigen::VectorXd person = Subject("fast_03");
  auto run = [&](unsigned seed) {
    DdpgFactorLearner l(s, person, SafeRange{}, DdpgLearnerOptions{}, seed);
    std::vector<double> out;
    for (int k = 0; k < 3; ++k) {
      const AmiEpisode e = l.trainEpisode();
      out.insert(out.end(), {e.reward, e.alpha_ave, e.w_ave});
    }
    const AmiEpisode g = l.greedyEpisode();
    out.insert(out.end(), {g.reward, g.alpha_ave, g.w_ave});
    return out;
  };
  const std::vector<double> a = run(7), b = run(7), c = run(8);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, c);
}

TEST(DdpgFactorLearner, EpisodesAreAsLongAsTheRecording) {
  TB_SKIP_WITHOUT_TORCH();
  // The greedy episode's reward is the sum of n - 1 step rewards of the
  // rollout its averaged factors come from: with n = 2 it is one step, the
  // person's second sample against F_m(1).
  const FourierSeries s = Elbow();
  Eigen::VectorXd person(2);
  person << 1.0, 1.2;
  DdpgFactorLearner l(s, person, SafeRange{}, DdpgLearnerOptions{}, 3);
  const AmiEpisode g = l.greedyEpisode();
  FactorRollout r(s, SafeRange{});
  EXPECT_NEAR(g.reward, -std::abs(1.2 - r.step(g.alpha_ave, g.w_ave)), 1e-12);
}

TEST(DdpgEstimator, RegistersAsDdpg) {
  TB_SKIP_WITHOUT_TORCH();
  RegisterDdpgEstimator();
  EstimatorSettings settings;
  settings.episodes = 1;
  std::unique_ptr<FactorEstimator> e = MakeFactorEstimator("ddpg", settings);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->name(), "ddpg");
  const FactorEstimate out = e->estimate(Elbow(), Subject("slow_01"), SafeRange{});
  EXPECT_EQ(out.curve_reward.size(), 1u);
  const SafeRange range;
  EXPECT_GE(out.w, range.w_min);
  EXPECT_LE(out.w, range.w_max);
  EXPECT_GE(out.alpha, range.alpha_min);
  EXPECT_LE(out.alpha, range.alpha_max);
}

}  // namespace
}  // namespace tb
