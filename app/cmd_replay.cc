// `teachbench replay SCRIPT... --out DIR [--jobs N] [--render] [--quiet] [--index I]`:
// headless scripted replays (docs/replay.md). One run executes in this process;
// several scripts or sweep points run in worker processes (the hidden
// `teachbench replay-one SCRIPT --index I --out DIR` subcommand), each into
// its own DIR/<script>-<sweep index>; DIR/summary.json gathers them. With
// --slurm the same replay-one runs as the tasks of a Slurm job array
// (app/replay_slurm.cc).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/cli_util.h"
#include "app/command.h"
#include "app/replay_slurm.h"
#include "engine/core/error.h"
#include "engine/runner/replay_sweep.h"
#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/sweep_summary.h"
#include "engine/runner/worker_pool.h"
#include "ui/video_writer.h"
#include "engine/core/atomic_file.h"

namespace tb {

namespace {

namespace fs = std::filesystem;

struct RenderOpt {
  bool render = false;
  int width = 640, height = 360;
  double fps = 30;
  std::string camera = "scene";
};

// The progress bar on stderr: "[#########.......]  2/3 runs  67%". On a
// terminal it redraws in place; otherwise (a log file, a pipe) it prints one
// line per finished run, so a sweep's log holds a line per run, not every redraw.
class ProgressBar {
 public:
  ProgressBar(int runs, bool quiet)
      : fraction_(size_t(runs), 0.0), quiet_(quiet), tty_(::isatty(STDERR_FILENO) == 1) {}
  void set(int run, double f) {
    fraction_[size_t(run)] = std::clamp(f, 0.0, 1.0);
    if (tty_) draw(false);
  }
  void done(int run) {
    fraction_[size_t(run)] = 1.0;
    ++finished_;
    draw(true);
  }
  void end() {
    if (!quiet_ && drawn_ && tty_) std::fprintf(stderr, "\n");
  }

