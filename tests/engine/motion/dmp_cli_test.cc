#include "engine/motion/dmp_cli.h"

#include <cmath>
#include <string>

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/core/atomic_file.h"
#include "engine/core/csv.h"
#include "engine/core/error.h"
#include "engine/motion/dmp_io.h"
#include "tests/engine/motion/dmp_test_util.h"

namespace tb {
namespace {

using testing_util::DemoRotation;
using testing_util::MinJerkBumpDemo;

std::string tmp(const std::string& name) { return ::testing::TempDir() + "/dmp_cli_" + name; }

std::string errorOf(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const UserError& e) {
    return e.what();
  }
  return "(no error)";
}

// A pose demo with the columns in a non-canonical order.
void writePoseDemo(const std::string& path) {
  const Trajectory xy = MinJerkBumpDemo(1.0, 0.01);
  Eigen::MatrixXd m(xy.samples(), 8);
  for (Eigen::Index k = 0; k < xy.samples(); ++k) {
    const Eigen::Quaterniond q = DemoRotation(xy.times[k]);
    m.row(k) << xy.times[k], q.w(), q.x(), q.y(), q.z(), xy.positions(k, 0), xy.positions(k, 1), 0.7;
  }
  WriteCsvAtomic(path, {"t", "qw", "qx", "qy", "qz", "x", "y", "z"}, m, 17);
}

TEST(DmpCli, LearnAndRolloutPlainDmp) {
  const Trajectory d = MinJerkBumpDemo(2.0, 0.01);
  Eigen::MatrixXd m(d.samples(), 3);
  m << d.times, d.positions;
  WriteCsvAtomic(tmp("plain.csv"), {"t", "j1", "j2"}, m, 17);
  DmpLearnCliOptions lo;
  lo.overwrite = true;  // fixed scratch paths, rewritten by every run
  lo.demo_path = tmp("plain.csv");
  lo.out_path = tmp("plain.json");
  lo.bases = 20;
  EXPECT_EQ(RunDmpLearn(lo), "learned 2-D DMP, gaussian forcing, 20 bases, from 201 samples "
                             "over 2 s -> " + lo.out_path);
  const DmpFile f = LoadDmpFile(lo.out_path);
  EXPECT_FALSE(f.isPose());
  EXPECT_NEAR(f.demo_dt, 0.01, 1e-12);
  EXPECT_EQ(f.dmp().tau(), 2.0);

  DmpRolloutCliOptions ro;
  ro.overwrite = true;
  ro.dmp_path = lo.out_path;
  ro.out_path = tmp("plain_out.csv");
  ro.goal = "1.0, -1.0";
  ro.tau = 4.0;
  ro.duration = 6.0;  // 1.5 tau
  RunDmpRollout(ro);
  const CsvTable out = ReadCsv(ro.out_path);
  EXPECT_EQ(out.names, (std::vector<std::string>{"t", "j1", "j2"}));
  ASSERT_EQ(out.data.rows(), 601);  // default dt = the demo's 0.01 s
  EXPECT_NEAR(out.data(600, 0), 6.0, 1e-9);
  EXPECT_NEAR(out.data(0, 1), d.positions(0, 0), 1e-12);
  // 0.5 % of the start-goal distance at 1.5 tau (see Dmp.GoalChange...).
  EXPECT_NEAR(out.data(600, 1), 1.0, 5e-3 * std::abs(1.0 - d.positions(0, 0)));
  EXPECT_NEAR(out.data(600, 2), -1.0, 5e-3 * std::abs(-1.0 - d.positions(0, 1)));
}

TEST(DmpCli, PoseHeaderInAnyOrderLearnsAPoseDmp) {
  writePoseDemo(tmp("pose.csv"));
  DmpLearnCliOptions lo;
  lo.overwrite = true;  // fixed scratch paths, rewritten by every run
  lo.demo_path = tmp("pose.csv");
  lo.out_path = tmp("pose.json");
  lo.forcing = "ros";
  lo.orientation = "components";
  EXPECT_EQ(RunDmpLearn(lo).rfind("learned 7-D pose DMP (components orientation), ros forcing", 0),
            0u);
  const DmpFile f = LoadDmpFile(lo.out_path);
  ASSERT_TRUE(f.isPose());
  EXPECT_NEAR(f.pose().start()[2], 0.7, 1e-12);  // z, stored in model order
  DmpRolloutCliOptions ro;
  ro.overwrite = true;
  ro.dmp_path = lo.out_path;
  ro.out_path = tmp("pose_out.csv");
  ro.dt = 0.005;
  // start in the file's column order: qw,qx,qy,qz,x,y,z
  ro.start = "1,0,0,0, 0.2,0.4,0.6";
  RunDmpRollout(ro);
  const CsvTable out = ReadCsv(ro.out_path);
  EXPECT_EQ(out.names, (std::vector<std::string>{"t", "qw", "qx", "qy", "qz", "x", "y", "z"}));
  EXPECT_EQ(out.data.rows(), 201);
  EXPECT_NEAR(out.data(0, 1), 1.0, 1e-12);
  EXPECT_NEAR(out.data(0, 7), 0.6, 1e-12);
  for (Eigen::Index k = 0; k < out.data.rows(); ++k) {
    EXPECT_NEAR(out.data.row(k).segment<4>(1).norm(), 1.0, 1e-9);
  }
}

TEST(DmpCli, ErrorsNameTheOptionOrFile) {
  writePoseDemo(tmp("pose2.csv"));
  DmpLearnCliOptions lo;
  lo.overwrite = true;  // fixed scratch paths, rewritten by every run
  lo.demo_path = tmp("pose2.csv");
  lo.out_path = tmp("pose2.json");
  RunDmpLearn(lo);
  DmpRolloutCliOptions ro;
  ro.overwrite = true;
  ro.dmp_path = lo.out_path;
  ro.out_path = tmp("pose2_out.csv");
  ro.start = "1,2,3";
  EXPECT_EQ(errorOf([&] { RunDmpRollout(ro); }),
            "--start: expected 7 comma-separated numbers (qw,qx,qy,qz,x,y,z), got 3");
  ro.start = "1,0,0,0,0.1,abc,0";
  EXPECT_EQ(errorOf([&] { RunDmpRollout(ro); }), "--start: value 6: not a number 'abc'");
  ro.start = "0,0,0,0,0,0,0";
  EXPECT_EQ(errorOf([&] { RunDmpRollout(ro); }),
            "--start: the quaternion (qw,qx,qy,qz) has zero norm");
  ro.start.clear();
  ro.tau = -2.0;
  EXPECT_EQ(errorOf([&] { RunDmpRollout(ro); }), "--tau: must be a positive number, got -2.000000");

  lo.forcing = "spline";
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }), "--forcing: expected gaussian or ros, got 'spline'");
  lo.forcing = "gaussian";
  lo.bases = 0;
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }), "--bases: need at least 1, got 0");

  WriteFileAtomic(tmp("bad_t.csv"), "time,x\n0,1\n1,2\n");
  lo.bases = 4;
  lo.demo_path = tmp("bad_t.csv");
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }),
            lo.demo_path + ": line 1, column 1: first column must be 't' (time in seconds), got 'time'");
  WriteFileAtomic(tmp("back_t.csv"), "t,x\n0,1\n\n0.5,2\n0.5,3\n");
  lo.demo_path = tmp("back_t.csv");
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }),
            lo.demo_path + ": line 5, column 1 ('t'): times must increase strictly (t=0.5 after t=0.5)");
}

