#include "engine/workflows/bed_bathing/wiping_markers.h"

#include <cmath>

#include <gtest/gtest.h>

#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/wipe_demo.h"

namespace tb {
namespace {

double distanceToLine(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Vector3d d = (b - a).normalized();
  return ((p - a) - (p - a).dot(d) * d).norm();
}

TEST(WipingMarkers, AssistiveGymCountForTheMaleArm) {
  SceneDesc desc = LoadScene(ResolveScenePath("bed_bathing"));
  PersonBody person = MakePerson(desc.person);
  WipingMarkers markers(person);
  // upper arm: int(0.279/0.03) = 9 rings of int(2 pi 0.043 / 0.03) = 9;
  // forearm: int(0.257/0.03) = 8 rings of int(2 pi 0.033 / 0.03) = 6 -> 81 + 48
  ASSERT_EQ(markers.size(), 129);
  ArmAxis arm = RightArmAxis(person);
  int upper = 0;
  for (const WipeMarker& m : markers.markers()) {
    if (m.limb == MarkerLimb::kUpperArm) {
      ++upper;
      EXPECT_NEAR(distanceToLine(m.position, arm.upper_a, arm.upper_b), 0.043, 1e-12);
    } else {
      EXPECT_NEAR(distanceToLine(m.position, arm.fore_a, arm.fore_b), 0.033, 1e-12);
    }
  }
  EXPECT_EQ(upper, 81);
  // the first ring starts on top (world up) at 1/10 of the upper arm
  const Eigen::Vector3d first = markers.markers()[0].position;
  Eigen::Vector3d expected = arm.upper_a + (arm.upper_b - arm.upper_a) / 10.0 + Eigen::Vector3d(0, 0, 0.043);
  EXPECT_NEAR((first - expected).norm(), 0.0, 1e-3);  // arm axis tilted < 1 deg from horizontal
}

TEST(WipingMarkers, ContactWipesMarkersStrictlyWithinTheRadius) {
  std::vector<WipeMarker> m = {{Eigen::Vector3d(0, 0, 0), MarkerLimb::kForearm},
                               {Eigen::Vector3d(0.02, 0, 0), MarkerLimb::kForearm},
                               {Eigen::Vector3d(0.025, 0, 0), MarkerLimb::kForearm},
                               {Eigen::Vector3d(0.03, 0, 0), MarkerLimb::kForearm},
                               {Eigen::Vector3d(0.01, 0, 0), MarkerLimb::kUpperArm}};
  WipingMarkers markers(m, 0.025);
  EXPECT_EQ(markers.wipe(MarkerLimb::kForearm, Eigen::Vector3d(0, 0, 0)), 2);  // 0 and 0.02 m
  EXPECT_EQ(markers.wipe(MarkerLimb::kForearm, Eigen::Vector3d(0, 0, 0)), 0);  // already wiped
  EXPECT_EQ(markers.wiped(), 2);
  EXPECT_DOUBLE_EQ(markers.wipedPercent(), 40.0);
  EXPECT_EQ(markers.wipe(MarkerLimb::kUpperArm, Eigen::Vector3d(0.01, 0.02, 0)), 1);
  EXPECT_EQ(markers.wipe(MarkerLimb::kForearm, Eigen::Vector3d(0.05, 0, 0)), 1);  // 0.03 (0.025 is exactly 0.025 away)
  markers.reset();
  EXPECT_EQ(markers.wiped(), 0);
}

TEST(WipingMarkers, CapsulePointsMatchAssistiveGymLayout) {
  // 0.1 m capsule, radius 0.02, spacing 0.03: int(0.1/0.03) = 3 sections at
  // 0.025, 0.05, 0.075 m; int(2 pi 0.02 / 0.03) = 4 points per ring 1.5 rad apart
  auto pts = CapsuleMarkerPoints(Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, -0.1), 0.02, 0.03,
                                 Eigen::Vector3d::UnitX());
  ASSERT_EQ(pts.size(), 12u);
  EXPECT_NEAR(pts[0].z(), -0.025, 1e-12);
  EXPECT_NEAR(pts[4].z(), -0.05, 1e-12);
  EXPECT_NEAR(pts[0].x(), 0.02, 1e-12);
  EXPECT_NEAR(pts[1].x(), 0.02 * std::cos(1.5), 1e-12);
}

}  // namespace
}  // namespace tb
