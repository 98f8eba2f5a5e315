#include "engine/workflows/bed_bathing/reward.h"

#include <gtest/gtest.h>

namespace tb {
namespace {

TEST(BedBathingReward, MatchesHandCalculation) {
  BedBathingRewardInputs in;
  in.tool_person_distance_m = 0.01;
  in.action_norm = 0.5;
  in.new_markers = 2;
  in.tool_speed_m_s = 0.1;
  in.total_force_on_person_N = 12.0;
  in.tool_force_on_person_N = 11.0;
  BedBathingRewardTerms t = BedBathingReward(in);
  // 1.0*-0.01, 0.01*-0.5, 5*2, 0.25*-0.1, 0.01*-(12-11), 0.05*-11 (11 N >= 10 N)
  EXPECT_DOUBLE_EQ(t.distance, -0.01);
  EXPECT_DOUBLE_EQ(t.action, -0.005);
  EXPECT_DOUBLE_EQ(t.wiping, 10.0);
  EXPECT_DOUBLE_EQ(t.velocity, -0.025);
  EXPECT_DOUBLE_EQ(t.force_nontarget, -0.01);
  EXPECT_DOUBLE_EQ(t.high_forces, -0.55);
  EXPECT_NEAR(t.total, -0.01 - 0.005 + 10.0 - 0.025 - 0.01 - 0.55, 1e-12);
}

TEST(BedBathingReward, HighForcePenaltyOnlyFromTheThreshold) {
  BedBathingRewardInputs in;
  in.tool_force_on_person_N = 9.99;
  in.total_force_on_person_N = 9.99;
  EXPECT_DOUBLE_EQ(BedBathingReward(in).high_forces, 0.0);
  in.tool_force_on_person_N = in.total_force_on_person_N = 10.0;
  EXPECT_DOUBLE_EQ(BedBathingReward(in).high_forces, -0.5);
  // penetration (negative distance) is rewarded, as PyBullet's signed distance does
  in.tool_person_distance_m = -0.002;
  EXPECT_DOUBLE_EQ(BedBathingReward(in).distance, 0.002);
}

}  // namespace
}  // namespace tb