// Numbers beyond what a learn or rollout can do are refused with the option
// (not a hang or a 2 GB allocation), non-finite learned weights are refused
// with the demo, and an existing output is kept unless --overwrite.
TEST(DmpCli, HostileNumbersAndExistingOutputs) {
  writePoseDemo(tmp("pose3.csv"));
  DmpLearnCliOptions lo;
  lo.demo_path = tmp("pose3.csv");
  lo.out_path = tmp("pose3.json");
  lo.overwrite = true;
  lo.bases = 1000000000;
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }), "--bases: at most 1000, got 1000000000");
  lo.bases = 4;
  RunDmpLearn(lo);
  lo.overwrite = false;
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }), lo.out_path + ": exists; choose another --out or add --overwrite");
  DmpRolloutCliOptions ro;
  ro.dmp_path = lo.out_path;
  ro.out_path = tmp("pose3_out.csv");
  ro.overwrite = true;
  ro.tau = 1e20;
  EXPECT_EQ(errorOf([&] { RunDmpRollout(ro); }), "--tau: must be at most 10000 s, got 1e+20");
  ro.tau.reset();
  ro.duration = 1e20;
  EXPECT_NE(errorOf([&] { RunDmpRollout(ro); }).find("--duration: must be at most 100000 s"), std::string::npos);
  // a demo with 1e308 m positions learns weights that overflow
  WriteFileAtomic(tmp("huge.csv"), "t,x\n0,0\n0.5,1e308\n1,-1e308\n1.5,0\n");
  lo.demo_path = tmp("huge.csv");
  lo.out_path = tmp("huge.json");
  std::filesystem::remove(lo.out_path);
  lo.overwrite = true;
  EXPECT_EQ(errorOf([&] { RunDmpLearn(lo); }),
            lo.demo_path + ": the learned DMP is not finite (values too large or samples too close in time); rescale "
                           "the demonstration or resample it");
  EXPECT_FALSE(std::filesystem::exists(lo.out_path));
}

}  // namespace
}  // namespace tb
