#include "engine/runner/runner.h"

#include <unistd.h>

#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "engine/recording/export.h"
#include "engine/scene/scene.h"

namespace tb {

namespace fs = std::filesystem;

ReplaySession::ReplaySession(Simulation& sim, const ReplayScript& script, const std::string& recording_dir,
                             const RecordingWriterOptions& writer_options)
    : sim_(sim), script_(script) {
  driver_ = script_.makeDriver();
  t0_ = sim_.world().time();
  start_step_ = int64_t(sim_.world().stepCount());
  steps_wanted_ = std::max<int64_t>(1, std::llround(script_.duration_s / sim_.world().options().timestep));
  if (recording_dir.empty()) driver_->attach(sim_, nullptr);
  if (!recording_dir.empty()) {
    recorder_ = std::make_unique<SimRecorder>(sim_);
    RecordingInfo info;
    info.scene = script_.scene_path;
    info.seed = script_.seed;
    info.attributes["script"] = script_.file;
    info.attributes["run"] = script_.runName();
    info.attributes["driver"] = script_.driver_json;
    for (const auto& [k, v] : script_.sweep_values) info.attributes["sweep." + k] = v;
    SimRecorderOptions ro;
    ro.categories = script_.record;
    ro.links = script_.links;
    ro.contact_pairs = script_.contact_pairs;
    ro.every_steps = script_.record_every_steps;
    ro.writer = writer_options;
    recorder_->create(recording_dir, info, ro);
    driver_->attach(sim_, recorder_.get());  // may add its own streams before the start
    recorder_->start();
    recorder_->mark("replay start: " + script_.runName());
  }
  ReplayDriver* d = driver_.get();
  const double t0 = t0_;
  hook_ = sim_.addController([d, t0](Simulation& s) { d->control(s, s.world().time() - t0); });
}

ReplaySession::~ReplaySession() {
  if (hook_ >= 0 && !orphaned_) sim_.removeHook(hook_);
}

void ReplaySession::orphan() {
  orphaned_ = true;
  hook_ = -1;
  driver_->orphan();
  if (recorder_) recorder_->orphan();
}

double ReplaySession::elapsed() const { return sim_.world().time() - t0_; }

bool ReplaySession::done() const {
  return int64_t(sim_.world().stepCount()) - start_step_ >= steps_wanted_ || driver_->finished();
}

void ReplaySession::finish() {
  if (hook_ >= 0) sim_.removeHook(hook_);
  hook_ = -1;
  if (recorder_ && recorder_->recording()) {
    recorder_->mark(sim_.world().diverged() ? "replay stopped: diverged" : "replay end");
    recorder_->close();
  }
}

std::string ReplayRunDir(const ReplayScript& script, const std::string& out_parent) {
  return (fs::path(out_parent) / script.runName()).string();
}

std::string ReplayTmpDir(const ReplayScript& script, const std::string& out_parent) {
  return ReplayRunDir(script, out_parent) + ".tmp-" + std::to_string(::getpid());
}

namespace {

// A folder a run may replace: missing, empty, or an earlier run / recording.
void CheckReplaceable(const std::string& dir) {
  if (!fs::exists(dir)) return;
  if (!fs::is_directory(dir)) ThrowUserError(dir, "", "exists and is not a folder; choose another --out");
  if (fs::is_empty(dir)) return;
  if (fs::exists(fs::path(dir) / "summary.json") || fs::exists(fs::path(dir) / "meta.json")) return;
  ThrowUserError(dir, "", "exists and is not a replay run folder; choose another --out or remove it");
}

}  // namespace

namespace {
ReplayResult RunReplayInto(const ReplayScript& script, const std::string& out_parent, const ReplayRunOptions& options);
}  // namespace

ReplayResult RunReplay(const ReplayScript& script, const std::string& out_parent, const ReplayRunOptions& options) {
  try {
    return RunReplayInto(script, out_parent, options);
  } catch (...) {
    // an error (not a kill) leaves nothing behind
    std::error_code ec;
    fs::remove_all(ReplayTmpDir(script, out_parent), ec);
    throw;
  }
}

namespace {

ReplayResult RunReplayInto(const ReplayScript& script, const std::string& out_parent, const ReplayRunOptions& options) {
  const std::string dir = ReplayRunDir(script, out_parent);
  CheckReplaceable(dir);
  std::error_code ec;
  fs::create_directories(out_parent, ec);
  if (ec) ThrowUserError(out_parent, "", "cannot create the output folder: " + ec.message());
  const std::string tmp = ReplayTmpDir(script, out_parent);
  fs::remove_all(tmp);

  SimulationOptions so;
  so.timestep = script.timestep;
  Simulation sim(LoadScene(script.scene_path), so);
  RecordingWriterOptions wo;
  wo.sync_to_disk = options.sync_to_disk;
  wo.flush_every_sim_s = 0.5;
  ReplaySession session(sim, script, tmp, wo);

  ReplayResult r;
  r.run = script.runName();
  r.dir = dir;
  r.script = script.file;
  r.sweep_index = script.sweep_index;
  for (const auto& [k, v] : script.sweep_values) r.sweep += (r.sweep.empty() ? "" : ", ") + k + " = " + v;

  const int64_t total = session.stepsWanted();
  const int64_t progress_every = std::max<int64_t>(1, total / 200);
  if (options.on_step) options.on_step(sim, 0);
  const auto t_start = std::chrono::steady_clock::now();
  int64_t step = 0;
  r.status = "ok";
  while (!session.done()) {
    if (sim.step() == StepStatus::kDiverged) {
      r.diverged = true;
      r.status = sim.statusMessage();
      break;
    }
    ++step;
    if (options.on_step && options.on_step_every > 0 && step % options.on_step_every == 0) options.on_step(sim, step);
    if (options.progress && step % progress_every == 0) options.progress(double(step) / double(total));
  }
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  if (!r.diverged && !session.driver().failure().empty()) r.status = "failed: " + session.driver().failure();
  r.driver_summary = session.driver().summaryJson();
  session.finish();
  r.steps = step;
  r.sim_time_s = session.elapsed();
  r.real_time_factor = r.wall_time_s > 0 ? r.sim_time_s / r.wall_time_s : 0.0;
  if (SimRecorder* rec = session.recorder()) {
    r.rms_tracking_error = rec->rmsTrackingError();
    r.max_tracking_error = rec->maxTrackingError();
  }
  char hash[32];
  std::snprintf(hash, sizeof hash, "%016" PRIx64, sim.world().stateHash());
  r.state_hash = hash;

  if (options.before_commit) options.before_commit();
  for (const ScriptExport& e : script.exports) {
    fs::path target = fs::path(tmp) / e.path;
    fs::create_directories(target.parent_path());
    ExportRecordings(std::vector<std::string>{tmp}, e.format, target.string());
  }
  r.dir = dir;
  WriteFileAtomic((fs::path(tmp) / "summary.json").string(), ReplayResultToJson(r) + "\n");
  if (fs::exists(dir)) fs::remove_all(dir);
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
  j["rms_tracking_error_rad"] = r.rms_tracking_error;
  j["max_tracking_error_rad"] = r.max_tracking_error;
  j["diverged"] = r.diverged;
  j["status"] = r.status;
  j["state_hash"] = r.state_hash;
  if (!r.driver_summary.empty()) j["driver"] = nlohmann::json::parse(r.driver_summary);
  return j.dump();
}

ReplayResult ReplayResultFromJson(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
    ReplayResult r;
    r.run = j.at("run");
    r.dir = j.at("dir");
    r.script = j.at("script");
    r.sweep_index = j.at("sweep_index");
    r.sweep = j.at("sweep");
    r.steps = j.at("steps");
    r.sim_time_s = j.at("sim_time_s");
    r.wall_time_s = j.at("wall_time_s");
    r.real_time_factor = j.at("real_time_factor");
    r.rms_tracking_error = j.at("rms_tracking_error_rad");
    r.max_tracking_error = j.at("max_tracking_error_rad");
    r.diverged = j.at("diverged");
    r.status = j.at("status");
    r.state_hash = j.at("state_hash");
    if (j.contains("driver")) r.driver_summary = j.at("driver").dump();
    return r;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("bad replay summary: ") + e.what());
  }
}

}  // namespace tb
