#include "engine/physics/step_control.h"

#include <limits>

#include <gtest/gtest.h>

namespace tb {
namespace {

TEST(StepControlTest, RealTimeAtOneX) {
  StepControl c(0.001);
  int steps = 0;
  for (int i = 0; i < 60; ++i) steps += c.advance(1.0 / 60.0).steps;
  EXPECT_EQ(steps, 1000);  // the backlog carries the fractions over
  EXPECT_NEAR(c.realTimeFactor(), 1.0, 1e-3);
  EXPECT_EQ(c.advance(0.01).status, PaceStatus::kOk);
}

TEST(StepControlTest, SpeedFactorScalesAndClamps) {
  StepControl c(0.001);
  c.setSpeedFactor(0.5);
  EXPECT_EQ(c.advance(0.02).steps, 10);
  c.setSpeedFactor(10.0);
  EXPECT_DOUBLE_EQ(c.speedFactor(), StepControl::kMaxSpeed);
  EXPECT_EQ(c.advance(0.01).steps, 40);
  c.setSpeedFactor(0.0);
  EXPECT_DOUBLE_EQ(c.speedFactor(), StepControl::kMinSpeed);
  c.setSpeedFactor(std::numeric_limits<double>::quiet_NaN());
  EXPECT_DOUBLE_EQ(c.speedFactor(), StepControl::kMinSpeed);
}

TEST(StepControlTest, PauseAndSingleStep) {
  StepControl c(0.001);
  c.pause();
  StepPlan p = c.advance(0.5);
  EXPECT_EQ(p.steps, 0);
  EXPECT_EQ(p.status, PaceStatus::kPaused);
  c.requestSingleStep();
  p = c.advance(0.016);
  EXPECT_EQ(p.steps, 1);
  EXPECT_EQ(p.status, PaceStatus::kPaused);
  EXPECT_EQ(c.advance(0.016).steps, 0);  // one request, one step
  c.run();
  // the paused time is not replayed on resume
  EXPECT_EQ(c.advance(0.005).steps, 5);
  EXPECT_EQ(c.totalSteps(), 6u);
}

TEST(StepControlTest, CapDropsTheBacklog) {
  StepControl c(0.001, 50);
  StepPlan p = c.advance(1.0);
  EXPECT_EQ(p.steps, 50);
  EXPECT_TRUE(p.capped);
  p = c.advance(0.01);
  EXPECT_EQ(p.steps, 10);
  EXPECT_FALSE(p.capped);
  // a slow machine: 50 steps per 0.1 s frame is a real-time factor of 0.5
  for (int i = 0; i < 20; ++i) c.advance(0.1);
  EXPECT_NEAR(c.realTimeFactor(), 0.5, 1e-9);
}

TEST(StepControlTest, DivergedStopsUntilReset) {
  StepControl c(0.001);
  c.markDiverged();
  StepPlan p = c.advance(0.1);
  EXPECT_EQ(p.steps, 0);
  EXPECT_EQ(p.status, PaceStatus::kDiverged);
  c.requestSingleStep();
  EXPECT_EQ(c.advance(0.1).steps, 0);
  c.reset();
  EXPECT_EQ(c.advance(0.003).steps, 3);
}

TEST(StepControlTest, BadWallTimesCountAsZero) {
  StepControl c(0.001);
  EXPECT_EQ(c.advance(-1.0).steps, 0);
  EXPECT_EQ(c.advance(std::numeric_limits<double>::infinity()).steps, 0);
  EXPECT_EQ(c.realTimeFactor(), 0.0);
  EXPECT_THROW(StepControl(0.0), std::invalid_argument);
}

TEST(StepControlTest, RealTimeFactorUsesTheWindow) {
  StepControl c(0.001, 1000, 1.0);
  c.pause();
  for (int i = 0; i < 100; ++i) c.advance(0.01);  // 1 s paused
  EXPECT_NEAR(c.realTimeFactor(), 0.0, 1e-12);
  c.run();
  c.setSpeedFactor(2.0);
  for (int i = 0; i < 100; ++i) c.advance(0.01);  // the next 1 s at 2x
  EXPECT_NEAR(c.realTimeFactor(), 2.0, 1e-9);
}

}  // namespace
}  // namespace tb
