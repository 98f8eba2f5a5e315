#include "engine/workflows/ami/estimator.h"

#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/workflows/ami/people.h"

namespace tb {
namespace {

FourierSeries Elbow() {
  for (const FourierJoint& j : DefaultHammering().joints)
    if (j.name == kHammerJoint) return j.series;
  return {};
}

// The person of eq. (2) with known factors, plus optional noise.
Eigen::VectorXd Person(double alpha, double w, double noise, int n = 171) {
  const FourierSeries s = Elbow();
  std::mt19937 rng(42);
  std::normal_distribution<double> e(0.0, noise > 0 ? noise : 1.0);
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) {
    double bracket = 0.0;
    for (int k = 1; k <= s.harmonics(); ++k) bracket += s.a[k - 1] * std::cos(k * w * i) + s.b[k - 1] * std::sin(k * w * i);
    x[i] = s.a0 + alpha * bracket + (noise > 0 ? e(rng) : 0.0);
  }
  return x;
}

TEST(WeightedMedianAlpha, IsTheMinimiserOfTheAbsoluteLoss) {
  // Independent: the loss is convex piecewise linear with kinks at r_i / g_i,
  // so its minimum over an interval is at a kink or an end; try them all.
  std::mt19937 rng(1);
  std::normal_distribution<double> v(0.0, 1.0);
  std::vector<std::pair<double, double>> scratch;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 1 + trial % 23;
    std::vector<double> r(n), g(n);
    for (int i = 0; i < n; ++i) {
      r[i] = v(rng);
      g[i] = trial % 5 == 0 && i % 3 == 0 ? 0.0 : v(rng);
    }
    const double lo = trial % 2 ? -0.5 : -100.0, hi = trial % 3 ? 0.7 : 100.0;
    auto loss = [&](double a) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += std::abs(r[i] - a * g[i]);
      return s;
    };
    double best = std::min(loss(lo), loss(hi));
    for (int i = 0; i < n; ++i)
      if (g[i] != 0.0 && r[i] / g[i] >= lo && r[i] / g[i] <= hi) best = std::min(best, loss(r[i] / g[i]));
    const double a = WeightedMedianAlpha(r.data(), g.data(), n, lo, hi, scratch);
    EXPECT_GE(a, lo);
    EXPECT_LE(a, hi);
    EXPECT_NEAR(loss(a), best, 1e-12 * (1 + best)) << "trial " << trial;
  }
}

TEST(FastEstimator, RecoversKnownFactorsExactlyWithoutNoise) {
  FastEstimator est;
  for (auto [alpha, w] : {std::pair{0.8, 0.07}, std::pair{1.1, 0.31}, std::pair{1.0, 0.11}, std::pair{1.3, 0.055}}) {
    const FactorEstimate e = est.estimate(Elbow(), Person(alpha, w, 0.0), SafeRange{});
    EXPECT_NEAR(e.alpha, alpha, 1e-6) << w;
    EXPECT_NEAR(e.w, w, 1e-8) << w;
    EXPECT_NEAR(e.episodic_reward, 0.0, 1e-5);
    EXPECT_EQ(e.method, "fast");
    EXPECT_TRUE(e.curve_reward.empty());
  }
}

TEST(FastEstimator, RecoversKnownFactorsWithNoise) {
  FastEstimator est;
  for (auto [alpha, w] : {std::pair{0.9, 0.06}, std::pair{1.1, 0.31}}) {
    const Eigen::VectorXd p = Person(alpha, w, 0.03);
    const FactorEstimate e = est.estimate(Elbow(), p, SafeRange{});
    EXPECT_NEAR(e.alpha, alpha, 0.03 * alpha) << w;
    EXPECT_NEAR(e.w, w, 0.01 * w) << w;
    // The reward is -sum |phi - F_m| at the answer, written out here.
    double loss = 0.0;
    for (int i = 0; i < p.size(); ++i) loss += std::abs(p[i] - Elbow().adaptedValue(i, e.alpha, e.w));
    EXPECT_NEAR(e.episodic_reward, -loss, 1e-9);
    // No neighbour does better.
    for (double da : {-0.01, 0.01})
      for (double dw : {-1e-4, 0.0, 1e-4}) EXPECT_GE(AbsImitationLoss(Elbow(), p, e.alpha + da, e.w + dw), loss - 1e-9);
  }
}

