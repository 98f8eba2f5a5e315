// The work of `teachbench replay SCRIPT... --out OUT` (and of the Python API's
// teachbench.replay): refuse run folders that exist, run one run in this
// process or several in worker processes (`teachbench replay-one`), gather
// their results into a SweepSummary and write OUT/summary.json.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/sweep_summary.h"

namespace tb {

struct ReplaySweepOptions {
  std::string out;                 // OUT: each run writes OUT/<script>-<sweep index>
  int jobs = 0;                    // worker processes (0: the cores)
  bool overwrite = false;          // replace run folders that exist (else refused before anything runs)
  bool write_summary = true;       // OUT/summary.json at the end
  // The teachbench executable whose `replay-one` runs a sweep point (more than one run).
  std::string worker_exe;
  std::vector<std::string> worker_args;  // appended to every worker's command line (--render ...)
  // One run in this process (a single run); default RunReplay(script, out, {progress, cancel}).
  std::function<ReplayResult(const ReplayScript& script, const std::string& out,
                             const std::function<void(double)>& progress)>
      run_in_process;
  std::function<void(int run, double fraction)> progress;  // fraction of a run done
  std::function<void(int run)> on_done;                    // a run ended
  // Stops the sweep: the run in this process is cancelled, workers are
  // killed (SIGTERM) and their unfinished folders removed; no summary is
  // written and the summary returned says cancelled().
  const std::atomic<bool>* cancel = nullptr;
};

struct ReplaySweepResult {
  SweepSummary summary;
  bool cancelled = false;
};

// Throws UserError for a run folder that exists without `overwrite`, for
// bad scripts (a single run) and when there are no runs.
ReplaySweepResult RunReplaySweep(const std::vector<ReplayScript>& runs, const ReplaySweepOptions& options);

}  // namespace tb
