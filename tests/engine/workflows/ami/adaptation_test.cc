#include "engine/workflows/ami/adaptation.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/workflows/ami/people.h"

namespace tb {
namespace {

DefaultMotion Default() {
  DefaultMotion d;
  d.fourier = DefaultHammering();
  d.samples.source = "default.json";
  d.samples.joints = kZenoArmJoints;
  d.samples.angles = d.fourier->sample();
  return d;
}

JointRecording PersonOf(double alpha, double w, int n = 171) {
  const FourierMotion def = DefaultHammering();
  JointRecording r;
  r.source = "person.csv";
  r.joints = kZenoArmJoints;
  r.angles.resize(n, 4);
  for (int j = 0; j < 4; ++j) r.angles.col(j) = SampleAdapted(def.joints[j].series, alpha, w, n);
  return r;
}

TEST(Adaptation, QualityIsDtwOverOneDefaultCycle) {
  const DefaultMotion d = Default();
  const FourierSeries& s = d.fourier->joints[3].series;
  const Eigen::VectorXd person = PersonOf(0.9, 0.06).angles.col(3);
  const AdaptationQuality q = MeasureAdaptation(person, d.samples.angles.col(3), s, {0.9, 0.06}, DtwCost::kAbs, "p");
  EXPECT_EQ(q.cycle_samples, 57);  // round(2 pi / 0.11)
  // The person is exactly the adapted motion: its DTW is 0, the decrease 100 %.
  EXPECT_NEAR(q.dtw_adapted, 0.0, 1e-12);
  EXPECT_NEAR(q.decrease_percent, 100.0, 1e-9);
  // Against the default: DTW of the first 57 samples of each, by hand.
  DtwWorkspace ws;
  const Eigen::VectorXd def57 = SampleFourier(s, 57);
  EXPECT_NEAR(q.dtw_default, Dtw(person.data(), 57, def57.data(), 57, DtwOptions{}, ws), 1e-12);
  // Half way: 100 (D - A) / D.
  const AdaptationQuality h = MeasureAdaptation(person, d.samples.angles.col(3), s, {0.95, 0.085}, DtwCost::kAbs, "p");
  EXPECT_NEAR(h.decrease_percent, 100.0 * (h.dtw_default - h.dtw_adapted) / h.dtw_default, 1e-12);
  EXPECT_GT(h.dtw_adapted, 0.0);
  // Too short a person.
  try {
    MeasureAdaptation(person.head(40), d.samples.angles.col(3), s, {1, 0.11}, DtwCost::kAbs, "p.csv");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), "p.csv: 40 samples are shorter than one default cycle (57 samples); record at least one cycle");
  }
}

TEST(Adaptation, FastEstimatorEndToEnd) {
  const AdaptationInput in = PrepareAdaptation(Default(), PersonOf(1.1, 0.31), "");
  EXPECT_EQ(in.joint, "elbow_gamma");  // the widest column
  FastEstimator est;
  const AdaptationResult r = Adapt(in, est, SafeRange{}, DtwCost::kAbs);
  EXPECT_NEAR(r.estimate.alpha, 1.1, 1e-6);
  EXPECT_NEAR(r.estimate.w, 0.31, 1e-8);
  EXPECT_NEAR(r.quality.decrease_percent, 100.0, 1e-4);
  EXPECT_DOUBLE_EQ(r.default_factors.w, 0.11);
  EXPECT_FALSE(r.instructor.has_value());
}

TEST(Adaptation, DefaultAsCsvIsFitted) {
  DefaultMotion d = Default();
  d.fourier.reset();
  d.samples.source = "default.csv";
  const AdaptationInput in = PrepareAdaptation(d, PersonOf(0.8, 0.07), "elbow_gamma");
  EXPECT_NEAR(in.default_series.w, 0.11, 1e-9);
  EXPECT_LT(in.default_fit_rms, 1e-9);
}

TEST(Adaptation, JointErrorsNameTheFile) {
  JointRecording p = PersonOf(1, 0.1);
  p.joints = {"a", "b", "c", "d"};
  try {
    PrepareAdaptation(Default(), p, "");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("default.json: --joint: no column 'd'"), std::string::npos) << e.what();
  }
  try {
    PrepareAdaptation(Default(), PersonOf(1, 0.1), "wrist");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find("person.csv: --joint: no column 'wrist'"), std::string::npos) << e.what();
  }
}

TEST(Adaptation, InstructorModeWalksTheRecordingCycleByCycle) {
  const AdaptationInput in = PrepareAdaptation(Default(), PersonOf(0.8, 0.08), "");
  FastEstimator est;
  InstructorRule rule;
  rule.patience = 1;
  const AdaptationResult r = Adapt(in, est, SafeRange{}, DtwCost::kAbs, &rule);
  ASSERT_TRUE(r.instructor.has_value());
  const InstructorOutcome& o = *r.instructor;
  ASSERT_EQ(o.assessments.size(), 3u);  // 171 samples = 3 cycles of 57
  // Cycle 1 at the person's own factors: a perfect match, so the rule raises.
  EXPECT_NEAR(o.start.alpha, 0.8, 1e-6);
  EXPECT_NEAR(o.assessments[0].normalised_cost, 0.0, 1e-9);
  EXPECT_EQ(o.assessments[0].decision, InstructorDecision::kRaise);
  EXPECT_DOUBLE_EQ(o.assessments[0].level_after, 0.25);
  // Cycle 2 plays level 0.25: alpha 0.8 + 0.25 (1 - 0.8).
  EXPECT_NEAR(o.assessments[1].played.alpha, 0.85, 1e-6);
  EXPECT_NEAR(o.assessments[1].played.w, 0.08 + 0.25 * 0.03, 1e-8);
  EXPECT_GT(o.assessments[1].normalised_cost, 0.0);
  EXPECT_EQ(o.levels.size(), 6u);  // 0, 0.25, .. 1.25
}

TEST(Adaptation, AdaptedSeriesIsEquationTwo) {
  const FourierSeries s = DefaultHammering().joints[3].series;
  const FourierSeries m = AdaptedSeries(s, {1.2, 0.2});
  for (int i : {0, 5, 50}) EXPECT_NEAR(m.value(i), s.adaptedValue(i, 1.2, 0.2), 1e-14);
}

}  // namespace
}  // namespace tb
