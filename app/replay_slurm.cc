#include "app/replay_slurm.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/runner/slurm.h"
#include "engine/runner/sweep_summary.h"
#include "engine/runner/worker_pool.h"

namespace tb {

namespace fs = std::filesystem;

std::string SelfExe() {
  char buf[4096];
  ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the teachbench executable (/proc/self/exe)");
  buf[n] = 0;
  return buf;
}

namespace {

// The first executable `name` in $PATH, or "".
std::string FindOnPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::string p = path ? path : "";
  size_t start = 0;
  while (start <= p.size()) {
    size_t colon = p.find(':', start);
    std::string dir = p.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
    if (dir.empty()) dir = ".";
    fs::path full = fs::path(dir) / name;
    std::error_code ec;
    if (fs::is_regular_file(full, ec) && ::access(full.c_str(), X_OK) == 0) return full.string();
    if (colon == std::string::npos) break;
    start = colon + 1;
  }
  return "";
}

std::string Trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

struct SbatchOutcome {
  int exit_code = -1;
  std::string job_id;  // "" when sbatch printed none
  std::string message;  // sbatch's stderr (or stdout), trimmed
};

// Runs `sbatch --parsable ARGS...`.
SbatchOutcome Sbatch(const std::string& sbatch, const std::vector<std::string>& args) {
  WorkerJob job;
  job.argv = {sbatch, "--parsable"};
  job.argv.insert(job.argv.end(), args.begin(), args.end());
  WorkerOutcome o = RunWorkerProcesses({job}, 1, {}, {})[0];
  SbatchOutcome r;
  r.exit_code = o.exit_code;
  r.message = Trimmed(o.err);
  if (r.message.empty()) r.message = Trimmed(o.out);
  try {
    r.job_id = ParseSbatchJobId(o.out);
  } catch (const std::exception&) {
  }
  return r;
}

int PrintSweep(const SweepSummary& s) {
  std::fputs(FormatReplayTable(s).c_str(), stdout);
  std::fflush(stdout);
  for (const SweepEntry& e : s.runs)
    if (!e.has_result)
      std::fprintf(stderr, "teachbench: error: %s: failed (exit %d): %s\n", e.planned.run.c_str(), e.exit_code,
                   e.error.c_str());
  return s.exitCode();
}

}  // namespace

int SubmitSlurmSweep(const std::vector<ReplayScript>& runs, const SlurmSubmitOptions& opt) {
  const std::string sbatch = FindOnPath("sbatch");
  if (sbatch.empty())
    ThrowUserError("--slurm", "", "sbatch not found on PATH; run this on a Slurm login node, or drop --slurm to run here");
  SlurmOptions so;
  so.exe = SelfExe();
  so.workdir = fs::current_path().string();
  so.out = opt.out;
  so.partition = opt.partition;
  so.time = opt.time;
  so.max_running = opt.max_running;
  so.extra_args = opt.extra_args;
  CheckSlurmOptions(so);
  const fs::path dir = SlurmDir(opt.out);
  std::error_code ec;
  if (fs::exists(dir, ec))
    ThrowUserError(dir.string(), "", "already holds a submitted sweep; choose another --out or remove it");
  fs::create_directories(dir / "logs", ec);
  if (ec) ThrowUserError(dir.string(), "", "cannot create the folder: " + ec.message());

  fs::remove(SweepSummaryPath(opt.out), ec);  // an earlier sweep's, stale from now on
  const std::vector<SweepRun> plan = SweepRuns(runs);
  WriteFileAtomic((dir / "runs.json").string(), SweepPlanToJson(plan));
  const std::string array_script = (dir / "replay.sbatch").string();
  const std::string collect_script = (dir / "collect.sbatch").string();
  WriteFileAtomic(array_script, SlurmArrayScript(plan, so));
  WriteFileAtomic(collect_script, SlurmCollectScript(plan, so));

  const SbatchOutcome array = Sbatch(sbatch, {array_script});
  if (array.exit_code != 0 || array.job_id.empty()) {
    std::fprintf(stderr, "teachbench: error: sbatch failed on %s (exit %d): %s\n", array_script.c_str(),
                 array.exit_code, array.message.c_str());
    return 1;
  }
  FILE* info = opt.wait ? stderr : stdout;  // with --wait, stdout is the table as in a local run
  std::fprintf(info, "slurm: array job %s submitted (%zu tasks): %s\n", array.job_id.c_str(), plan.size(),
               array_script.c_str());
  nlohmann::json jobs = {{"format", "teachbench-slurm-jobs"}, {"version", 1}, {"array_job", array.job_id}};
  WriteFileAtomic((dir / "jobs.json").string(), jobs.dump(2) + "\n");
  if (opt.wait) std::fprintf(info, "slurm: waiting for the collect job (it starts when the array ended)...\n");
  std::fflush(info);

  // --wait: sbatch returns when the collect job ended, with its exit code
  std::vector<std::string> args = {"--dependency=afterany:" + array.job_id};
  if (opt.wait) args.push_back("--wait");
  args.push_back(collect_script);
  const SbatchOutcome collect = Sbatch(sbatch, args);
  if (collect.job_id.empty()) {
    std::fprintf(stderr,
                 "teachbench: error: sbatch failed on %s (exit %d): %s; the array job %s runs on: run "
                 "`teachbench replay-collect %s` after it ends\n",
                 collect_script.c_str(), collect.exit_code, collect.message.c_str(), array.job_id.c_str(),
                 opt.out.c_str());
    return 1;
  }
  jobs["collect_job"] = collect.job_id;
  WriteFileAtomic((dir / "jobs.json").string(), jobs.dump(2) + "\n");
  if (!opt.wait) {
    std::fprintf(info, "slurm: collect job %s submitted (runs after the array): writes %s, table in %s\n",
                 collect.job_id.c_str(), SweepSummaryPath(opt.out).c_str(), (dir / "collect.out").string().c_str());
    return 0;
  }
  const std::string summary_path = SweepSummaryPath(opt.out);
  if (!tb::Exists(summary_path)) {
    std::fprintf(stderr, "teachbench: error: the collect job wrote no %s; see %s\n", summary_path.c_str(),
                 (dir / "collect.out").string().c_str());
    return 1;
  }
  return PrintSweep(SweepSummaryFromJson(ReadFile(summary_path), summary_path));
}

void RegisterReplayCollectCommand(CLI::App& app, CommandRegistry& reg) {
  auto dir = std::make_shared<std::string>();
  auto* sub = app.add_subcommand("replay-collect",
                                 "Gather a sweep's runs (a Slurm array's) into DIR/summary.json and print the table");
  sub->add_option("DIR", *dir, "The sweep's --out folder")->required();
  reg.add(sub, [dir] {
    SweepSummary s = CollectSweep(*dir);
    WriteSweepSummary(s);
    return PrintSweep(s);
  });
}

}  // namespace tb
