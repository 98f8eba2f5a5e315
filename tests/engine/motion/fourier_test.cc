#include "engine/motion/fourier.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"

namespace tb {
namespace {

// A hammering-like elbow series: w = 0.11 rad/sample, three harmonics.
FourierSeries ThreeHarmonics() {
  FourierSeries s;
  s.w = 0.11;
  s.a0 = 1.0;
  s.a = Eigen::Vector3d(0.5, 0.1, -0.03);
  s.b = Eigen::Vector3d(0.2, -0.05, 0.02);
  return s;
}

// The series written out by hand (independent of FourierSeries::value).
Eigen::VectorXd HandSamples(int n) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) {
    const double t = 0.11 * i;
    x[i] = 1.0 + 0.5 * std::cos(t) + 0.2 * std::sin(t) + 0.1 * std::cos(2 * t) - 0.05 * std::sin(2 * t) -
           0.03 * std::cos(3 * t) + 0.02 * std::sin(3 * t);
  }
  return x;
}

std::string FitError(const Eigen::VectorXd& x, FourierFitOptions o = {}) {
  try {
    FitFourier(x, o, "rec.csv: column 'elbow'");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FourierFit, RecoversNoiseFreeCoefficientsAndChoosesThreeHarmonics) {
  const FourierFit fit = FitFourier(HandSamples(171), {}, "synthetic");
  ASSERT_EQ(fit.series.harmonics(), 3);
  EXPECT_NEAR(fit.series.w, 0.11, 1e-9);
  EXPECT_NEAR(fit.series.a0, 1.0, 1e-6);
  const double a[] = {0.5, 0.1, -0.03}, b[] = {0.2, -0.05, 0.02};
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(fit.series.a[k], a[k], 1e-6) << k;
    EXPECT_NEAR(fit.series.b[k], b[k], 1e-6) << k;
  }
  EXPECT_LT(fit.rms_residual, 1e-9);
  EXPECT_NEAR(fit.cycles, 171 * 0.11 / (2 * M_PI), 1e-6);
}

TEST(FourierFit, GivenHarmonicsWithNoiseFindsWWithinHalfAPercent) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  for (double w : {0.05, 0.11, 0.31}) {
    FourierSeries s = ThreeHarmonics();
    s.w = w;
    Eigen::VectorXd x = SampleFourier(s, 171);
    for (int i = 0; i < x.size(); ++i) x[i] += noise(rng);
    FourierFitOptions o;
    o.harmonics = 3;
    const FourierFit fit = FitFourier(x, o, "noisy");
    EXPECT_EQ(fit.series.harmonics(), 3);
    EXPECT_LT(std::abs(fit.series.w - w) / w, 0.005) << "w " << w << " fitted " << fit.series.w;
    EXPECT_NEAR(fit.rms_residual, 0.02, 0.005);  // the noise is what remains
  }
}

TEST(FourierFit, StrongSecondHarmonicStillGivesTheFundamental) {
  FourierSeries s;
  s.w = 0.09;
  s.a0 = 0.3;
  s.a = Eigen::Vector2d(0.2, 0.5);
  s.b = Eigen::Vector2d(0.0, 0.1);
  const FourierFit fit = FitFourier(SampleFourier(s, 300), {}, "two");
  EXPECT_NEAR(fit.series.w, 0.09, 1e-9);
}

// The spectrum the fit takes its first w from, against the DFT written out by
// hand (sums of cos and sin over the samples, the padding adds nothing): equal
// to round-off at every bin, at the fit's power-of-two sizes and another even one.
TEST(FourierSpectrum, PaddedDftMagnitudeIsTheDftByHand) {
  const Eigen::VectorXd x = HandSamples(171).array() - 1.0;
  const double scale = x.cwiseAbs().sum();  // no |X_k| exceeds it
  for (int P : {1024, 2048, 342}) {
    SCOPED_TRACE("P = " + std::to_string(P));
    const Eigen::VectorXd mag = PaddedDftMagnitude(x, P);
    ASSERT_EQ(mag.size(), P / 2 + 1);
    double worst = 0.0;
    for (int k = 0; k <= P / 2; ++k) {
      double re = 0.0, im = 0.0;
      for (int i = 0; i < x.size(); ++i) {
        const double ang = 2.0 * M_PI * double(k) * double(i) / double(P);
        re += x[i] * std::cos(ang);
        im -= x[i] * std::sin(ang);
      }
      worst = std::max(worst, std::abs(mag[k] - std::hypot(re, im)));
    }
    EXPECT_LT(worst, 1e-12 * scale);
  }
  // closed form: a cosine on bin 5 of 64 points has |X_5| = 64 / 2 and nothing elsewhere
  Eigen::VectorXd c(64);
  for (int i = 0; i < 64; ++i) c[i] = std::cos(2.0 * M_PI * 5.0 * i / 64.0);
  const Eigen::VectorXd mag = PaddedDftMagnitude(c, 64);
  for (int k = 0; k <= 32; ++k) EXPECT_NEAR(mag[k], k == 5 ? 32.0 : 0.0, 1e-12) << "bin " << k;
  EXPECT_THROW(PaddedDftMagnitude(c, 63), std::invalid_argument);
  EXPECT_THROW(PaddedDftMagnitude(c, 32), std::invalid_argument);
}

