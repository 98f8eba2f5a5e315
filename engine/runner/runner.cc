#include "engine/runner/runner.h"

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/core/json_reader.h"
#include "engine/recording/export.h"
#include "engine/runner/run_claim.h"
#include "engine/scene/scene.h"

namespace tb {

namespace fs = std::filesystem;

TaskRecording ScriptRecording(const ReplayScript& script, const std::string& dir,
                              const RecordingWriterOptions& writer_options, const std::string& origin) {
  TaskRecording r;
  r.dir = dir;
  r.info.attributes["origin"] = origin;
  r.info.scene = script.scene_path;
  r.info.seed = script.seed;
  r.info.attributes["script"] = script.file;
  r.info.attributes["run"] = script.runName();
  r.info.attributes["driver"] = script.driver_json;
  for (const auto& [k, v] : script.sweep_values) r.info.attributes["sweep." + k] = v;
  r.options.categories = script.record;
  r.options.links = script.links;
  r.options.contact_pairs = script.contact_pairs;
  r.options.every_steps = script.record_every_steps;
  r.options.writer = writer_options;
  return r;
}

// ---- TaskSession ---------------------------------------------------------------

TaskSession::TaskSession(Simulation& sim, std::unique_ptr<Task> task, const TaskRecording& recording,
                         double duration_s)
    : sim_(sim), task_(std::move(task)) {
  if (!task_) throw std::invalid_argument("TaskSession: no task");
  t0_ = sim_.world().time();
  start_step_ = int64_t(sim_.world().stepCount());
  if (recording.dir.empty()) {
    task_->attach(sim_);
  } else {
    recorder_ = std::make_unique<SimRecorder>(sim_);
    recorder_->create(recording.dir, recording.info, recording.options);
    task_->attach(sim_);
    task_->declareStreams(*recorder_);  // the task's own streams, before the start
  }
  // the length: the caller's, else the task's (known once attached)
  double length = duration_s;
  if (!(length > 0)) {
    until_finished_ = task_->endsByItself();
    length = until_finished_ ? 2.0 * task_->duration() + 10.0 : task_->duration();
  }
  steps_wanted_ = std::max<int64_t>(1, std::llround(length / sim_.world().options().timestep));
  Task* t = task_.get();
  const double t0 = t0_;
  controller_ = sim_.addController([t, t0](Simulation& s) { t->control(s, s.world().time() - t0); });
  observer_ = sim_.addObserver([t](Simulation& s) { t->observe(s); });
  if (recorder_) {  // observes after the task
    recorder_->start();
    recorder_->mark("replay start");
  }
}

TaskSession::~TaskSession() {
  if (orphaned_) return;
  if (controller_ >= 0) sim_.removeHook(controller_);
  if (observer_ >= 0) sim_.removeHook(observer_);
}

void TaskSession::orphan() {
  orphaned_ = true;
  controller_ = observer_ = -1;
  task_->orphan();
  if (recorder_) recorder_->orphan();
  finished_ = true;
}

double TaskSession::elapsed() const { return sim_.world().time() - t0_; }

int64_t TaskSession::stepsDone() const { return int64_t(sim_.world().stepCount()) - start_step_; }

double TaskSession::progress() const {
  if (done()) return 1.0;
  const double planned = until_finished_ ? task_->duration() : double(steps_wanted_) * sim_.world().options().timestep;
  return planned > 0 ? std::clamp(elapsed() / planned, 0.0, 0.999) : 0.0;
}

bool TaskSession::done() const {
  return finished_ || stepsDone() >= steps_wanted_ || task_->finished() || !task_->failure().empty() ||
         sim_.world().diverged();
}

namespace {
constexpr const char* kTimedOutText = "failed: did not finish within the time budget";
}  // namespace

std::string RunOutcome::reason() const {
  switch (status) {
    case RunStatus::kOk: return "";
    case RunStatus::kFailed: return why;
    case RunStatus::kTimedOut: return kTimedOutText + 8;  // without "failed: "
    case RunStatus::kDiverged: return why.empty() ? std::string("diverged") : why;
    case RunStatus::kCancelled: return "cancelled";
  }
  return why;
}

std::string RunOutcome::text() const {
  if (ok()) return "ok";
  return status == RunStatus::kFailed || status == RunStatus::kTimedOut ? "failed: " + reason() : reason();
}

RunOutcome RunOutcomeFromText(const std::string& text) {
  if (text == "ok") return {RunStatus::kOk, ""};
  if (text == "cancelled") return {RunStatus::kCancelled, ""};
  if (text == kTimedOutText) return {RunStatus::kTimedOut, ""};
  if (text.rfind("failed: ", 0) == 0) return {RunStatus::kFailed, text.substr(8)};
  return {RunStatus::kDiverged, text};
}

RunOutcome TaskSession::status() const {
  if (sim_.world().diverged()) return {RunStatus::kDiverged, sim_.statusMessage()};
  if (!task_->failure().empty()) return {RunStatus::kFailed, task_->failure()};
  if (until_finished_ && !task_->finished() && stepsDone() >= steps_wanted_) return {RunStatus::kTimedOut, ""};
  return {};
}

int64_t TaskSession::runToEnd(const std::atomic<bool>* cancel, const std::function<void(double)>& progress) {
  const int64_t every = std::max<int64_t>(1, steps_wanted_ / 200);
  int64_t n = 0;
  while (!done()) {
    if (cancel && cancel->load(std::memory_order_relaxed)) break;
    if (sim_.step() == StepStatus::kDiverged) break;
    ++n;
    if (progress && n % every == 0) progress(this->progress());
  }
  return n;
}

void TaskSession::finish() {
  if (finished_) return;
  finished_ = true;
  if (controller_ >= 0) sim_.removeHook(controller_);
  if (observer_ >= 0) sim_.removeHook(observer_);
  controller_ = observer_ = -1;
  if (recorder_ && recorder_->recording()) {
    recorder_->mark(sim_.world().diverged() ? "replay stopped: diverged" : "replay end");
    recorder_->close();
  }
}

// ---- headless runs -------------------------------------------------------------

std::string ReplayRunDir(const ReplayScript& script, const std::string& out_parent) {
  return (fs::path(out_parent) / script.runName()).string();
}

std::string RunTmpDir(const std::string& run_dir) { return run_dir + ".tmp-" + std::to_string(::getpid()); }

std::string ReplayTmpDir(const ReplayScript& script, const std::string& out_parent) {
  return RunTmpDir(ReplayRunDir(script, out_parent));
}

namespace {

// A folder a run may replace: missing, empty, or an earlier run / recording.
void CheckReplaceable(const std::string& dir, bool overwrite) {
  if (!Exists(dir)) return;
  if (!IsFolder(dir)) ThrowUserError(dir, "", "exists and is not a folder; choose another --out");
  if (fs::is_empty(dir)) return;
  const bool a_run = Exists(fs::path(dir) / "summary.json") || Exists(fs::path(dir) / "meta.json");
  if (!a_run) ThrowUserError(dir, "", "exists and is not a replay run folder; choose another --out or remove it");
  if (!overwrite) ThrowUserError(dir, "", "already holds a recording; choose another --out or add --overwrite");
}

// Which folder a path names (none: exists false), to see at the commit
// whether another process put a run there while this one ran.
struct FolderIdentity {
  bool exists = false;
  dev_t dev = 0;
  ino_t ino = 0;
  bool operator==(const FolderIdentity& o) const { return exists == o.exists && dev == o.dev && ino == o.ino; }
};

FolderIdentity IdentityOf(const std::string& dir) {
  struct stat st {};
  if (::lstat(dir.c_str(), &st) != 0) return {};
  return {true, st.st_dev, st.st_ino};
}

ReplayResult RunScriptInto(const ReplayScript& script, const std::string& dir, const ReplayRunOptions& options);

}  // namespace

ReplayResult RunScript(const ReplayScript& script, const std::string& run_dir, const ReplayRunOptions& options) {
  try {
    return RunScriptInto(script, run_dir, options);
  } catch (...) {
    // an error (not a kill) leaves nothing behind
    if (!run_dir.empty()) {
      std::error_code ec;
      fs::remove_all(RunTmpDir(run_dir), ec);
    }
    throw;
  }
}

ReplayResult RunReplay(const ReplayScript& script, const std::string& out_parent, const ReplayRunOptions& options) {
  return RunScript(script, ReplayRunDir(script, out_parent), options);
}

namespace {

ReplayResult RunScriptInto(const ReplayScript& script, const std::string& dir, const ReplayRunOptions& options) {
  const bool record = !dir.empty();
  std::string tmp;
  std::unique_ptr<RunFolderClaim> claim;
  FolderIdentity before;  // the run folder when claimed
  if (record) {
    const fs::path parent = fs::path(dir).parent_path();
    std::error_code ec;
    if (!parent.empty()) fs::create_directories(parent, ec);
    if (ec) ThrowUserError(parent.string(), "", "cannot create the output folder: " + ec.message());
    claim = std::make_unique<RunFolderClaim>(dir);
    CheckReplaceable(dir, options.overwrite);
    before = IdentityOf(dir);
    tmp = RunTmpDir(dir);
    fs::remove_all(tmp);
  }

  std::unique_ptr<Task> task = script.makeTask();  // the one built when the script was read
  SceneDesc scene = script.scene_desc ? *script.scene_desc : LoadScene(script.scene_path);
  task->adjustScene(scene);
  SimulationOptions so;
  so.timestep = script.timestep;
  so.stepper = options.stepper != Stepper::kAuto ? options.stepper : script.stepper;
  Simulation sim(std::move(scene), so);
  CheckScriptNames(script, sim);
  RecordingWriterOptions wo;
  wo.sync_to_disk = options.sync_to_disk;
  wo.flush_every_sim_s = 0.5;
  TaskRecording recording = record ? ScriptRecording(script, tmp, wo, options.origin) : TaskRecording{};
  if (record) recording.info.attributes["stepper"] = sim.stepperName();
  TaskSession session(sim, std::move(task), std::move(recording), script.duration_s);

  ReplayResult r;
  r.run = script.runName();
  r.dir = dir;
  r.script = script.file;
  r.sweep_index = script.sweep_index;
  for (const auto& [k, v] : script.sweep_values) r.sweep += (r.sweep.empty() ? "" : ", ") + k + " = " + v;

  const int64_t progress_every = std::max<int64_t>(1, session.stepsWanted() / 200);
  if (options.on_step) options.on_step(sim, 0);
  const auto t_start = std::chrono::steady_clock::now();
  int64_t step = 0;
  bool cancelled = false;
  while (!session.done()) {
    if (options.cancel && options.cancel->load(std::memory_order_relaxed)) {
      cancelled = true;
      break;
    }
    if (sim.step() == StepStatus::kDiverged) break;
    ++step;
    if (options.on_step && options.on_step_every > 0 && step % options.on_step_every == 0) options.on_step(sim, step);
    if (options.progress && step % progress_every == 0) options.progress(session.progress());
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  r.diverged = sim.world().diverged();
  r.status = cancelled ? RunOutcome{RunStatus::kCancelled, ""} : session.status();
  r.driver_summary = session.task().summaryJson();
  if (options.on_end) options.on_end(session.task(), sim);
  r.steps = step;
  r.sim_time_s = session.elapsed();
  r.real_time_factor = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  r.stepper = sim.stepperName();
  r.solver = SolverStatsJson(sim.world());
  r.stepper_note = sim.stepperNote();
  if (SimRecorder* rec = session.recorder()) {
    rec->writer().setAttribute("stepper", r.stepper);
    rec->writer().setAttribute("solver", r.solver);
    r.tracking_recorded = rec->tracksError();
    r.rms_tracking_error = rec->rmsTrackingError();
    r.max_tracking_error = rec->maxTrackingError();
  }
  session.finish();
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, sim.world().stateHash());
  r.state_hash = hash;
  if (!record) return r;
  if (cancelled) {  // the user stopped it: no half run that looks like a result
    std::error_code ec;
    fs::remove_all(tmp, ec);
    return r;
  }

  if (options.before_commit) options.before_commit();
  for (const ScriptExport& e : script.exports) {
    fs::path target = fs::path(tmp) / e.path;
    fs::create_directories(target.parent_path());
    ExportRecordings(std::vector<std::string>{tmp}, e.format, target.string());
  }
  WriteFileAtomic((fs::path(tmp) / "summary.json").string(), ReplayResultToJson(r) + "\n");
  // The claim keeps every other teachbench out; should anything else have
  // written the folder meanwhile, its run is not replaced
  if (!(IdentityOf(dir) == before))
    ThrowUserError(dir, "", "another process wrote this run while this one ran; it was left as it is and this "
                            "run was not kept; run again with another --out");
  CheckReplaceable(dir, options.overwrite);
  if (Exists(dir)) fs::remove_all(dir);
  fs::rename(tmp, dir);
  if (options.progress) options.progress(1.0);
  return r;
}

}  // namespace

std::string ReplayResultToJson(const ReplayResult& r) {
  nlohmann::json j;
  j["format"] = "teachbench-replay-summary";
  j["version"] = kReplaySummaryVersion;
  j["run"] = r.run;
  j["dir"] = r.dir;
  j["script"] = r.script;
  j["sweep_index"] = r.sweep_index;
  j["sweep"] = r.sweep;
  j["steps"] = r.steps;
  j["sim_time_s"] = r.sim_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["real_time_factor"] = r.real_time_factor;
  // null when the tracking error was not recorded (not a perfect 0)
  j["rms_tracking_error_rad"] = r.tracking_recorded ? nlohmann::json(r.rms_tracking_error) : nlohmann::json(nullptr);
  j["max_tracking_error_rad"] = r.tracking_recorded ? nlohmann::json(r.max_tracking_error) : nlohmann::json(nullptr);
  j["diverged"] = r.diverged;
  j["status"] = r.status.text();
  j["state_hash"] = r.state_hash;
  if (!r.driver_summary.empty()) j["driver"] = nlohmann::json::parse(r.driver_summary);
  if (!r.stepper.empty()) j["stepper"] = r.stepper;
  if (!r.solver.empty()) j["solver"] = nlohmann::json::parse(r.solver);
  return j.dump();
}

ReplayResult ReplayResultFromJson(const std::string& text) {
  const JsonValue j = JsonDocument::Parse(text, "replay summary").root();
  CheckFormatVersion(j, "teachbench-replay-summary", kReplaySummaryVersion);
  ReplayResult r;
  r.run = j.string("run");
  r.dir = j.string("dir");
  r.script = j.string("script");
  r.sweep_index = int(j.get("sweep_index").asInteger(0, INT32_MAX));
  r.sweep = j.string("sweep");
  r.steps = j.integer("steps");
  r.sim_time_s = j.number("sim_time_s");
  r.wall_time_s = j.number("wall_time_s");
  r.real_time_factor = j.number("real_time_factor");
  r.tracking_recorded = !j.get("rms_tracking_error_rad").isNull();
  if (r.tracking_recorded) {
    r.rms_tracking_error = j.number("rms_tracking_error_rad");
    r.max_tracking_error = j.number("max_tracking_error_rad");
  } else {
    j.get("max_tracking_error_rad");
  }
  r.diverged = j.boolean("diverged");
  r.status = RunOutcomeFromText(j.string("status"));
  r.state_hash = j.string("state_hash");
  if (JsonValue d = j.find("driver")) r.driver_summary = d.dump();
  if (JsonValue v = j.find("stepper")) r.stepper = v.asString();  // (summaries before issue 24 have none)
  if (JsonValue v = j.find("solver")) r.solver = v.dump();
  return r;
}

}  // namespace tb