TEST(FastEstimator, FactorsStayInTheSafeRangeAndTheJointLimits) {
  FastEstimator est;
  const FourierSeries s = Elbow();
  const ShapeExtremes ex = FindShapeExtremes(s);
  // A person reaching 1.5 x the default's amplitude, an upper joint limit that
  // allows only 1.2 x: alpha stops at the limit.
  SafeRange r;
  r.position_upper = s.a0 + 1.2 * ex.g_max;
  FactorEstimate e = est.estimate(s, Person(1.5, 0.1, 0.0), r);
  EXPECT_NEAR(e.alpha, 1.2, 1e-9);
  EXPECT_LE(s.a0 + e.alpha * ex.g_max, r.position_upper + 1e-12);
  // Peak speed alpha w slope / dt under 2 rad/s.
  SafeRange v;
  v.velocity_limit_rad_s = 2.0;
  e = est.estimate(s, Person(1.0, 0.3, 0.0), v);
  EXPECT_LE(e.alpha * e.w * ex.slope_max / 0.022, 2.0 + 1e-9);
  // Plain box: w' outside [w_min, w_max] is never chosen.
  SafeRange box;
  box.w_max = 0.2;
  box.alpha_max = 1.05;
  e = est.estimate(s, Person(1.1, 0.31, 0.0), box);
  EXPECT_LE(e.w, 0.2);
  EXPECT_LE(e.alpha, 1.05);
}

TEST(FastEstimator, ShapeExtremesOfASingleHarmonic) {
  FourierSeries s;
  s.w = 0.1;
  s.a = Eigen::VectorXd::Constant(1, 0.3);
  s.b = Eigen::VectorXd::Constant(1, 0.4);  // amplitude 0.5, slope 0.5
  const ShapeExtremes e = FindShapeExtremes(s);
  EXPECT_NEAR(e.g_max, 0.5, 1e-6);
  EXPECT_NEAR(e.g_min, -0.5, 1e-6);
  EXPECT_NEAR(e.slope_max, 0.5, 1e-6);
}

TEST(FactorEstimators, DdpgNeedsTheLearningModuleUntilItRegisters) {
  try {
    MakeFactorEstimator("ddpg");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("--method: ddpg needs the learning module"), std::string::npos);
  }
  try {
    MakeFactorEstimator("sgd");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown method 'sgd'"), std::string::npos);
  }
  // A plug-in estimator, as engine/learning will register DDPG.
  struct Fixed : FactorEstimator {
    std::string name() const override { return "ddpg"; }
    FactorEstimate estimate(const FourierSeries&, const Eigen::Ref<const Eigen::VectorXd>&, const SafeRange&) override {
      FactorEstimate e;
      e.alpha = 0.5;
      e.method = "ddpg";
      return e;
    }
  };
  int episodes_seen = 0;
  RegisterFactorEstimator("ddpg", [&](const EstimatorSettings& s) {
    episodes_seen = s.episodes;
    return std::make_unique<Fixed>();
  });
  EstimatorSettings settings;
  settings.episodes = 77;
  EXPECT_EQ(MakeFactorEstimator("ddpg", settings)->name(), "ddpg");
  EXPECT_EQ(episodes_seen, 77);
  EXPECT_EQ(MakeFactorEstimator("fast")->name(), "fast");
}

TEST(SafeRange, ValidateNamesTheField) {
  SafeRange r;
  r.w_min = 0.6;
  try {
    r.validate("opts");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "opts: w: need 0 < w_min <= w_max < pi rad/sample");
  }
}

// g = cos(theta) has max |dg/dtheta| = 1, so at w' the joint's speed is at
// most alpha w' / dt: with 3 rad/s, 22 ms and w' 0.3 rad/sample, alpha <= 0.22
// (0.066 / 0.3); the position limits 0 +- 1.5 rad allow 1.5.
TEST(ExplainAlphaBound, NamesTheVelocityLimitWithTheHandWorkedBound) {
  FourierSeries s;
  s.w = 0.11;
  s.a0 = 0.0;
  s.a = Eigen::VectorXd::Constant(1, 1.0);
  s.b = Eigen::VectorXd::Zero(1);
  SafeRange r;
  r.position_lower = -1.5;
  r.position_upper = 1.5;
  r.velocity_limit_rad_s = 3.0;
  r.sample_period_s = 0.022;
  const std::string why = ExplainAlphaBound(s, r, 0.3, 0.95, "elbow");
  EXPECT_NE(why.find("elbow's 3.00 rad/s velocity limit allows alpha <= 0.220"), std::string::npos) << why;
  EXPECT_EQ(ExplainAlphaBound(s, r, 0.3, 0.2, "elbow"), "");  // 0.2 can be played
  // slow: the position limits hold it (1.5 / 1), the safe range's alpha_max 2 does not
  r.velocity_limit_rad_s = 100.0;
  const std::string pos = ExplainAlphaBound(s, r, 0.05, 1.8, "elbow");
  EXPECT_NE(pos.find("position limits [-1.500, 1.500] rad allow alpha <= 1.500"), std::string::npos) << pos;
}

}  // namespace
}  // namespace tb
