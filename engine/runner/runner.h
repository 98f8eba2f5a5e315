// The one runner: a TaskSession binds any workflow Task (task.h) and,
// optionally, the one SimRecorder to a Simulation that someone steps — the GUI
// frame by frame, a background Job, or RunScript headless. RunScript builds a
// fresh simulation for one replay-script point, steps it until the task's end
// and leaves a complete run folder (recording, exports, summary.json) or
// nothing that looks complete. `teachbench replay`, the workflow commands
// (`dmp run` is a built-in script) and the GUI's panels all go through here,
// so a run records the same streams, byte for byte, whoever started it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "engine/runner/script.h"
#include "engine/runner/sim_recorder.h"
#include "engine/runner/task.h"
#include "engine/scene/simulation.h"

namespace tb {

inline constexpr int kReplaySummaryVersion = 1;

// How a run ended.
enum class RunStatus {
  kOk,         // the wanted length reached, or the task finished
  kFailed,     // the task failed (why: its failure())
  kTimedOut,   // a task that ends by itself did not within 2 x its length + 10 s
  kDiverged,   // the physics diverged (why: the simulation's message)
  kCancelled,  // stopped by the caller
};

// A run's status and why. text() is what summary.json, the CLI and the panels
// show: "ok", "failed: WHY", "failed: did not finish within the time budget",
// the divergence message, "cancelled".
struct RunOutcome {
  RunStatus status = RunStatus::kOk;
  std::string why;
  bool ok() const { return status == RunStatus::kOk; }
  // Why it did not end well, without "failed: " ("" when ok).
  std::string reason() const;
  std::string text() const;
};
// summary.json's "status" read back (the inverse of RunOutcome::text()).
RunOutcome RunOutcomeFromText(const std::string& text);

// What a session records: the folder and the recorder's options (categories,
// links, contact pairs, rate, writer). An empty dir records nothing.
struct TaskRecording {
  std::string dir;
  RecordingInfo info;
  SimRecorderOptions options;
};

// The recording a script point asks for, into `dir`: its record, links,
// contact_pairs and record_every_steps, its scene, seed, script and driver in
// meta.json.
// meta.json's "origin" attribute says who started the run ("replay", "dmp run", "gui").
TaskRecording ScriptRecording(const ReplayScript& script, const std::string& dir,
                              const RecordingWriterOptions& writer_options = {}, const std::string& origin = "replay");

// Binds a task and a recorder to a simulation. The task's control() runs as a
// controller hook, its observe() and the recorder as observers; times passed
// to the task start at 0 when the session starts.
class TaskSession {
 public:
  // `duration_s` > 0: the run ends after that long (or when the task
  // finishes); 0: the task's own length (until it finishes, capped at
  // 2 x duration + 10 s, for tasks that end by themselves). Throws UserError
  // when the task does not fit the scene or the folder cannot be used.
  TaskSession(Simulation& sim, std::unique_ptr<Task> task, const TaskRecording& recording = {},
              double duration_s = 0.0);
  ~TaskSession();  // detaches; an unfinished recording stays incomplete
  TaskSession(const TaskSession&) = delete;
  TaskSession& operator=(const TaskSession&) = delete;

  Task& task() { return *task_; }
  const Task& task() const { return *task_; }
  // Simulation time since the session started [s].
  double elapsed() const;
  // The wanted length reached, the task finished or failed, or the physics diverged.
  bool done() const;
  int64_t stepsWanted() const { return steps_wanted_; }
  int64_t stepsDone() const;
  double progress() const;  // 0..1
  // kOk, kFailed (the task's failure), kTimedOut (a task that ends by itself
  // and did not), kDiverged (the physics' message).
  RunOutcome status() const;
  // Steps the simulation until done() or `cancel`; returns the steps run.
  // `progress` is called about 200 times per run with the fraction done.
  int64_t runToEnd(const std::atomic<bool>* cancel = nullptr, const std::function<void(double)>& progress = {});
  // Detaches the task and closes the recording (marked complete). Idempotent.
  void finish();
  // The simulation was destroyed (another scene opened): close the recording
  // without touching the simulation.
  void orphan();
  bool finished() const { return finished_; }
  SimRecorder* recorder() { return recorder_.get(); }
  Simulation& simulation() { return sim_; }

