// TaskSession, the one runner's binding of a Task to a Simulation: the task's
// control() runs before and observe() after every step with the time since
// the session started, the length is the caller's or the task's, a task that
// ends by itself ends the run (or fails it past 2 x its length + 10 s), and a
// failure is the status.
#include "engine/runner/runner.h"

#include <gtest/gtest.h>

#include "engine/scene/scene.h"

namespace tb {
namespace {

// Counts calls; finishes after `finish_after` controls; may fail at attach.
struct CountingTask : Task {
  int controls = 0, observes = 0, finish_after = -1;
  double first_t = -1, last_t = -1, length = 0.05;
  bool ends = false;
  std::string why;
  void attach(Simulation&) override {}
  void control(Simulation&, double t) override {
    if (first_t < 0) first_t = t;
    last_t = t;
    ++controls;
  }
  void observe(const Simulation&) override { ++observes; }
  double duration() const override { return length; }
  bool endsByItself() const override { return ends; }
  bool finished() const override { return finish_after >= 0 && controls >= finish_after; }
  std::string failure() const override { return why; }
};

Simulation MakeSim() { return Simulation(LoadScene(ResolveScenePath("zeno_ami"))); }

TEST(TaskSession, RunsTheTaskForItsLengthWithTimesFromTheStart) {
  Simulation sim = MakeSim();
  for (int i = 0; i < 7; ++i) sim.step();  // the session starts later than the simulation
  auto owned = std::make_unique<CountingTask>();
  CountingTask* task = owned.get();
  TaskSession session(sim, std::move(owned));
  EXPECT_EQ(session.stepsWanted(), 50);  // 0.05 s at 1 ms
  EXPECT_EQ(session.runToEnd(), 50);
  EXPECT_TRUE(session.done());
  EXPECT_EQ(task->controls, 50);
  EXPECT_EQ(task->observes, 50);
  EXPECT_NEAR(task->first_t, 0.0, 1e-12);
  EXPECT_NEAR(task->last_t, 0.049, 1e-12);
  EXPECT_EQ(session.status().status, RunStatus::kOk);
  EXPECT_DOUBLE_EQ(session.progress(), 1.0);
  session.finish();
  sim.step();  // detached: no more calls
  EXPECT_EQ(task->controls, 50);
}

TEST(TaskSession, ATaskThatEndsByItselfEndsTheRunOrFailsPastItsBudget) {
  Simulation sim = MakeSim();
  auto a = std::make_unique<CountingTask>();
  a->ends = true;
  a->finish_after = 30;
  TaskSession early(sim, std::move(a));
  EXPECT_EQ(early.stepsWanted(), std::llround((2 * 0.05 + 10) / 0.001));
  EXPECT_EQ(early.runToEnd(), 30);
  EXPECT_EQ(early.status().status, RunStatus::kOk);
  early.finish();

  auto b = std::make_unique<CountingTask>();
  b->ends = true;
  b->length = 0.001;  // never finishes: stopped at 2 x 0.001 + 10 s
  TaskSession never(sim, std::move(b));
  never.runToEnd();
  EXPECT_EQ(never.stepsDone(), never.stepsWanted());
  EXPECT_EQ(never.status().status, RunStatus::kTimedOut);
  EXPECT_EQ(never.status().text(), "failed: did not finish within the time budget");
}

TEST(TaskSession, AFailureEndsTheRunWithItsReason) {
  Simulation sim = MakeSim();
  auto owned = std::make_unique<CountingTask>();
  CountingTask* task = owned.get();
  TaskSession session(sim, std::move(owned), {}, 1.0);
  for (int i = 0; i < 10; ++i) sim.step();
  task->why = "cannot reach the goal";
  EXPECT_TRUE(session.done());
  EXPECT_EQ(session.runToEnd(), 0);
  EXPECT_EQ(session.status().status, RunStatus::kFailed);
  EXPECT_EQ(session.status().why, "cannot reach the goal");
  EXPECT_EQ(session.status().text(), "failed: cannot reach the goal");
}

}  // namespace
}  // namespace tb
