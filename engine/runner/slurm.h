// Sweeps on a Slurm cluster, as text and files only (the app runs sbatch): the
// array script (one task per run, each `teachbench replay-one`), the dependent
// collect script (`teachbench replay-collect OUT`), the plan of runs they
// share, and collecting the runs' summaries into OUT/summary.json.
//
// Layout under OUT: OUT/<run>/ (each run, as a local sweep writes it),
// OUT/slurm/{runs.json, replay.sbatch, collect.sbatch, collect.out},
// OUT/slurm/logs/task-<i>.out (the task's stdout and stderr) and
// task-<i>.exit (its exit status, written by the array script).
#pragma once

#include <string>
#include <vector>

#include "engine/runner/sweep_summary.h"

namespace tb {

inline constexpr int kSweepPlanVersion = 1;

struct SlurmOptions {
  std::string exe;        // absolute path of the teachbench executable
  std::string workdir;    // the jobs' working folder (#SBATCH --chdir), absolute
  std::string out;        // the sweep's output folder, as given (relative to workdir)
  std::string partition;  // "" = the cluster's default
  std::string time;       // "" = the partition's default; else a Slurm time ("30", "1:00:00", "2-0")
  std::string job_name;   // "" = "tb-<first script's name>"
  int max_running = 0;    // > 0: at most this many array tasks at once (--array=0-N%K)
  std::vector<std::string> extra_args;  // passed to every replay-one (e.g. --render ...)
};

// Throws UserError naming the option for values sbatch would misread: a
// partition or time of the wrong form, or paths with whitespace, quotes or '%'
// (the #SBATCH lines cannot quote them).
void CheckSlurmOptions(const SlurmOptions& options);

// Single-quoted for bash: a'b -> 'a'\''b'.
std::string ShellQuote(const std::string& s);

// OUT/slurm, and the files in it.
std::string SlurmDir(const std::string& out);

// The plan file (OUT/slurm/runs.json): the runs in array-task order.
std::string SweepPlanToJson(const std::vector<SweepRun>& runs);
std::vector<SweepRun> SweepPlanFromJson(const std::string& text, const std::string& file);  // UserError

// The sbatch script of the array: task i runs runs[i] with
// `EXE replay-one SCRIPT --index I --out OUT --quiet`, then writes its exit
// status to OUT/slurm/logs/task-<i>.exit.
std::string SlurmArrayScript(const std::vector<SweepRun>& runs, const SlurmOptions& options);
// The sbatch script of the collect job: `EXE replay-collect OUT`.
std::string SlurmCollectScript(const std::vector<SweepRun>& runs, const SlurmOptions& options);

// The job id in `sbatch --parsable` output ("123" or "123;cluster").
// Throws std::runtime_error when there is none.
std::string ParseSbatchJobId(const std::string& sbatch_stdout);

// Gathers a sweep in `out`: the runs of OUT/slurm/runs.json (or, without a
// plan, every OUT/*/summary.json of a replay run, ordered by script and sweep
// index), each run's summary.json, and for a run without one its task's exit
// status and last log line. Throws UserError when `out` holds no sweep.
SweepSummary CollectSweep(const std::string& out);

}  // namespace tb