 private:
  void draw(bool force) {
    if (quiet_) return;
    double sum = 0;
    for (double f : fraction_) sum += f;
    const double total = sum / double(fraction_.size());
    const int percent = int(total * 100.0);
    auto now = std::chrono::steady_clock::now();
    if (!force && percent == last_percent_) return;
    if (!force && now - last_draw_ < std::chrono::milliseconds(100)) return;
    last_draw_ = now;
    last_percent_ = percent;
    constexpr int kWidth = 30;
    char bar[kWidth + 1];
    const int filled = int(total * kWidth);
    for (int i = 0; i < kWidth; ++i) bar[i] = i < filled ? '#' : '.';
    bar[kWidth] = 0;
    std::fprintf(stderr, tty_ ? "\r[%s] %d/%zu runs %3d%%" : "[%s] %d/%zu runs %3d%%\n", bar, finished_,
                 fraction_.size(), percent);
    std::fflush(stderr);
    drawn_ = true;
  }
  std::vector<double> fraction_;
  bool quiet_;
  bool tty_;  // stderr is a terminal: redraw in place
  int finished_ = 0, last_percent_ = -1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point last_draw_{};
};

// One run in this process (rendering frames when asked).
ReplayResult RunInProcess(const ReplayScript& s, const std::string& out, const RenderOpt& ro,
                          const std::function<void(double)>& progress) {
  ReplayRunOptions opt;
  opt.progress = progress;
  std::unique_ptr<VideoWriter> video;
  if (ro.render) {
    const std::string tmp = ReplayTmpDir(s, out);
    opt.on_step_every = std::max<int64_t>(1, std::llround(1.0 / (ro.fps * s.timestep)));
    VideoWriterOptions vo;
    vo.width = ro.width;
    vo.height = ro.height;
    vo.fps = ro.fps;
    vo.camera = ro.camera;
    opt.on_step = [&video, tmp, vo](const Simulation& sim, int64_t) {
      if (!video) video = std::make_unique<VideoWriter>(tmp, vo);
      video->addFrame(sim);
    };
    opt.before_commit = [&video] {
      if (video && !video->close())
        std::fprintf(stderr, "teachbench: warning: ffmpeg failed; the PNG frames are kept\n");
    };
  }
  return RunReplay(s, out, opt);
}

}  // namespace

void RegisterReplayCommand(CLI::App& app, CommandRegistry& reg) {
  struct Opt {
    std::vector<std::string> scripts;
    std::string out;
    int jobs = 0;
    int index = -1;
    bool quiet = false;
    bool progress_lines = false;
    RenderOpt render;
    bool slurm = false, wait = false;
    bool overwrite = false;
    std::string partition, time;
    std::string stepper = "auto";
  };
  auto o = std::make_shared<Opt>();
  auto add_render = [o](CLI::App* sub) {
    sub->add_flag("--render", o->render.render, "Also write PNG frames (RUN/frames) and RUN/video.mp4 via ffmpeg");
    sub->add_option("--width", o->render.width, "Frame width in pixels")->capture_default_str();
    sub->add_option("--height", o->render.height, "Frame height in pixels")->capture_default_str();
    sub->add_option("--fps", o->render.fps, "Frames per simulated second")->capture_default_str();
    sub->add_option("--camera", o->render.camera, "Preset (scene, iso, front, side, top) or yaw,pitch,distance")
        ->capture_default_str();
  };
  auto add_stepper = [o](CLI::App* sub) {
    sub->add_option("--stepper", o->stepper,
                    "auto (the script's \"stepper\", else the scene's) | joint_space (exit 2 with the reason when a "
                    "scene cannot) | ode: replaces every script's")
        ->capture_default_str();
  };
  // --stepper onto every run (kAuto leaves the scripts' own)
  auto apply_stepper = [o](std::vector<ReplayScript>& runs) {
    const Stepper st = ParseStepperOption(o->stepper);
    if (st != Stepper::kAuto)
      for (ReplayScript& s : runs) s.stepper = st;
  };
  auto check_render = [o] {
    if (!o->render.render) return;
    CheckSize(o->render.width, o->render.height);
    if (!(o->render.fps > 0) || o->render.fps > 1000) ThrowUserError("--fps", "", "must be in (0, 1000]");
  };

  auto* sub = app.add_subcommand("replay", "Run replay scripts headless (parallel worker processes for several runs)");
  sub->add_option("SCRIPT", o->scripts, "Replay script files (versioned JSON)")->required();
  sub->add_option("--out", o->out, "Output folder; each run writes OUT/<script>-<sweep index>")->required();
  sub->add_option("--jobs,-j", o->jobs, "Worker processes (default: the number of cores)");
  CLI::Option* index_opt = sub->add_option(
      "--index", o->index, "Run only run I of all scripts' runs in order, 0-based (e.g. --index $SLURM_ARRAY_TASK_ID)");
  sub->add_flag("--quiet,-q", o->quiet, "No progress bar");
  sub->add_flag("--overwrite", o->overwrite, "Replace runs that already exist in --out (else they are refused)");
  sub->add_flag("--slurm", o->slurm,
                "Submit the runs as a Slurm job array (sbatch) and a dependent job that writes OUT/summary.json");
  sub->add_option("--partition", o->partition, "With --slurm: the partition (default: the cluster's)");
  sub->add_option("--time", o->time, "With --slurm: each task's time limit (e.g. 30, 1:00:00, 2-0)");
  sub->add_flag("--wait", o->wait, "With --slurm: wait until the sweep ended and print its table");
  add_render(sub);
  add_stepper(sub);
  RegisterReplayCollectCommand(app, reg);
  reg.add(sub, [o, check_render, apply_stepper, index_opt] {
    check_render();
    std::vector<ReplayScript> runs;
    for (const std::string& path : o->scripts)
      for (ReplayScript& s : LoadReplayScript(path)) runs.push_back(std::move(s));
    apply_stepper(runs);
    CheckDistinctRunFolders(SweepRuns(runs), o->out);  // two runs into one folder: one would be lost
    if (index_opt->count() > 0) {
      // -1 is not "all runs" (that is no --index): a negative or too large index is refused
      if (o->index < 0 || o->index >= int(runs.size()))
        ThrowUserError("--index", "", std::to_string(o->index) + " is out of range; the scripts have " +
                                          std::to_string(runs.size()) + " runs, numbered 0.." +
                                          std::to_string(runs.size() - 1) + " (leave --index out to run them all)");
      ReplayScript one = runs[size_t(o->index)];
      runs = {one};
    }
    if (o->jobs < 0) ThrowUserError("--jobs", "", "must be >= 1");
    if (!o->slurm && (o->wait || !o->partition.empty() || !o->time.empty()))
      ThrowUserError(o->wait ? "--wait" : !o->partition.empty() ? "--partition" : "--time", "", "needs --slurm");
    if (o->slurm) {
      if (index_opt->count() > 0) ThrowUserError("--index", "", "cannot be used with --slurm (the array runs every run)");
      SlurmSubmitOptions so;
      so.out = o->out;
      so.partition = o->partition;
      so.time = o->time;
      so.max_running = o->jobs;
      so.wait = o->wait;
      if (o->render.render)
        so.extra_args = {"--render", "--width", std::to_string(o->render.width), "--height",
                         std::to_string(o->render.height), "--fps", std::to_string(o->render.fps), "--camera",
                         o->render.camera};
      if (o->stepper != "auto") {
        so.extra_args.push_back("--stepper");
        so.extra_args.push_back(o->stepper);
      }
      return SubmitSlurmSweep(runs, so);
    }
    // (a Slurm sweep checks its own folder)
    ProgressBar bar(int(runs.size()), o->quiet);
    ReplaySweepOptions so;
    so.out = o->out;
    so.jobs = o->jobs;
    so.overwrite = o->overwrite;
    so.write_summary = index_opt->count() == 0;  // OUT/summary.json, as replay-collect writes it
    so.worker_exe = SelfExe();
    if (o->render.render)
      so.worker_args = {"--render", "--width", std::to_string(o->render.width), "--height",
                        std::to_string(o->render.height), "--fps", std::to_string(o->render.fps), "--camera",
                        o->render.camera};
    if (o->stepper != "auto") {  // (the scripts' own stepper otherwise)
      so.worker_args.push_back("--stepper");
      so.worker_args.push_back(o->stepper);
    }
    const RenderOpt render = o->render;
    so.run_in_process = [render](const ReplayScript& s, const std::string& out,
                                 const std::function<void(double)>& progress) {
      ReplayResult r = RunInProcess(s, out, render, progress);
      SayStepperNote(r.stepper_note);
      return r;
    };
    so.progress = [&bar](int run, double f) { bar.set(run, f); };
    so.on_done = [&bar](int run) { bar.done(run); };
    const SweepSummary summary = RunReplaySweep(runs, so).summary;
    bar.end();
    std::fputs(FormatReplayTable(summary).c_str(), stdout);
    for (const SweepEntry& e : summary.runs)
      if (!e.has_result)
        std::fprintf(stderr, "teachbench: error: %s: failed (exit %d): %s\n", e.planned.run.c_str(), e.exit_code,
                     e.error.c_str());
    return summary.exitCode();
  });

  // hidden: one run in this process, for worker processes and array jobs
  auto* one = app.add_subcommand("replay-one", "Run one run of a replay script (worker / array-job entry point)");
  one->group("");
  one->add_option("SCRIPT", o->scripts, "Replay script file")->required();
  one->add_option("--out", o->out, "Output folder; the run writes OUT/<script>-<sweep index>")->required();
  CLI::Option* one_index = one->add_option("--index", o->index, "Sweep point (0-based; e.g. $SLURM_ARRAY_TASK_ID)");
  one->add_flag("--progress", o->progress_lines, "Print 'progress F' lines and a final 'result JSON' line");
  one->add_flag("--quiet,-q", o->quiet, "No progress bar");
  add_render(one);
  add_stepper(one);
  reg.add(one, [o, check_render, apply_stepper, one_index] {
    check_render();
    if (o->scripts.size() != 1) ThrowUserError("replay-one", "SCRIPT", "give exactly one script");
    const int index = one_index->count() > 0 ? o->index : 0;
    if (index < 0) {  // named with the count, as one past the end is
      const size_t n = LoadReplayScript(o->scripts[0]).size();
      ThrowUserError("--index", "", std::to_string(index) + " is out of range; " + o->scripts[0] + " has " +
                                        std::to_string(n) + " sweep points, numbered 0.." + std::to_string(n - 1));
    }
    // that point alone: read, checked and its files read once, for this run
    std::vector<ReplayScript> runs = LoadReplayScript(o->scripts[0], index);
    apply_stepper(runs);
    ProgressBar bar(1, o->quiet || o->progress_lines);
    int last = -1;
    const bool lines = o->progress_lines;
    ReplayResult r = RunInProcess(runs[0], o->out, o->render, [&](double f) {
      if (lines) {
        int p = int(f * 100);
        if (p != last) std::printf("progress %.3f\n", f), std::fflush(stdout);
        last = p;
      } else {
        bar.set(0, f);
      }
    });
    bar.done(0);
    bar.end();
    if (lines) {
      std::printf("result %s\n", ReplayResultToJson(r).c_str());
    } else {
      SweepSummary one;
      one.runs.push_back({SweepRuns({runs[0]})[0], true, r, 0, ""});
      std::fputs(FormatReplayTable(one).c_str(), stdout);
    }
    std::fflush(stdout);
    return r.diverged || !r.status.ok() ? 1 : 0;
  });
}

}  // namespace tb
