#include "engine/skeleton/skeleton_draw.h"

#include <set>

#include <gtest/gtest.h>

#include "engine/skeleton/calibration.h"
#include "tests/engine/skeleton/ntu_text.h"

namespace tb {
namespace {

SkeletonJoints Calibrated() {
  SkeletonJoints out;
  EXPECT_EQ(CalibrateSkeleton(test::StandingPerson(), out), CalibrationStatus::kOk);
  return out;
}

TEST(SkeletonDraw, BonesCoverEveryJointOnce) {
  std::set<int> children;
  for (const auto& b : kNtuBones) {
    EXPECT_TRUE(children.insert(b[1]).second) << b[1];
    EXPECT_NE(b[1], kNtuSpineBase);
  }
  EXPECT_EQ(children.size(), 24u);  // every joint but the root has one parent bone
}

TEST(SkeletonDraw, LinesPerBoneCrossesPerJointArmSegmentsInTheirColours) {
  const SkeletonJoints s = Calibrated();
  DrawList list;
  AppendSkeletonDraw(s, SkeletonDrawOptions(), list);
  ASSERT_EQ(list.lines.size(), size_t(kNtuBoneCount + 3 * kNtuJointCount));
  EXPECT_TRUE(list.items.empty());
  EXPECT_TRUE(list.overlay_lines.empty());
  int coloured = 0;
  for (int b = 0; b < kNtuBoneCount; ++b) {
    const DrawLine& l = list.lines[size_t(b)];
    EXPECT_EQ(l.a, s[size_t(NtuIndex(kNtuBones[size_t(b)][0]))].cast<float>());
    EXPECT_EQ(l.b, s[size_t(NtuIndex(kNtuBones[size_t(b)][1]))].cast<float>());
    for (int seg = 0; seg < kArmSegmentCount; ++seg)
      if (kNtuBones[size_t(b)] == kArmSegmentNtuJoints[size_t(seg)]) {
        EXPECT_EQ(l.color, kArmSegmentColors[size_t(seg)]) << kArmSegmentNames[size_t(seg)];
        ++coloured;
      }
    if (l.color != kSkeletonBoneColor) {
      EXPECT_TRUE(b == 5 || b == 6 || b == 11 || b == 12) << b;
    }
  }
  EXPECT_EQ(coloured, 4);
  // the four colours differ
  for (int a = 0; a < 4; ++a)
    for (int b = a + 1; b < 4; ++b) EXPECT_NE(kArmSegmentColors[size_t(a)], kArmSegmentColors[size_t(b)]);
}

TEST(SkeletonDraw, BesideTheRobotScaledToItsShoulders) {
  const SkeletonJoints s = Calibrated();  // shoulder width 0.34 m
  Eigen::Isometry3d torso = Eigen::Isometry3d::Identity();
  torso.translation() = Eigen::Vector3d(0, 0, 0.3);  // the nao_teaching scene's robot
  torso.rotate(Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()));
  SkeletonDrawOptions o = SkeletonBesideRobot(s, torso, 0.196);
  EXPECT_NEAR(o.scale, 0.196 / 0.34, 1e-12);
  o.overlay = true;
  MeshLibrary meshes;
  DrawList list;
  AppendSkeletonDraw(s, o, list, &meshes);
  AppendSkeletonDraw(s, o, list, &meshes);  // the marker mesh is added once
  EXPECT_EQ(meshes.size(), 1);
  EXPECT_EQ(list.overlay_lines.size(), size_t(2 * kNtuBoneCount));
  EXPECT_TRUE(list.lines.empty());
  ASSERT_EQ(list.items.size(), size_t(2 * kNtuJointCount));
  // by hand: the torso (spine mid) sits 0.45 m to the robot's right, the left
  // shoulder (0, 0.17, 0.18) scaled, turned by the robot's yaw 0.5
  const Eigen::Vector3d right = torso.linear() * Eigen::Vector3d(0, -0.45, 0);
  const Eigen::Vector3d torso_at = Eigen::Vector3d(0, 0, 0.3) + right;
  EXPECT_NEAR((list.items[size_t(NtuIndex(kNtuSpineMid))].model.block<3, 1>(0, 3).cast<double>() - torso_at).norm(),
              0, 1e-6);
  const Eigen::Vector3d ls = torso_at + torso.linear() * (o.scale * Eigen::Vector3d(0, 0.17, 0.18));
  EXPECT_NEAR((list.items[size_t(NtuIndex(kNtuLeftShoulder))].model.block<3, 1>(0, 3).cast<double>() - ls).norm(), 0,
              1e-6);
  EXPECT_FLOAT_EQ(list.items[0].model(0, 0), float(o.marker_radius_m));
  EXPECT_EQ(list.items[0].pick_id, -1);
}

}  // namespace
}  // namespace tb
