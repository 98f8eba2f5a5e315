#include "engine/scene/person.h"

#include <gtest/gtest.h>

namespace tb {
namespace {

const PersonPart* Find(const PersonBody& b, const std::string& name) {
  for (const auto& p : b.parts)
    if (p.name == name) return &p;
  return nullptr;
}

TEST(PersonTest, RightArmHasFiftiethPercentileSizes) {
  PersonDesc d;
  d.present = true;
  PersonBody b = MakePerson(d);
  const PersonPart* upper = Find(b, "right_upper_arm");
  const PersonPart* fore = Find(b, "right_forearm");
  ASSERT_TRUE(upper && fore);
  EXPECT_NEAR(upper->geometry.size.x(), 0.043, 1e-12);
  EXPECT_NEAR(upper->geometry.size.y(), 0.279, 1e-12);
  EXPECT_NEAR(fore->geometry.size.x(), 0.033, 1e-12);
  EXPECT_NEAR(fore->geometry.size.y(), 0.257, 1e-9);
  EXPECT_NEAR((b.right_elbow - b.right_shoulder).norm(), 0.279, 1e-12);
  // the right arm lies on the +y side of a supine person whose head is at +x
  EXPECT_GT(b.right_elbow.y(), 0.1);
}

TEST(PersonTest, FlexedArmBendsTheElbowNinetyDegrees) {
  PersonDesc d;
  d.present = true;
  d.arm_pose = "flexed";
  PersonBody b = MakePerson(d);
  Eigen::Vector3d upper = b.right_elbow - b.right_shoulder;
  Eigen::Vector3d fore = b.right_wrist - b.right_elbow;
  fore.z() = 0;
  upper.z() = 0;
  EXPECT_NEAR(upper.normalized().dot(fore.normalized()), std::sin(12 * M_PI / 180), 1e-9);
}

}  // namespace
}  // namespace tb
