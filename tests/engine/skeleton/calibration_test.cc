#include "engine/skeleton/calibration.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "engine/core/csv.h"
#include "tests/common/temp_dir.h"
#include "tests/engine/skeleton/ntu_text.h"

namespace tb {
namespace {

Eigen::Vector3d& J(SkeletonJoints& s, int ntu) { return s[size_t(NtuIndex(ntu))]; }

// A person in Kinect camera space (m), turned so that every axis of the
// calibrated frame is a simple closed form:
//   torso T = (0.1, 0.3, 3.0), pelvis (0.1, 0, 3.0)          -> z = (0, 1, 0)
//   left shoulder T + (-0.25, 0.25, -0.1), right T + (0.05, 0.25, 0.1)
//   L - R = (-0.3, 0, -0.2) after removing z -> y = (-3, 0, -2)/sqrt 13
//   x = y × z = (2, 0, -3)/sqrt 13 (forward: mostly towards the camera, -z)
SkeletonJoints HandCase() {
  SkeletonJoints s;
  for (auto& p : s) p = Eigen::Vector3d(0.1, 0.3, 3.0);
  J(s, kNtuSpineMid) = Eigen::Vector3d(0.1, 0.3, 3.0);
  J(s, kNtuSpineBase) = Eigen::Vector3d(0.1, 0.0, 3.0);
  J(s, kNtuLeftShoulder) = Eigen::Vector3d(-0.15, 0.55, 2.9);
  J(s, kNtuRightShoulder) = Eigen::Vector3d(0.15, 0.55, 3.1);
  J(s, kNtuLeftElbow) = Eigen::Vector3d(-0.3, 0.3, 2.8);  // T + (-0.4, 0, -0.2)
  J(s, kNtuHead) = Eigen::Vector3d(0.1, 0.8, 3.0);        // T + (0, 0.5, 0)
  return s;
}

TEST(Calibration, HandComputedCase) {
  const double r13 = std::sqrt(13.0);
  SkeletonJoints out;
  ASSERT_EQ(CalibrateSkeleton(HandCase(), out), CalibrationStatus::kOk);
  auto expect = [&](int ntu, const Eigen::Vector3d& e) {
    EXPECT_NEAR((out[size_t(NtuIndex(ntu))] - e).norm(), 0.0, 1e-14) << "joint " << ntu << ": "
                                                                      << out[size_t(NtuIndex(ntu))].transpose();
  };
  expect(kNtuSpineMid, Eigen::Vector3d::Zero());
  expect(kNtuSpineBase, Eigen::Vector3d(0, 0, -0.3));
  expect(kNtuHead, Eigen::Vector3d(0, 0, 0.5));
  // (-0.4, 0, -0.2): x . d = (-0.8 + 0.6)/sqrt13, y . d = (1.2 + 0.4)/sqrt13
  expect(kNtuLeftElbow, Eigen::Vector3d(-0.2 / r13, 1.6 / r13, 0));
  // left shoulder (-0.25, 0.25, -0.1) -> (-0.2, 0.95)/sqrt13, 0.25; right (0.05, 0.25, 0.1) -> (-0.2, -0.35)/sqrt13
  expect(kNtuLeftShoulder, Eigen::Vector3d(-0.2 / r13, 0.95 / r13, 0.25));
  expect(kNtuRightShoulder, Eigen::Vector3d(-0.2 / r13, -0.35 / r13, 0.25));

  CalibrationFrame frame;
  ASSERT_EQ(ComputeCalibrationFrame(HandCase(), frame), CalibrationStatus::kOk);
  EXPECT_NEAR((frame.rotation.row(0) - Eigen::RowVector3d(2, 0, -3) / r13).norm(), 0, 1e-15);
  EXPECT_NEAR((frame.rotation.row(1) - Eigen::RowVector3d(-3, 0, -2) / r13).norm(), 0, 1e-15);
  EXPECT_NEAR((frame.rotation.row(2) - Eigen::RowVector3d(0, 1, 0)).norm(), 0, 1e-15);
  EXPECT_EQ(frame.origin, Eigen::Vector3d(0.1, 0.3, 3.0));
}

TEST(Calibration, PersonFacingTheKinectKeepsLeftAsLeftAndFacesForward) {
  // test::StandingPerson faces the sensor: its left arm is at -x (camera)
  SkeletonJoints s = test::StandingPerson();
  J(s, kNtuRightHand) = J(s, kNtuRightShoulder) + Eigen::Vector3d(0, 0, -0.5);  // reaching towards the camera
  SkeletonJoints out;
  ASSERT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kOk);
  EXPECT_GT(out[size_t(NtuIndex(kNtuLeftShoulder))].y(), 0.1);   // left is +y: no mirroring
  EXPECT_LT(out[size_t(NtuIndex(kNtuRightShoulder))].y(), -0.1);
  EXPECT_NEAR(out[size_t(NtuIndex(kNtuRightHand))].x(), 0.5, 1e-12);  // towards the camera is forward
  EXPECT_GT(out[size_t(NtuIndex(kNtuHead))].z(), 0.4);
}

TEST(Calibration, IsAProperRotationKeepingBoneLengths) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    SkeletonJoints s;
    for (auto& p : s) p = Eigen::Vector3d(u(rng), u(rng), 3.0 + u(rng));
    CalibrationFrame frame;
    ASSERT_EQ(ComputeCalibrationFrame(s, frame), CalibrationStatus::kOk);
    EXPECT_NEAR((frame.rotation * frame.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
    EXPECT_NEAR(frame.rotation.determinant(), 1.0, 1e-12);
    SkeletonJoints out;
    ASSERT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kOk);
    for (int a = 0; a < kNtuJointCount; ++a)
      for (int b = a + 1; b < kNtuJointCount; ++b)
        ASSERT_NEAR((out[size_t(a)] - out[size_t(b)]).norm(), (s[size_t(a)] - s[size_t(b)]).norm(), 1e-12);
  }
}

