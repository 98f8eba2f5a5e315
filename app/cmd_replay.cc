// `teachbench replay SCRIPT... --out DIR [--jobs N] [--render] [--quiet] [--index I]`:
// headless scripted replays (docs/replay.md). One run executes in this process;
// several scripts or sweep points run in worker processes (the hidden
// `teachbench replay-one SCRIPT --index I --out DIR` subcommand), each into
// its own DIR/<script>-<sweep index>, so a cluster can run them as an array job.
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
#include "engine/core/error.h"
#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/worker_pool.h"
#include "ui/video_writer.h"

namespace tb {

namespace {

namespace fs = std::filesystem;

struct RenderOpt {
  bool render = false;
  int width = 640, height = 360;
  double fps = 30;
  std::string camera = "scene";
};

std::string SelfExe() {
  char buf[4096];
  ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) throw std::runtime_error("cannot find the teachbench executable (/proc/self/exe)");
  buf[n] = 0;
  return buf;
}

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

void PrintTable(const std::vector<ReplayResult>& results, const std::vector<std::string>& failures) {
  size_t w = 3;
  for (const ReplayResult& r : results) w = std::max(w, r.run.size());
  std::printf("%-*s  %10s  %8s  %8s  %14s  %s\n", int(w), "run", "duration_s", "steps", "RTF", "rms_err_rad",
              "output");
  for (const ReplayResult& r : results) {
    const std::string note = r.status == "ok" ? "" : "  (" + std::string(r.diverged ? "diverged" : r.status) + ")";
    char rms[32];
    if (r.tracking_recorded) std::snprintf(rms, sizeof rms, "%14.3e", r.rms_tracking_error);
    else std::snprintf(rms, sizeof rms, "%14s", "not recorded");
    std::printf("%-*s  %10.3f  %8lld  %8.2f  %s  %s%s\n", int(w), r.run.c_str(), r.sim_time_s,
                static_cast<long long>(r.steps), r.real_time_factor, rms, r.dir.c_str(), note.c_str());
  }
  for (const std::string& f : failures) std::printf("%s\n", f.c_str());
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
  auto check_render = [o] {
    if (!o->render.render) return;
    CheckSize(o->render.width, o->render.height);
    if (!(o->render.fps > 0) || o->render.fps > 1000) ThrowUserError("--fps", "", "must be in (0, 1000]");
  };

  auto* sub = app.add_subcommand("replay", "Run replay scripts headless (parallel worker processes for several runs)");
  sub->add_option("SCRIPT", o->scripts, "Replay script files (versioned JSON)")->required();
  sub->add_option("--out", o->out, "Output folder; each run writes OUT/<script>-<sweep index>")->required();
  sub->add_option("--jobs,-j", o->jobs, "Worker processes (default: the number of cores)");
  sub->add_option("--index", o->index,
                  "Run only run I of all scripts' runs in order (e.g. --index $SLURM_ARRAY_TASK_ID)");
  sub->add_flag("--quiet,-q", o->quiet, "No progress bar");
  add_render(sub);
  reg.add(sub, [o, check_render] {
    check_render();
    std::vector<ReplayScript> runs;
    for (const std::string& path : o->scripts)
      for (ReplayScript& s : LoadReplayScript(path)) runs.push_back(std::move(s));
    if (o->index >= 0) {
      if (o->index >= int(runs.size()))
        ThrowUserError("--index", "", std::to_string(o->index) + " is out of range; the scripts have " +
                                          std::to_string(runs.size()) + " runs (0.." +
                                          std::to_string(runs.size() - 1) + ")");
      ReplayScript one = runs[size_t(o->index)];
      runs = {one};
    }
    if (o->jobs < 0) ThrowUserError("--jobs", "", "must be >= 1");
    std::vector<ReplayResult> results;
    std::vector<std::string> failures;
    int code = 0;
    ProgressBar bar(int(runs.size()), o->quiet);
    if (runs.size() == 1) {
      results.push_back(RunInProcess(runs[0], o->out, o->render, [&bar](double f) { bar.set(0, f); }));
      bar.done(0);
    } else {
      const int cores = int(std::max(1u, std::thread::hardware_concurrency()));
      const int jobs = std::min(int(runs.size()), o->jobs > 0 ? o->jobs : cores);
      const std::string exe = SelfExe();
      std::vector<WorkerJob> list;
      for (const ReplayScript& s : runs) {
        WorkerJob j;
        j.argv = {exe, "replay-one", s.file, "--index", std::to_string(s.sweep_index), "--out", o->out, "--progress"};
        if (o->render.render) {
          for (const std::string& a :
               {std::string("--render"), std::string("--width"), std::to_string(o->render.width),
                std::string("--height"), std::to_string(o->render.height), std::string("--fps"),
                std::to_string(o->render.fps), std::string("--camera"), o->render.camera})
            j.argv.push_back(a);
        }
        list.push_back(std::move(j));
      }
      std::vector<WorkerOutcome> outs = RunWorkerProcesses(
          list, jobs, [&bar](int job, double f) { bar.set(job, f); },
          [&bar](int job, const WorkerOutcome&) { bar.done(job); });
      for (size_t i = 0; i < outs.size(); ++i) {
        const WorkerOutcome& w = outs[i];
        bool parsed = false;
        size_t pos = w.out.rfind("result ");
        if (w.exit_code <= 1 && pos != std::string::npos) {
          try {
            results.push_back(ReplayResultFromJson(w.out.substr(pos + 7)));
            parsed = true;
          } catch (const std::exception&) {
          }
        }
        if (!parsed) {
          std::string err = w.err;
          while (!err.empty() && err.back() == '\n') err.pop_back();
          failures.push_back(runs[i].runName() + ": failed (exit " + std::to_string(w.exit_code) + "): " + err);
          code = std::max(code, w.exit_code == 2 ? 2 : 1);
        }
      }
    }
    bar.end();
    for (const ReplayResult& r : results)
      if (r.diverged || r.status != "ok") code = std::max(code, 1);
    PrintTable(results, failures);
    for (const std::string& f : failures) std::fprintf(stderr, "teachbench: error: %s\n", f.c_str());
    return code;
  });

  // hidden: one run in this process, for worker processes and array jobs
  auto* one = app.add_subcommand("replay-one", "Run one run of a replay script (worker / array-job entry point)");
  one->group("");
  one->add_option("SCRIPT", o->scripts, "Replay script file")->required();
  one->add_option("--out", o->out, "Output folder; the run writes OUT/<script>-<sweep index>")->required();
  one->add_option("--index", o->index, "Sweep point (0-based; e.g. $SLURM_ARRAY_TASK_ID)");
  one->add_flag("--progress", o->progress_lines, "Print 'progress F' lines and a final 'result JSON' line");
  one->add_flag("--quiet,-q", o->quiet, "No progress bar");
  add_render(one);
  reg.add(one, [o, check_render] {
    check_render();
    if (o->scripts.size() != 1) ThrowUserError("replay-one", "SCRIPT", "give exactly one script");
    std::vector<ReplayScript> runs = LoadReplayScript(o->scripts[0]);
    const int index = std::max(0, o->index);
    if (index >= int(runs.size()))
      ThrowUserError("--index", "", std::to_string(index) + " is out of range; " + o->scripts[0] + " has " +
                                        std::to_string(runs.size()) + " sweep points (0.." +
                                        std::to_string(runs.size() - 1) + ")");
    ProgressBar bar(1, o->quiet || o->progress_lines);
    int last = -1;
    const bool lines = o->progress_lines;
    ReplayResult r = RunInProcess(runs[size_t(index)], o->out, o->render, [&](double f) {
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
      PrintTable({r}, {});
    }
    std::fflush(stdout);
    return r.diverged || r.status != "ok" ? 1 : 0;
  });
}

}  // namespace tb
