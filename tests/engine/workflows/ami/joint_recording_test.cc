#include "engine/workflows/ami/joint_recording.h"

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

std::string Write(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string p = dir / name;
  std::ofstream(p) << text;
  return p;
}

std::string LoadError(const std::string& path) {
  try {
    LoadJointRecording(path);
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(JointRecording, LoadsA22MsRecordingAndFindsTheWidestJoint) {
  TempDir dir;
  const std::string p = Write(dir, "r.csv", "t,shoulder,elbow\n0,0.1,1.0\n0.022,0.12,1.4\n0.044,0.11,0.6\n");
  const JointRecording r = LoadJointRecording(p);
  EXPECT_EQ(r.samples(), 3);
  EXPECT_EQ(r.joints, (std::vector<std::string>{"shoulder", "elbow"}));
  EXPECT_EQ(r.widestColumn(), 1);
  EXPECT_EQ(r.resolveJoint(""), 1);
  EXPECT_EQ(r.resolveJoint("shoulder"), 0);
  EXPECT_TRUE(r.notes.empty());
  EXPECT_DOUBLE_EQ(r.angles(2, 1), 0.6);
  try {
    r.resolveJoint("knee");
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()), p + ": --joint: no column 'knee' (columns: shoulder, elbow)");
  }
}

TEST(JointRecording, AnotherUniformRateIsResampledWithANote) {
  // 33 ms samples of x = 2 t: linear interpolation is exact, x(k 22 ms) = 0.044 k.
  TempDir dir;
  std::string text = "t,x\n";
  for (int k = 0; k <= 20; ++k) text += std::to_string(0.033 * k) + "," + std::to_string(2 * 0.033 * k) + "\n";
  const JointRecording r = LoadJointRecording(Write(dir, "r.csv", text));
  ASSERT_EQ(r.samples(), 31);  // floor(0.66 / 0.022) + 1
  for (int k = 0; k < 31; ++k) EXPECT_NEAR(r.angles(k, 0), 0.044 * k, 1e-9) << k;
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_NE(r.notes[0].find("resampled from 33.000 ms to 22.000 ms (21 -> 31 samples)"), std::string::npos) << r.notes[0];
}

TEST(JointRecording, ErrorsNameTheLine) {
  TempDir dir;
  const std::string back = Write(dir, "b.csv", "t,x\n0,1\n0.022,1\n0.022,1\n");
  EXPECT_EQ(LoadError(back), back + ": line 4: t = 0.022 s is not after the previous sample (0.022 s); t must increase");
  const std::string gap = Write(dir, "g.csv", "t,x\n0,1\n0.022,1\n0.044,1\n0.1,1\n0.122,1\n");
  EXPECT_NE(LoadError(gap).find(gap + ": line 5: non-uniform samples: a step of 56.000 ms"), std::string::npos)
      << LoadError(gap);
  const std::string nan = Write(dir, "n.csv", "t,x\n0,1\n0.022,nan\n");
  EXPECT_NE(LoadError(nan).find(nan + ": line 3, column 2 ('x')"), std::string::npos) << LoadError(nan);
  const std::string deg = Write(dir, "d.csv", "t,x\n0,1\n0.022,95\n");
  EXPECT_NE(LoadError(deg).find(deg + ": line 3, column 2 ('x'): 95 is not a joint angle in radians"),
            std::string::npos)
      << LoadError(deg);
  const std::string not_t = Write(dir, "t.csv", "time,x\n0,1\n0.022,1\n");
  EXPECT_EQ(LoadError(not_t), not_t + ": line 1, column 1: the first column must be 't' (seconds), got 'time'");
  const std::string only_t = Write(dir, "o.csv", "t\n0\n0.022\n");
  EXPECT_NE(LoadError(only_t).find("no joint columns"), std::string::npos);
  const std::string one = Write(dir, "1.csv", "t,x\n0,1\n");
  EXPECT_NE(LoadError(one).find("1 samples; a recording needs at least 2"), std::string::npos);
  const std::string empty = Write(dir, "e.csv", "");
  EXPECT_NE(LoadError(empty).find("empty file"), std::string::npos);
  EXPECT_NE(LoadError(dir / "missing.csv").find("cannot open"), std::string::npos);
}

TEST(JointRecording, DefaultMotionFromCsvOrFourierJson) {
  TempDir dir;
  FourierMotion m;
  FourierSeries s;
  s.w = 0.055;  // per 44 ms sample: 0.0275 per 22 ms sample
  s.a0 = 1.0;
  s.a = Eigen::VectorXd::Constant(1, 0.3);
  s.b = Eigen::VectorXd::Constant(1, 0.1);
  m.sample_period_s = 0.044;
  m.samples = 100;
  m.joints.push_back({"elbow", s});
  SaveFourierMotion(dir / "d.json", m);
  const DefaultMotion d = LoadDefaultMotion(dir / "d.json");
  ASSERT_TRUE(d.fourier.has_value());
  EXPECT_DOUBLE_EQ(d.fourier->joints[0].series.w, 0.0275);
  EXPECT_EQ(d.samples.samples(), 200);
  EXPECT_NEAR(d.samples.angles(20, 0), 1.0 + 0.3 * std::cos(0.0275 * 20) + 0.1 * std::sin(0.0275 * 20), 1e-12);
  ASSERT_EQ(d.samples.notes.size(), 1u);

  SaveJointRecording(dir / "d.csv", d.samples);
  const DefaultMotion c = LoadDefaultMotion(dir / "d.csv");
  EXPECT_FALSE(c.fourier.has_value());
  EXPECT_EQ(c.samples.samples(), 200);
  EXPECT_NEAR(c.samples.angles(20, 0), d.samples.angles(20, 0), 1e-8);
}

// Two rows 10^6 s apart asked the resampling for 4.5e7 rows: a hang and a
// gigabyte (found by fuzz_joint_recording as a timeout).
TEST(JointRecording, AHugeSpanIsRefusedNotResampled) {
  TempDir dir;
  const std::string p = Write(dir, "long.csv", "t,x\n0.674,0.4\n826410,0.5\n");
  EXPECT_NE(LoadError(p).find(p + ": line 3, column 1 ('t'): the recording spans 826409.326000 s, more than 10^6 samples"),
            std::string::npos)
      << LoadError(p);
}

}  // namespace
}  // namespace tb
