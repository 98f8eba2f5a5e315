// The outcome of a sweep (every run of one `teachbench replay`): per run the
// result from its summary.json or why there is none, written as one versioned
// OUT/summary.json and printed as the table `replay` shows. A local sweep and
// a Slurm array (`replay-collect`) write the same layout.
#pragma once

#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"

namespace tb {

inline constexpr int kSweepSummaryVersion = 1;

// One planned run: its folder name under OUT, the script and its sweep point.
struct SweepRun {
  std::string run;      // "joint_replay-0"
  std::string script;   // the script file, as given
  int sweep_index = 0;
};

std::vector<SweepRun> SweepRuns(const std::vector<ReplayScript>& runs);
// Throws UserError naming OUT/<run> when two planned runs would write that one
// folder (two scripts of one file name in different folders, or one script
// given twice): the second would replace the first's run.
void CheckDistinctRunFolders(const std::vector<SweepRun>& plan, const std::string& out);

// A planned run and what became of it.
struct SweepEntry {
  SweepRun planned;
  bool has_result = false;
  ReplayResult result;  // valid when has_result
  int exit_code = 0;    // the worker's or array task's exit status; -1 unknown
  std::string error;    // why there is no result (the worker's last error line)
};

struct SweepSummary {
  std::string out;  // the sweep's output folder
  std::vector<SweepEntry> runs;

  int okCount() const;  // runs with a result whose status is "ok"
  // 0: every run ok; 2: a run without result failed on bad input (exit 2);
  // 1: otherwise (a run diverged, failed or crashed).
  int exitCode() const;
};

// Pretty JSON: {"format": "teachbench-sweep-summary", "version": 1, "out", "count",
// "ok", "failed", "runs": [the run's summary.json object + "has_result": true, "exit_code" | {"run",
// "script", "sweep_index", "status": "failed", "exit_code", "error"}]}.
std::string SweepSummaryToJson(const SweepSummary& summary);
// Throws UserError naming `file` for text that is not such a summary.
SweepSummary SweepSummaryFromJson(const std::string& text, const std::string& file);
// Writes OUT/summary.json atomically (OUT = summary.out, created if missing).
void WriteSweepSummary(const SweepSummary& summary);
std::string SweepSummaryPath(const std::string& out);

// The table `teachbench replay` prints: a header, one row per run with a
// result, then one line "RUN: failed (exit N): ERROR" per run without.
std::string FormatReplayTable(const SweepSummary& summary);

}  // namespace tb
