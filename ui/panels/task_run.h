// One run of a workflow's Task on the workbench's simulation: the lifecycle
// the DMP, AMI and Multi-joint tabs share. A run starts from the scene's
// initial state, is recorded by the one recorder (into a scratch folder, or a
// new folder of the user's), steps with the GUI (run, pause, single steps) or
// to its end in a background job (the status bar's, with Cancel), and ends
// once: the recording is closed, the simulation paused and the outcome
// posted ("LABEL finished ..." or "LABEL: failed: ... (recorded in DIR)").
//
//   TaskRun run_{wb, {"DMP run", "dmp_bed_bathing", "teachbench-dmp-runs"}};
//   run_.start({std::move(task), recorder_options});   // resets the simulation
//   ... each frame in draw(): run_.poll();
//   Button(run_.pauseLabel())  -> run_.togglePause();   "Run to end" -> run_.runToEnd();
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "engine/runner/runner.h"
#include "ui/workbench.h"

namespace tb {

class TaskRun {
 public:
  struct Options {
    std::string label;           // "DMP run": the job's name and the messages'
    std::string driver;          // the recording's "driver" attribute
    std::string scratch_prefix;  // the scratch folder: TMP/<prefix>-<pid>
  };
  TaskRun(Workbench& wb, Options options);
  ~TaskRun();  // ends a run (its recording closed) and removes the scratch folder
  TaskRun(const TaskRun&) = delete;
  TaskRun& operator=(const TaskRun&) = delete;

  struct Start {
    std::unique_ptr<Task> task;
    SimRecorderOptions recorder;
    double seconds = 0;     // the run's length; 0: the task's own
    std::string folder;     // "" records into a scratch folder; else this folder (or _2, _3, ... when taken)
    bool paused = false;    // start paused (Step, Run to end)
  };
  // Ends the current run, resets the simulation and starts `start.task`.
  // False (the error posted) when there is no simulation, a job is stepping
  // it, or the task does not fit the scene.
  bool start(Start start);
  // Steps the run to its end in a background job, in slices under the
  // workbench's lock (the view keeps drawing). Cancel pauses it: a second
  // runToEnd() goes on. False when there is no run to continue.
  bool runToEnd();
  // `steps` physics steps now, paused (none while a job steps the simulation).
  void step(int steps);
  void togglePause();
  // Ends the run now (the task detached, the recording closed); its results
  // stay on show. A run stopped before its end says so ("stopped at 3.2 s of 20 s").
  void finish();
  // finish(), then drops the run (Reset, another scene).
  void stop();
  // Each frame, from the panel's draw(): ends a run that reached its end.
  void poll();
  // The workbench opened another scene: the old run's recording is closed
  // without touching the (destroyed) simulation.
  void sceneChanged();

  enum class State { kIdle, kRunning, kPaused, kBackground, kEnded };
  State state() const;
  bool active() const { return session_ && !session_->finished(); }  // started, not ended
  bool background() const { return background_; }
  int backgroundRuns() const { return background_runs_; }
  // "Pause" for a run that steps, "Resume" for a paused one; pauseEnabled() is
  // false when there is nothing to pause (no run, ended, in the background).
  const char* pauseLabel() const;
  bool pauseEnabled() const;
  // A line for the panel: "not running", "running", "paused", "running to
  // the end in the background", "ended: ok" / "ended: failed: ...".
  std::string stateLine() const;

  Task* task() { return session_ ? &session_->task() : nullptr; }
  const Task* task() const { return session_ ? &session_->task() : nullptr; }
  TaskSession* session() { return session_.get(); }
  const TaskSession* session() const { return session_.get(); }
  // The current (or last) run's recording folder ("" before the first run).
  const std::string& folder() const { return folder_; }
  // The outcome of the last ended run, and as the panel shows it ("" before
  // one ended): "ok", "stopped at 3.2 s of 20 s" (a user's stop: kCancelled),
  // or why it failed.
  const RunOutcome& endOutcome() const { return end_outcome_; }
  const std::string& endStatus() const { return end_status_; }
  // Copies the last ended run's recording to `to` (replacing a recording
  // there, refusing any other non-empty folder). Throws UserError.
  void saveCopy(const std::string& to) const;

  // Called once when a run ends, with its status (see endStatus()), after
  // the recording closed (e.g. a panel's own message or plots).
  std::function<void(const RunOutcome& outcome)> on_end;
  // Whether the end posts "LABEL finished (recorded in DIR)" for a good run
  // (failures are always posted).
  bool post_success = true;

 private:
  void end(bool stopped);

  Workbench& wb_;
  Options options_;
  std::unique_ptr<TaskSession> session_;
  std::string scratch_root_, folder_, end_status_;
  RunOutcome end_outcome_;
  bool background_ = false;
  int background_runs_ = 0, scratch_count_ = 0;
};

}  // namespace tb
