#include "engine/workflows/ami/people.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

TEST(DefaultHammering, ThreeCyclesOfTheElbowWithinZenosLimits) {
  const FourierMotion m = DefaultHammering();
  EXPECT_EQ(m.sampleCount(), 171);
  const Eigen::MatrixXd x = m.sample();
  ASSERT_EQ(x.cols(), 4);
  JointRecording r;
  r.joints = kZenoArmJoints;
  r.angles = x;
  EXPECT_EQ(r.joints[static_cast<size_t>(r.widestColumn())], "elbow_gamma");
  const Eigen::VectorXd elbow = x.col(3);
  // Zeno's elbow_gamma: 0 .. 2.094 rad, 3 rad/s (assets/robots/zeno/zeno_arm.urdf).
  EXPECT_GT(elbow.minCoeff(), 0.0);
  EXPECT_LT(elbow.maxCoeff(), 2.094);
  double peak_speed = 0.0;
  for (int i = 1; i < elbow.size(); ++i) peak_speed = std::max(peak_speed, std::abs(elbow[i] - elbow[i - 1]) / 0.022);
  EXPECT_LT(peak_speed, 3.0);
  for (const FourierJoint& j : m.joints) EXPECT_DOUBLE_EQ(j.series.w, 0.11);
}

TEST(GeneratedSubjects, GroupsRangesAndPublishedFactors) {
  const std::vector<SubjectSpec> s = GeneratedSubjectSpecs();
  ASSERT_EQ(s.size(), 24u);
  int slow = 0, fast = 0, weighted = 0;
  for (const SubjectSpec& p : s) {
    EXPECT_GE(p.lag_samples, 2);
    EXPECT_LE(p.lag_samples, 7);
    EXPECT_GT(p.noise_rad, 0.0);
    EXPECT_GT(p.tremor_rad, 0.0);
    if (p.group == "slow") {
      ++slow;
      EXPECT_GE(p.w, 0.05);
      EXPECT_LE(p.w, 0.08);
      EXPECT_EQ(p.w, p.w_end);
      EXPECT_TRUE(std::isfinite(p.paper_decrease_percent));
    } else if (p.group == "fast") {
      ++fast;
      EXPECT_GE(p.w, 0.25);
      EXPECT_LE(p.w, 0.33);
      EXPECT_TRUE(std::isfinite(p.paper_decrease_percent));
    } else {
      ++weighted;
      EXPECT_EQ(p.group, "weighted");
      EXPECT_LT(p.w_end, p.w);  // they slow down
      EXPECT_FALSE(std::isfinite(p.paper_decrease_percent));
    }
  }
  EXPECT_EQ(slow, 11);
  EXPECT_EQ(fast, 6);
  EXPECT_EQ(weighted, 7);
  // Taghavi et al., n.d.: fast S1 alpha 1.1, w 0.31 (Fig. 3); slow S2 w 0.06 (Fig. 5); Table 3 and 4 values.
  EXPECT_EQ(s[11].id, "fast_01");
  EXPECT_DOUBLE_EQ(s[11].alpha, 1.1);
  EXPECT_DOUBLE_EQ(s[11].w, 0.31);
  EXPECT_DOUBLE_EQ(s[1].w, 0.06);
  EXPECT_DOUBLE_EQ(s[0].paper_decrease_percent, 92.4);
  EXPECT_DOUBLE_EQ(s[10].paper_decrease_percent, 86.0);
  EXPECT_DOUBLE_EQ(s[14].paper_decrease_percent, 44.1);
}

TEST(GeneratedSubjects, DeterministicAndFollowingTheirFactors) {
  const FourierMotion def = DefaultHammering();
  const std::vector<SubjectSpec> specs = GeneratedSubjectSpecs();
  for (const SubjectSpec& spec : specs) {
    const JointRecording a = GenerateSubject(def, spec), b = GenerateSubject(def, spec);
    ASSERT_EQ(a.samples(), 171);
    EXPECT_EQ((a.angles - b.angles).cwiseAbs().maxCoeff(), 0.0);
    // The held start pose during the reaction lag (noise and tremor aside).
    const Eigen::VectorXd elbow = a.angles.col(3);
    EXPECT_NEAR(elbow[0], elbow[spec.lag_samples - 1], 8 * spec.noise_rad + 2 * spec.tremor_rad) << spec.id;
    // Its fundamental frequency within the drift, wander and lag.
    const FourierFit fit = FitFourier(elbow, {}, spec.id);
    const double lo = std::min(spec.w, spec.w_end), hi = std::max(spec.w, spec.w_end);
    EXPECT_GT(fit.series.w, 0.85 * lo) << spec.id;
    EXPECT_LT(fit.series.w, 1.1 * hi) << spec.id;
  }
  EXPECT_NE((GenerateSubject(def, specs[0]).angles - GenerateSubject(def, specs[1]).angles).norm(), 0.0);
}

TEST(GeneratedSubjects, ManifestRoundTripAndTheBundleIsTheGeneratorsOutput) {
  TempDir dir;
  const std::vector<std::string> files = WriteGeneratedSubjects(dir.path());
  EXPECT_EQ(files.size(), 27u);
  const SubjectManifest m = LoadSubjectManifest(dir / "subjects.json");
  EXPECT_EQ(m.subjects.size(), 24u);
  EXPECT_EQ(m.default_file, "default_hammering.csv");
  EXPECT_EQ(m.files[3], "slow_04.csv");
  EXPECT_DOUBLE_EQ(m.subjects[11].w, 0.31);
  EXPECT_EQ(m.subjects[11].paper_note, "Fig. 3: alpha 1.1, w 0.31");
  // assets/ami holds exactly what `teachbench ami generate --out assets/ami --seed 1` writes.
  for (const std::string& f : files) {
    const std::string name = std::filesystem::path(f).filename().string();
    EXPECT_TRUE(ReadFile(f) == ReadFile(std::string(TB_ASSETS_DIR) + "/ami/" + name))
        << name << " differs: rerun teachbench ami generate --out assets/ami --seed 1";
  }
}

// subjects.json by hand: a misspelt factor of a subject is refused.
TEST(GeneratedSubjects, ManifestUnknownKeysAreRefused) {
  std::string text = ReadFile(std::string(TB_ASSETS_DIR) + "/ami/subjects.json");
  const size_t at = text.find("\"alpha_end\"");
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"alpha_ned\": 1, ");
  try {
    SubjectManifestFromJson(text, "subjects.json");
    ADD_FAILURE() << "accepted";
  } catch (const UserError& e) {
    const std::string line = std::to_string(1 + std::count(text.begin(), text.begin() + std::ptrdiff_t(at), '\n'));
    EXPECT_EQ(std::string(e.what()).rfind("subjects.json: line " + line +
                                              ": subjects[0].alpha_ned: unknown key; did you mean 'alpha_end'?",
                                          0),
              0u)
        << e.what();
  }
}

}  // namespace
}  // namespace tb
