// `teachbench replay --slurm` and `teachbench replay-collect`: submits a sweep
// as a Slurm job array plus a dependent collect job (the script text comes from
// engine/runner/slurm.h), and gathers a finished sweep into OUT/summary.json.
#pragma once

#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "app/command.h"
#include "engine/runner/script.h"

namespace tb {

struct SlurmSubmitOptions {
  std::string out;
  std::string partition, time;
  int max_running = 0;  // --jobs with --slurm: array tasks at once (0: no limit)
  bool wait = false;    // block until the collect job ends, then print the table
  std::vector<std::string> extra_args;  // for every replay-one (rendering options)
};

// Writes OUT/slurm/{runs.json, replay.sbatch, collect.sbatch}, submits both
// with sbatch --parsable and prints the job ids. Returns the exit code (with
// wait: the sweep's). Throws UserError when sbatch is not on PATH or OUT
// already holds a submitted sweep.
int SubmitSlurmSweep(const std::vector<ReplayScript>& runs, const SlurmSubmitOptions& options);

// Adds `teachbench replay-collect DIR`.
void RegisterReplayCollectCommand(CLI::App& app, CommandRegistry& reg);

// The running teachbench executable (/proc/self/exe).
std::string SelfExe();

}  // namespace tb