TEST(FourierFit, BadInputIsAUserErrorNamingTheSource) {
  EXPECT_NE(FitError(Eigen::VectorXd()).find("rec.csv: column 'elbow': no samples"), std::string::npos);
  EXPECT_NE(FitError(Eigen::VectorXd::Constant(100, 0.7)).find("constant"), std::string::npos);
  EXPECT_NE(FitError(HandSamples(5)).find("too few"), std::string::npos);
  Eigen::VectorXd nan = HandSamples(100);
  nan[41] = std::nan("");
  EXPECT_NE(FitError(nan).find("sample 42: not a finite number"), std::string::npos);
  // 30 samples at 0.11 rad/sample are half a cycle.
  EXPECT_NE(FitError(HandSamples(30)).find("cycles"), std::string::npos) << FitError(HandSamples(30));
  FourierFitOptions many;
  many.harmonics = 40;
  EXPECT_NE(FitError(HandSamples(171), many).find("harmonics"), std::string::npos);
}

TEST(FourierSeries, AdaptedMotionIsEquationTwo) {
  const FourierSeries s = ThreeHarmonics();
  const double alpha = 1.3, wp = 0.07;
  for (int i : {0, 1, 17, 170}) {
    double bracket = 0.0;
    for (int k = 1; k <= 3; ++k) bracket += s.a[k - 1] * std::cos(k * wp * i) + s.b[k - 1] * std::sin(k * wp * i);
    EXPECT_DOUBLE_EQ(s.adaptedValue(i, alpha, wp), 1.0 + alpha * bracket);
  }
  EXPECT_EQ(s.cycleSamples(), 57);  // round(2 pi / 0.11) = round(57.12)
}

TEST(FourierSeries, SampleHarmonicsMatchesDirectEvaluationOverLongRuns) {
  const FourierSeries s = ThreeHarmonics();
  Eigen::VectorXd out(3000);
  SampleHarmonics(s, 0.2345, out);
  for (int i = 0; i < 3000; ++i) EXPECT_NEAR(out[i], s.adaptedValue(i, 1.0, 0.2345) - s.a0, 1e-12) << i;
}

TEST(FourierSeries, FundamentalPhase) {
  FourierSeries s;
  s.w = 0.1;
  s.a = Eigen::VectorXd::Constant(1, 0.4 * std::cos(0.7));
  s.b = Eigen::VectorXd::Constant(1, -0.4 * std::sin(0.7));  // 0.4 cos(w i + 0.7)
  EXPECT_NEAR(s.fundamentalPhase(), 0.7, 1e-12);
}

TEST(FourierMotionFile, RoundTripAndSampling) {
  FourierMotion m;
  m.joints.push_back({"elbow", ThreeHarmonics()});
  const FourierMotion back = FourierMotionFromJson(FourierMotionToJson(m), "m.json");
  ASSERT_EQ(back.joints.size(), 1u);
  EXPECT_EQ(back.joints[0].name, "elbow");
  EXPECT_DOUBLE_EQ(back.joints[0].series.w, 0.11);
  EXPECT_DOUBLE_EQ(back.joints[0].series.b[2], 0.02);
  EXPECT_DOUBLE_EQ(back.sample_period_s, 0.022);
  EXPECT_EQ(back.sampleCount(), 171);  // 3 cycles: round(6 pi / 0.11)
  const Eigen::MatrixXd x = back.sample();
  EXPECT_NEAR((x.col(0) - HandSamples(171)).cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

std::string JsonError(const std::string& text) {
  try {
    FourierMotionFromJson(text, "m.json");
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FourierMotionFile, ErrorsNameTheKey) {
  const std::string head = R"({"format": "teachbench-fourier", "version": 1, "sample_period_s": 0.022, "samples": 0, )";
  EXPECT_EQ(JsonError(head + R"("joints": [{"name": "e", "w": 0.1, "a0": 0, "a": [1, 2], "b": [1]}]})"),
            "m.json: line 1: joints[0].b: expected 2 numbers, got 1");
  EXPECT_EQ(JsonError(head + R"("joints": [{"name": "e", "w": -0.1, "a0": 0, "a": [1], "b": [1]}]})"),
            "m.json: line 1: joints[0].w: must be > 0, got -0.1");
  EXPECT_EQ(JsonError(head + R"("joints": [{"name": "e", "a0": 0, "a": [1], "b": [1]}]})"), "m.json: line 1: joints[0].w: missing; add \"w\": <number>");
  EXPECT_EQ(JsonError(head + R"("joints": [{"name": "e", "w": 1e-7, "a0": 0, "a": [1], "b": [1]}]})"),
            "m.json: line 1: samples: 3 cycles at joints[0].w are over a million samples; give \"samples\"");
  EXPECT_NE(JsonError(R"({"format": "teachbench-fourier", "version": 9})").find("m.json: line 1: version: this file is version 9, newer"),
            std::string::npos);
  EXPECT_NE(JsonError("{\"format\": \n [").find("m.json: line 2"), std::string::npos);
  EXPECT_NE(JsonError(R"({"format": "teachbench-dmp", "version": 1})").find("format"), std::string::npos);
}

TEST(FourierMotionFile, UnknownKeysAreRefused) {
  const std::string head = R"({"format": "teachbench-fourier", "version": 1, "sample_period_s": 0.022, "samples": 0, )";
  EXPECT_EQ(JsonError(head + R"("joints": [{"name": "e", "nmae": "f", "w": 0.1, "a0": 0, "a": [1], "b": [1]}]})"),
            "m.json: line 1: joints[0].nmae: unknown key; did you mean 'name'? known keys here: name, w, a0, a, b");
  EXPECT_EQ(JsonError(head + R"("joint": [], "joints": [{"name": "e", "w": 0.1, "a0": 0, "a": [1], "b": [1]}]})"),
            "m.json: line 1: joint: unknown key; did you mean 'joints'? known keys here: format, version, "
            "sample_period_s, samples, joints");
}

}  // namespace
}  // namespace tb
