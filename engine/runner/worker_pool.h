// Runs independent jobs in child processes (posix_spawn), at most `jobs` at a
// time, and collects what each prints. A worker reports progress by writing
// lines "progress 0.42" to stdout; every other stdout line is kept. Used by
// `teachbench replay` to run scripts and sweep points on the local cores.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace tb {

struct WorkerJob {
  std::vector<std::string> argv;  // argv[0] is the executable path
};

struct WorkerOutcome {
  int exit_code = -1;  // the child's exit status, or 128 + signal when killed
  std::string out;     // stdout without the progress lines
  std::string err;     // stderr
  int pid = -1;        // the child's process id (-1: never started)
  bool killed = false; // stopped by `cancel` before it ended
};

// Starts the jobs in order, keeps up to `jobs` (>= 1) running, and returns one
// outcome per job. on_progress(job, fraction) and on_done(job, outcome) are
// called from this thread as lines and exits arrive. `cancel` (may be null),
// checked every 50 ms: the running children get SIGTERM and are reaped
// (killed), the jobs not started are left (exit_code -1). Throws
// std::runtime_error when a process cannot be started.
std::vector<WorkerOutcome> RunWorkerProcesses(const std::vector<WorkerJob>& jobs_list, int jobs,
                                              const std::function<void(int, double)>& on_progress,
                                              const std::function<void(int, const WorkerOutcome&)>& on_done,
                                              const std::atomic<bool>* cancel = nullptr);

}  // namespace tb
