// The body of a panel's "Run to end" background job.
#pragma once

#include <mutex>

#include "engine/runner/job.h"
#include "engine/runner/runner.h"

namespace tb {

// Steps `session` to its end in slices of 100 steps, each under
// `simulation_mutex` (the workbench's: the view keeps drawing between
// slices), reporting progress after each slice, until the session is done
// (finished, failed or diverged) or the job is cancelled.
inline void StepSessionToEnd(TaskSession& session, std::mutex& simulation_mutex, Job::Context& ctx) {
  bool done = false;
  while (!done && !ctx.cancelled()) {
    std::lock_guard<std::mutex> lock(simulation_mutex);
    for (int i = 0; i < 100 && !(done = session.done()); ++i)
      if (session.simulation().step() == StepStatus::kDiverged) break;
    ctx.progress(session.progress());
  }
}

}  // namespace tb
