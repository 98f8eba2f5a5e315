// Job: the work runs on another thread, reports progress, stops when
// cancelled, and an exception reaches the caller as error().
#include "engine/runner/job.h"

#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace tb {
namespace {

TEST(Job, RunsOnAnotherThreadAndReportsProgress) {
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<bool> other_thread{false};
  Job job("sum", [&](Job::Context& ctx) {
    other_thread = std::this_thread::get_id() != caller;
    for (int i = 1; i <= 4; ++i) ctx.progress(i / 4.0, "step " + std::to_string(i));
  });
  job.wait();
  EXPECT_TRUE(job.done());
  EXPECT_TRUE(other_thread);
  EXPECT_DOUBLE_EQ(job.progress(), 1.0);
  EXPECT_EQ(job.status(), "step 4");
  EXPECT_EQ(job.error(), "");
}

TEST(Job, CancelStopsTheWorkAtItsNextCheck) {
  std::atomic<bool> started{false};
  std::atomic<long> loops{0};
  Job job("spin", [&](Job::Context& ctx) {
    started = true;
    while (!ctx.cancelled()) ++loops;
  });
  while (!started) std::this_thread::yield();
  EXPECT_FALSE(job.done());  // it would spin forever without the cancel
  job.cancel();
  job.wait();
  EXPECT_TRUE(job.done());
  EXPECT_TRUE(job.cancelRequested());
}

TEST(Job, AnExceptionBecomesTheError) {
  Job job("bad", [](Job::Context&) { throw std::runtime_error("out of range"); });
  job.wait();
  EXPECT_TRUE(job.done());
  EXPECT_EQ(job.error(), "out of range");
}

TEST(Job, DestructorCancelsAndJoins) {
  std::atomic<bool> finished{false};
  {
    Job job("spin", [&](Job::Context& ctx) {
      while (!ctx.cancelled()) std::this_thread::yield();
      finished = true;
    });
  }
  EXPECT_TRUE(finished);
}

}  // namespace
}  // namespace tb
