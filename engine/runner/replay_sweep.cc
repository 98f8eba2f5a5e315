#include "engine/runner/replay_sweep.h"

#include <algorithm>
#include <filesystem>
#include <thread>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/runner/run_claim.h"
#include "engine/runner/worker_pool.h"

namespace tb {

ReplaySweepResult RunReplaySweep(const std::vector<ReplayScript>& runs, const ReplaySweepOptions& o) {
  namespace fs = std::filesystem;
  if (runs.empty()) ThrowUserError("replay", "SCRIPT", "the scripts hold no runs");
  const std::vector<SweepRun> plan = SweepRuns(runs);
  CheckDistinctRunFolders(plan, o.out);  // two runs into one folder: one would be lost
  // A run folder that exists holds an earlier run (and maybe the user's own
  // files): refused before anything runs, unless `overwrite` says to replace it.
  if (!o.overwrite) {
    for (const SweepRun& r : plan) {
      const fs::path dir = fs::path(o.out) / r.run;
      if (Exists(dir.string()))
        ThrowUserError(dir.string(), "", "exists (an earlier run); pass --overwrite to replace it, or another --out");
    }
  }
  ReplaySweepResult result;
  SweepSummary& summary = result.summary;
  summary.out = o.out;
  auto cancelled = [&o] { return o.cancel && o.cancel->load(std::memory_order_relaxed); };
  if (runs.size() == 1) {
    SweepEntry e;
    e.planned = plan[0];
    auto progress = [&o](double f) {
      if (o.progress) o.progress(0, f);
    };
    if (o.run_in_process) {
      e.result = o.run_in_process(runs[0], o.out, progress);
    } else {
      ReplayRunOptions ro;
      ro.progress = progress;
      ro.cancel = o.cancel;
      e.result = RunReplay(runs[0], o.out, ro);
    }
    e.has_result = true;
    e.exit_code = e.result.diverged || !e.result.status.ok() ? 1 : 0;
    if (e.result.status.status == RunStatus::kCancelled && cancelled()) result.cancelled = true;
    summary.runs.push_back(std::move(e));
    if (o.on_done) o.on_done(0);
  } else {
    if (o.worker_exe.empty()) ThrowUserError("replay", "", "several runs need the teachbench executable for their workers");
    const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
    const int jobs = std::min(int(runs.size()), o.jobs > 0 ? o.jobs : cores);
    std::vector<WorkerJob> list;
    for (const ReplayScript& s : runs) {
      WorkerJob j;
      j.argv = {o.worker_exe, "replay-one", s.file, "--index", std::to_string(s.sweep_index), "--out", o.out, "--progress"};
      j.argv.insert(j.argv.end(), o.worker_args.begin(), o.worker_args.end());
      list.push_back(std::move(j));
    }
    std::vector<WorkerOutcome> outs = RunWorkerProcesses(
        list, jobs,
        [&o](int job, double f) {
          if (o.progress) o.progress(job, f);
        },
        [&o](int job, const WorkerOutcome&) {
          if (o.on_done) o.on_done(job);
        },
        o.cancel);
    if (cancelled()) {
      // a killed worker leaves its "<run>.tmp-<pid>" folder and its claim
      // "<run>.lock" (runner.cc): nothing of it may look like a run
      for (size_t i = 0; i < outs.size(); ++i) {
        if (outs[i].pid <= 0 || !outs[i].killed) continue;
        const std::string dir = ReplayRunDir(runs[i], o.out), pid = std::to_string(outs[i].pid);
        std::error_code ec;
        fs::remove_all(dir + ".tmp-" + pid, ec);
        if (RunLockNames(dir + ".lock", outs[i].pid)) fs::remove(dir + ".lock", ec);
      }
      result.cancelled = true;
    }
    for (size_t i = 0; i < outs.size(); ++i) {
      const WorkerOutcome& w = outs[i];
      SweepEntry e;
      e.planned = plan[i];
      e.exit_code = w.exit_code;
      size_t pos = w.out.rfind("result ");
      if (w.exit_code <= 1 && pos != std::string::npos) {
        try {
          e.result = ReplayResultFromJson(w.out.substr(pos + 7));
          e.has_result = true;
        } catch (const std::exception&) {
        }
      }
      if (!e.has_result) {
        e.error = w.killed ? "cancelled" : w.err;
        while (!e.error.empty() && e.error.back() == '\n') e.error.pop_back();
      }
      summary.runs.push_back(std::move(e));
    }
  }
  if (o.write_summary && !result.cancelled) WriteSweepSummary(summary);  // OUT/summary.json, as replay-collect writes it
  return result;
}

}  // namespace tb
