// SimRecorder: what it records is what the world held after each step.
#include "engine/runner/sim_recorder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/recording/recording.h"
#include "engine/scene/scene.h"
#include "tests/engine/runner/test_util.h"

namespace tb {
namespace {

using ::testing::ElementsAre;

TEST(SimRecorderTest, StreamsHoldTheWorldStateAfterEveryStep) {
  TempDir tmp;
  Simulation sim(LoadScene(ResolveScenePath("bed_bathing")));
  const int wi = sim.robot(0).world_index;
  const int hand = sim.robot(0).model.linkIndex("right_hand");
  // an independent observer keeps its own copy of the state
  std::vector<Eigen::VectorXd> q_ref, target_ref;
  std::vector<Eigen::Vector3d> hand_ref;
  std::vector<double> t_ref;
  sim.addObserver([&](Simulation& s) {
    q_ref.push_back(s.world().q(wi));
    target_ref.push_back(s.world().jointTargets(wi));
    hand_ref.push_back(s.world().linkPose(wi, hand).translation());
    t_ref.push_back(s.world().time());
  });
  SimRecorder rec(sim);
  RecordingInfo info;
  info.scene = "bed_bathing";
  info.seed = 7;
  SimRecorderOptions opt;
  opt.links = {"sawyer/right_hand"};
  opt.contact_pairs = {{"tool", "person"}};
  rec.create(tmp / "rec", info, opt);
  int calls = 0;
  rec.addStream("reward", StreamKind::kReward, {"reward"}, {""},
                [&calls](const Simulation& s, double* row) { row[0] = 2.0 * s.world().time(); ++calls; });
  int ev = rec.addEventStream("events", StreamKind::kCustom, {"t", "value"}, {"s", ""});
  rec.start();
  // the arm moves: a target offset on joint 0
  Eigen::VectorXd target = sim.world().q(wi);
  target[0] += 0.2;
  sim.world().setJointTargets(wi, target);
  for (int i = 0; i < 250; ++i) {
    sim.step();
    if (i == 100) {
      rec.mark("halfway");
      double row[2] = {sim.world().time(), 42.0};
      rec.append(ev, row);
    }
  }
  rec.close();
  EXPECT_EQ(calls, 250);

  Recording r = Recording::Open(tmp / "rec");
  EXPECT_TRUE(r.isComplete());
  EXPECT_EQ(r.info().seed, 7u);
  EXPECT_DOUBLE_EQ(r.info().rates_hz.at("physics"), 1000.0);
  const StreamData& t = r.data("time");
  const StreamData& q = r.data("joint_positions.sawyer");
  const StreamData& tg = r.data("joint_targets.sawyer");
  const StreamData& err = r.data("tracking_error.sawyer");
  const StreamData& pose = r.data("link_poses");
  ASSERT_EQ(t.rows(), 250);
  ASSERT_EQ(q.rows(), 250);
  ASSERT_EQ(q.cols(), 7);
  EXPECT_EQ(r.stream(r.findStream("joint_positions.sawyer")).columns[0], "right_j0");
  EXPECT_EQ(r.stream(r.findStream("joint_velocities.sawyer")).units[0], "rad/s");
  EXPECT_THAT(r.stream(r.findStream("link_poses")).columns,
              ElementsAre("sawyer/right_hand.x", "sawyer/right_hand.y", "sawyer/right_hand.z", "sawyer/right_hand.qw",
                          "sawyer/right_hand.qx", "sawyer/right_hand.qy", "sawyer/right_hand.qz"));
  EXPECT_THAT(r.stream(r.findStream("contact_forces")).columns,
              ElementsAre("tool-person.fx", "tool-person.fy", "tool-person.fz", "tool-person.normal", "tool-person.count"));
  for (int i = 0; i < 250; ++i) {
    EXPECT_EQ(t(i, 0), t_ref[size_t(i)]);
    for (int j = 0; j < 7; ++j) {
      EXPECT_EQ(q(i, j), q_ref[size_t(i)][j]);
      EXPECT_EQ(tg(i, j), target_ref[size_t(i)][j]);
      EXPECT_EQ(err(i, j), target_ref[size_t(i)][j] - q_ref[size_t(i)][j]);
    }
    for (int k = 0; k < 3; ++k) EXPECT_EQ(pose(i, k), hand_ref[size_t(i)][k]);
    EXPECT_NEAR(Eigen::Vector4d(pose(i, 3), pose(i, 4), pose(i, 5), pose(i, 6)).norm(), 1.0, 1e-12);
    EXPECT_DOUBLE_EQ(r.data("reward")(i, 0), 2.0 * t_ref[size_t(i)]);
  }
  // the joint moved towards the new target, so the error shrank
  EXPECT_GT(std::abs(err(0, 0)), std::abs(err(249, 0)));
  // RMS over every joint sample, recomputed here
  double sq = 0;
  for (int i = 0; i < 250; ++i)
    for (int j = 0; j < 7; ++j) sq += err(i, j) * err(i, j);
  EXPECT_NEAR(rec.rmsTrackingError(), std::sqrt(sq / (250 * 7)), 1e-12);
  ASSERT_EQ(r.markers().size(), 1u);
  EXPECT_EQ(r.markers()[0].text, "halfway");
  EXPECT_DOUBLE_EQ(r.markers()[0].t, t_ref[100]);
  EXPECT_EQ(r.data("events").rows(), 1);
  EXPECT_EQ(r.data("events")(0, 1), 42.0);
}

TEST(SimRecorderTest, EveryNthStepAndChosenCategories) {
  TempDir tmp;
  Simulation sim(LoadScene(ResolveScenePath("bed_bathing")));
  SimRecorder rec(sim);
  SimRecorderOptions opt;
  opt.categories = {"time", "joint_positions"};
  opt.every_steps = 10;
  rec.create(tmp / "rec", RecordingInfo(), opt);
  rec.start();
  for (int i = 0; i < 100; ++i) sim.step();
  rec.close();
  Recording r = Recording::Open(tmp / "rec");
  EXPECT_EQ(r.streamCount(), 2);
  EXPECT_EQ(r.data("time").rows(), 10);
  EXPECT_NEAR(r.data("time")(0, 0), 0.010, 1e-12);
  EXPECT_DOUBLE_EQ(r.stream(0).rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(r.info().rates_hz.at("record"), 100.0);
}

TEST(SimRecorderTest, BadOptionsAreUserErrorsBeforeAnythingIsWritten) {
  TempDir tmp;
  Simulation sim(LoadScene(ResolveScenePath("bed_bathing")));
  SimRecorder rec(sim);
  SimRecorderOptions opt;
  opt.links = {"sawyer/no_link"};
  try {
    rec.create(tmp / "rec", RecordingInfo(), opt);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_STREQ(e.what(), "links: sawyer/no_link: no such robot link; write \"robot/link\", e.g. \"sawyer/tool_cloth\"");
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "rec"));
  opt.links.clear();
  opt.categories = {"torques"};
  EXPECT_THROW(rec.create(tmp / "rec", RecordingInfo(), opt), UserError);
  // a contact group the scene does not have would record zeros that read as "no contact"
  opt.categories.clear();
  opt.contact_pairs = {{"tool", "patient"}};
  try {
    rec.create(tmp / "rec", RecordingInfo(), opt);
    FAIL();
  } catch (const UserError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("contact_pairs: tool-patient: unknown contact group 'patient'; this scene has: ", 0),
              0u)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(tmp / "rec"));
}

}  // namespace
}  // namespace tb
