// `teachbench teachme score` through the real executable: the JSON shape, a
// clean generated frame scored against its teacher pose, and user errors.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/core/csv.h"
#include "tests/common/exec.h"
#include "tests/common/temp_dir.h"

namespace tb {
namespace {

using test::Exec;
using test::ExecResult;

const std::string kExe = TB_TEACHBENCH_EXE;
const char* kJoints[] = {"LShoulderPitch", "LShoulderRoll", "LElbowYaw", "LElbowRoll", "LWristYaw",
                         "RShoulderPitch", "RShoulderRoll", "RElbowYaw", "RElbowRoll", "RWristYaw"};

ExecResult Teachbench(const std::string& args) { return Exec(kExe + " " + args); }

std::string Quoted(const nlohmann::json& j) { return "'" + j.dump() + "'"; }

class TeachMeScoreCli : public ::testing::Test {
 protected:
  void SetUp() override {
    clip_ = dir_ / "clean.skeleton";
    teacher_ = dir_ / "teacher.csv";
    ExecResult r = Teachbench("skeleton generate --motion waving --frames 40 --subject 5 --seed 3 --clean --out " + clip_ +
                       " --teacher " + teacher_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  nlohmann::json teacherPose(int frame) {
    CsvTable t = ReadCsv(teacher_);
    nlohmann::json q;
    for (int i = 0; i < 10; ++i) q[kJoints[i]] = t.data(frame, i + 1);
    return q;
  }
  TempDir dir_;
  std::string clip_, teacher_;
};

TEST_F(TeachMeScoreCli, TeacherPoseOfACleanFrameScoresOne) {
  for (int frame : {0, 20, 39}) {
    ExecResult r = Teachbench("teachme score --skeleton " + clip_ + " --frame " + std::to_string(frame) + " --q " +
                       Quoted(teacherPose(frame)) + " --json");
    ASSERT_EQ(r.code, 0) << r.err;
    nlohmann::json j = nlohmann::json::parse(r.out);
    ASSERT_TRUE(j["L_p2"].is_number());
    // the file's 7 digits and the CSV's 10: angles within 1e-5 rad
    EXPECT_GT(j["L_p2"].get<double>(), 1.0 - 1e-4) << "frame " << frame;
    ASSERT_EQ(j["delta_rad"].size(), 4u);
    for (const char* k : {"ur", "lr", "ul", "ll"}) {
      ASSERT_TRUE(j["delta_rad"][k].is_number()) << k;
      EXPECT_LT(j["delta_rad"][k].get<double>(), 1e-4) << k;
    }
    EXPECT_EQ(j["clamped_joints"], nlohmann::json::array());
    // the wrist yaw does not show in a skeleton, nor in L_p2
    nlohmann::json q = teacherPose(frame);
    q["RWristYaw"] = -1.5;
    q["LWristYaw"] = 1.5;
    nlohmann::json w = nlohmann::json::parse(Teachbench("teachme score --skeleton " + clip_ + " --frame " +
                                                 std::to_string(frame) + " --q " + Quoted(q) + " --json")
                                                 .out);
    EXPECT_DOUBLE_EQ(w["L_p2"].get<double>(), j["L_p2"].get<double>());
  }
}

TEST_F(TeachMeScoreCli, MissingJointsAreZeroAndOutOfLimitJointsAreReported) {
  ExecResult none = Teachbench("teachme score --skeleton " + clip_ + " --frame 5 --q '{}' --json");
  nlohmann::json zeros;
  for (const char* n : kJoints) zeros[n] = 0.0;
  ExecResult all = Teachbench("teachme score --skeleton " + clip_ + " --frame 5 --q " + Quoted(zeros) + " --json");
  ASSERT_EQ(none.code, 0) << none.err;
  EXPECT_EQ(none.out, all.out);
  nlohmann::json j = nlohmann::json::parse(none.out);
  // 0 is outside both ElbowRoll ranges
  EXPECT_EQ(j["clamped_joints"], nlohmann::json::array({"LElbowRoll", "RElbowRoll"}));
  EXPECT_LT(j["L_p2"].get<double>(), 0.9);

  ExecResult text = Teachbench("teachme score --skeleton " + clip_ + " --frame 5");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_EQ(text.out.rfind("L_p2 ", 0), 0u) << text.out;
  EXPECT_NE(text.out.find("clamped to the NAO limits before FK: LElbowRoll,RElbowRoll"), std::string::npos);
}

TEST_F(TeachMeScoreCli, BadInputIsOneLineAndExitTwo) {
  auto expect_error = [](const ExecResult& r, const std::string& message) {
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err, "teachbench: error: " + message + "\n");
  };
  ExecResult r = Teachbench("teachme score --skeleton " + clip_ + " --frame 5 --q '{\"LShoulderPich\": 0.3}'");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("teachbench: error: --q: LShoulderPich: unknown joint", 0), 0u) << r.err;
  expect_error(Teachbench("teachme score --skeleton " + clip_ + " --frame 5 --q '{\"LElbowRoll\": \"x\"}'"),
               "--q: LElbowRoll: expected a finite number (rad), got \"x\"");
  expect_error(Teachbench("teachme score --skeleton " + clip_ + " --frame 40"),
               clip_ + ": frame 40: no such frame: the file has 40 frames (0-based --frame)");
  expect_error(Teachbench("teachme score --skeleton " + (dir_ / "none.skeleton") + " --frame 0"),
               dir_ / "none.skeleton" + ": cannot open: file does not exist or is not readable");

  // every frame corrupted: the frame was dropped
  const std::string broken = dir_ / "broken.skeleton";
  ASSERT_EQ(Teachbench("skeleton generate --motion waving --frames 5 --glitch-rate 1 --out " + broken).code, 0);
  r = Teachbench("teachme score --skeleton " + broken + " --frame 2");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind("teachbench: error: " + broken + ": frame 2: dropped by the filter (", 0), 0u) << r.err;
  EXPECT_EQ(Teachbench("teachme score --frame 2").code, 2);  // --skeleton is required
}

}  // namespace
}  // namespace tb
