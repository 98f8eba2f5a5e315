// Runs replay scripts: a ReplaySession drives and records a Simulation that
// someone else steps (the GUI), RunReplay builds a fresh simulation, steps it
// headless for the script's duration and leaves a complete run folder
// (recording, exports, summary.json) or nothing that looks complete.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "engine/runner/script.h"
#include "engine/runner/sim_recorder.h"
#include "engine/scene/simulation.h"

namespace tb {

inline constexpr int kReplaySummaryVersion = 1;

// Binds a script's driver and (optionally) a recorder to a simulation. The
// driver runs as a controller hook, the recorder as an observer; times passed
// to the driver start at 0 when the session starts.
class ReplaySession {
 public:
  // recording_dir empty: drive only. Throws UserError when the driver does not
  // fit the scene or the folder cannot be used.
  ReplaySession(Simulation& sim, const ReplayScript& script, const std::string& recording_dir,
                const RecordingWriterOptions& writer_options = {});
  ~ReplaySession();  // detaches; an unfinished recording stays incomplete
  ReplaySession(const ReplaySession&) = delete;
  ReplaySession& operator=(const ReplaySession&) = delete;

  // Simulation time since the session started [s] and whether it reached the
  // script's duration.
  double elapsed() const;
  // The script's duration reached, or the driver's task finished.
  bool done() const;
  int64_t stepsWanted() const { return steps_wanted_; }
  // Detaches the driver and closes the recording (marked complete). Idempotent.
  void finish();
  // The simulation was destroyed (another scene opened): close the recording
  // without touching it.
  void orphan();
  SimRecorder* recorder() { return recorder_.get(); }
  ReplayDriver& driver() { return *driver_; }

 private:
  Simulation& sim_;
  const ReplayScript script_;
  std::unique_ptr<ReplayDriver> driver_;
  std::unique_ptr<SimRecorder> recorder_;
  double t0_ = 0;
  int64_t steps_wanted_ = 0;
  int64_t start_step_ = 0;
  int hook_ = -1;
  bool orphaned_ = false;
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
};

// What a finished run reports (also written to RUN/summary.json).
struct ReplayResult {
  std::string run;             // "joint_replay-0"
  std::string dir;             // the run folder
  std::string script;          // the script file
  int sweep_index = 0;
  std::string sweep;           // "driver.time_scale = 2" or ""
  int64_t steps = 0;
  double sim_time_s = 0, wall_time_s = 0, real_time_factor = 0;
  double rms_tracking_error = 0, max_tracking_error = 0;  // rad
  bool diverged = false;
  std::string status;          // "ok" or why it stopped
  std::string state_hash;      // hex of World::stateHash() at the end
  std::string driver_summary;  // the driver's results (JSON object text) or ""
};

// The run folder of a script point under `out_parent`: out_parent/<runName>.
std::string ReplayRunDir(const ReplayScript& script, const std::string& out_parent);
// Where RunReplay writes in this process before the rename: "<run dir>.tmp-<pid>".
std::string ReplayTmpDir(const ReplayScript& script, const std::string& out_parent);

// Runs one script point headless into ReplayRunDir(...). Writes into
// "<dir>.tmp-<pid>" and renames it into place at the end (an existing run
// folder from an earlier replay is replaced); a killed run leaves only the
// .tmp folder, whose recording is readable up to the last flush and not
// marked complete. Throws UserError for bad input (before stepping).
ReplayResult RunReplay(const ReplayScript& script, const std::string& out_parent,
                       const ReplayRunOptions& options = {});

std::string ReplayResultToJson(const ReplayResult& result);  // one line
ReplayResult ReplayResultFromJson(const std::string& text);  // throws std::runtime_error

}  // namespace tb