 private:
  Simulation& sim_;
  std::unique_ptr<Task> task_;
  std::unique_ptr<SimRecorder> recorder_;
  double t0_ = 0;
  int64_t steps_wanted_ = 0;
  int64_t start_step_ = 0;
  bool until_finished_ = false;
  int controller_ = -1, observer_ = -1;
  bool orphaned_ = false, finished_ = false;
};

struct ReplayRunOptions {
  // Called after every `on_step_every`-th step (e.g. to render a frame); also
  // once before the first step with step 0.
  std::function<void(const Simulation& sim, int64_t step)> on_step;
  int64_t on_step_every = 0;
  // Called with the fraction done, about 200 times per run.
  std::function<void(double fraction)> progress;
  // Called after the last step, before exports and the rename (e.g. to close
  // a video written into tmpDir).
  std::function<void()> before_commit;
  // fdatasync at every flush (off: a killed run still keeps what was flushed).
  bool sync_to_disk = false;
  // An existing run folder (an earlier run or recording) is replaced; false:
  // refused with a UserError naming it (`dmp run --out` without --overwrite).
  bool overwrite = true;
  // Called after the last step with the task and the simulation (e.g. to copy
  // the task's results out before both are destroyed: a caller that built the
  // task keeps its typed pointer and reads it here).
  std::function<void(const Task& task, const Simulation& sim)> on_end;
  // Who started the run, for meta.json's "origin" attribute.
  std::string origin = "replay";
  // Stops the run early (marked "cancelled"); the folder is then not committed.
  const std::atomic<bool>* cancel = nullptr;
  // Replaces the script's "stepper" unless kAuto (`replay --stepper`).
  Stepper stepper = Stepper::kAuto;
};

// What a finished run reports (also written to RUN/summary.json).
struct ReplayResult {
  std::string run;             // "joint_replay-0"
  std::string dir;             // the run folder ("" when nothing was recorded)
  std::string script;          // the script file
  int sweep_index = 0;
  std::string sweep;           // "driver.time_scale = 2" or ""
  int64_t steps = 0;
  double sim_time_s = 0, wall_time_s = 0, real_time_factor = 0;
  bool tracking_recorded = false;  // the "tracking_error" stream was recorded
  double rms_tracking_error = 0, max_tracking_error = 0;  // rad (when recorded)
  bool diverged = false;
  RunOutcome status;           // how it ended (summary.json: its text())
  std::string state_hash;      // hex of World::stateHash() at the end
  std::string driver_summary;  // the task's results (JSON object text) or ""
  std::string stepper;         // who stepped: "joint_space" or "ode"
  std::string solver;          // the contact solver's counts (SolverStatsJson) or ""
  std::string stepper_note;    // Simulation::stepperNote() (not in summary.json)
};

// The run folder of a script point under `out_parent`: out_parent/<runName>.
std::string ReplayRunDir(const ReplayScript& script, const std::string& out_parent);
// Where a run into `run_dir` writes in this process before the rename: "<run dir>.tmp-<pid>".
std::string RunTmpDir(const std::string& run_dir);
std::string ReplayTmpDir(const ReplayScript& script, const std::string& out_parent);

// Runs one script point headless into `run_dir` (empty: record nothing, write
// nothing). Writes into "<dir>.tmp-<pid>" and renames it into place at the end;
// a killed run leaves only the .tmp folder, whose recording is readable up to
// the last flush and not marked complete. Throws UserError for bad input
// (before stepping).
ReplayResult RunScript(const ReplayScript& script, const std::string& run_dir, const ReplayRunOptions& options = {});
// RunScript into ReplayRunDir(script, out_parent).
ReplayResult RunReplay(const ReplayScript& script, const std::string& out_parent,
                       const ReplayRunOptions& options = {});

std::string ReplayResultToJson(const ReplayResult& result);  // one line
ReplayResult ReplayResultFromJson(const std::string& text);  // throws std::runtime_error

}  // namespace tb