TEST(Calibration, SamePersonAnywhereInFrontOfTheCameraGivesTheSameSkeleton) {
  const SkeletonJoints base = test::StandingPerson();
  SkeletonJoints ref;
  ASSERT_EQ(CalibrateSkeleton(base, ref), CalibrationStatus::kOk);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d r = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d t(u(rng), u(rng), 3 * u(rng));
    SkeletonJoints moved;
    for (int j = 0; j < kNtuJointCount; ++j) moved[size_t(j)] = r * base[size_t(j)] + t;
    SkeletonJoints out;
    ASSERT_EQ(CalibrateSkeleton(moved, out), CalibrationStatus::kOk);
    for (int j = 0; j < kNtuJointCount; ++j) EXPECT_NEAR((out[size_t(j)] - ref[size_t(j)]).norm(), 0, 1e-12);
  }
}

TEST(Calibration, DegenerateSkeletonsAreReportedNotNaN) {
  SkeletonJoints s = HandCase();
  J(s, kNtuSpineBase) = J(s, kNtuSpineMid);
  SkeletonJoints out;
  for (auto& p : out) p = Eigen::Vector3d(7, 7, 7);
  EXPECT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kTorsoOnPelvis);
  for (const auto& p : out) EXPECT_EQ(p, Eigen::Vector3d(7, 7, 7));  // untouched

  s = HandCase();
  J(s, kNtuRightShoulder) = J(s, kNtuLeftShoulder);
  EXPECT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kShouldersAlongSpine);
  s = HandCase();
  J(s, kNtuRightShoulder) = J(s, kNtuLeftShoulder) + Eigen::Vector3d(0, 0.2, 0);  // along the spine (z = camera y)
  EXPECT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kShouldersAlongSpine);
  for (auto& p : s) p = Eigen::Vector3d::Zero();  // Kinect's all-zero skeletons
  EXPECT_EQ(CalibrateSkeleton(s, out), CalibrationStatus::kTorsoOnPelvis);
  EXPECT_STREQ(CalibrationStatusName(CalibrationStatus::kShouldersAlongSpine), "shoulders_along_spine");
}

TEST(Calibration, ClipListsDegenerateFramesAndCsvHasTheFixedHeader) {
  SkeletonClip clip;
  clip.frames.resize(3);
  clip.frames[0] = {4, HandCase()};
  clip.frames[1] = {5, HandCase()};
  J(clip.frames[1].joints, kNtuSpineBase) = J(clip.frames[1].joints, kNtuSpineMid);
  clip.frames[2] = {9, test::StandingPerson()};
  CalibratedClip c = CalibrateClip(clip);
  ASSERT_EQ(c.frames.size(), 2u);
  EXPECT_EQ(c.frames[0].frame, 4);
  EXPECT_EQ(c.frames[1].frame, 9);
  ASSERT_EQ(c.degenerate.size(), 1u);
  EXPECT_EQ(c.degenerate[0].first, 5);
  EXPECT_EQ(c.degenerate[0].second, CalibrationStatus::kTorsoOnPelvis);

  TempDir dir;
  WriteCalibratedCsv(dir / "cal.csv", c.frames);
  CsvTable t = ReadCsv(dir / "cal.csv");
  ASSERT_EQ(t.names.size(), 76u);
  EXPECT_EQ(t.names[0], "frame");
  EXPECT_EQ(t.names[1], "j1_x");
  EXPECT_EQ(t.names[2], "j1_y");
  EXPECT_EQ(t.names[3], "j1_z");
  EXPECT_EQ(t.names[75], "j25_z");
  ASSERT_EQ(t.data.rows(), 2);
  EXPECT_EQ(t.data(0, 0), 4);
  EXPECT_EQ(t.data(1, 0), 9);
  // left elbow (joint 6) of the hand case: columns 16-18
  EXPECT_NEAR(t.data(0, 16), -0.2 / std::sqrt(13.0), 1e-10);
  EXPECT_NEAR(t.data(0, 17), 1.6 / std::sqrt(13.0), 1e-10);
  EXPECT_NEAR(t.data(0, 18), 0.0, 1e-10);
}

}  // namespace
}  // namespace tb
