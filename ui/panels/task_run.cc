#include "ui/panels/task_run.h"

#include <cstdio>
#include <filesystem>

#include <unistd.h>

#include "engine/core/atomic_file.h"
#include "engine/core/error.h"
#include "ui/panels/session_job.h"

namespace tb {
namespace {
namespace fs = std::filesystem;
}  // namespace

TaskRun::TaskRun(Workbench& wb, Options options) : wb_(wb), options_(std::move(options)) {
  scratch_root_ = (fs::temp_directory_path() / (options_.scratch_prefix + "-" + std::to_string(::getpid()))).string();
}

TaskRun::~TaskRun() {
  try {
    if (session_ && !session_->finished()) session_->finish();
  } catch (const std::exception&) {  // a failed final write leaves the recording incomplete, never a crash
  }
  session_.reset();
  std::error_code ec;
  fs::remove_all(scratch_root_, ec);
}

bool TaskRun::start(Start s) {
  Simulation* sim = wb_.simulation();
  if (!sim || wb_.simulationBusy() || !s.task) return false;
  stop();
  sim->reset();
  TaskRecording rec;
  std::error_code ec;
  if (!s.folder.empty()) {
    std::string path = s.folder;
    for (int k = 2; tb::Exists(path); ++k) path = s.folder + "_" + std::to_string(k);
    fs::create_directories(fs::path(path).parent_path(), ec);
    rec.dir = path;
  } else {
    rec.dir = scratch_root_ + "/run-" + std::to_string(++scratch_count_);
    fs::remove_all(rec.dir, ec);
  }
  rec.info.scene = sim->scene().desc().source_path;
  rec.info.attributes["origin"] = "gui";
  rec.info.attributes["driver"] = options_.driver;
  rec.options = std::move(s.recorder);
  rec.options.writer.flush_every_sim_s = 0.5;
  try {
    session_ = std::make_unique<TaskSession>(*sim, std::move(s.task), rec, s.seconds);
  } catch (const UserError& e) {
    session_.reset();
    wb_.post(Message::kError, e.what());
    return false;
  }
  folder_ = rec.dir;
  end_status_.clear();
  end_outcome_ = RunOutcome{};
  if (!session_->task().failure().empty()) {  // refused at attach: ends at once, with its reason
    end(false);
    return false;
  }
  if (s.paused) sim->control().pause();
  else sim->control().run();
  return true;
}

bool TaskRun::runToEnd() {
  if (wb_.simulationBusy() || !active()) return false;
  if (Simulation* sim = wb_.simulation()) sim->control().pause();
  background_ = true;
  ++background_runs_;
  TaskSession* session = session_.get();
  Workbench* wb = &wb_;
  wb_.startJob(
      options_.label,
      [session, wb](Job::Context& ctx) { StepSessionToEnd(*session, wb->simulationMutex(), ctx); },
      [this, session](Job& job) {
        background_ = false;
        if (session_.get() != session) return;  // another run replaced it meanwhile
        if (job.cancelRequested() && !session->done()) {
          wb_.post(Message::kInfo, options_.label + " paused (cancelled); Run to end continues it");
          return;
        }
        end(false);
      },
      /*uses_simulation=*/true);
  return true;
}

void TaskRun::step(int steps) {
  Simulation* sim = wb_.simulation();
  if (!sim || wb_.simulationBusy() || !active()) return;
  sim->control().pause();
  for (int i = 0; i < steps && !session_->done(); ++i)
    if (sim->step() == StepStatus::kDiverged) break;
  poll();
}

void TaskRun::togglePause() {
  Simulation* sim = wb_.simulation();
  if (sim && pauseEnabled()) sim->control().togglePause();
}

void TaskRun::finish() {
  if (background_ || !active()) return;  // the job owns the stepping until its on_done
  end(!session_->done());
}

void TaskRun::stop() {
  if (background_) return;
  if (session_ && !session_->finished()) session_->finish();
  session_.reset();
}

void TaskRun::poll() {
  if (session_ && !background_ && !session_->finished() && session_->done()) end(false);
}

void TaskRun::sceneChanged() {
  if (session_) session_->orphan();
  session_.reset();
  background_ = false;
}

void TaskRun::end(bool stopped) {
  if (!session_ || session_->finished()) return;
  RunOutcome outcome = session_->status();
  std::string status = outcome.text();
  const bool user_stop = stopped && outcome.ok();
  if (user_stop) {
    char b[96];
    std::snprintf(b, sizeof b, "stopped at %.1f s of %.1f s", session_->elapsed(),
                  double(session_->stepsWanted()) * session_->simulation().world().options().timestep);
    status = b;
    outcome = RunOutcome{RunStatus::kCancelled, b};
  }
  session_->finish();
  end_outcome_ = outcome;
  end_status_ = status;
  if (Simulation* s = wb_.simulation()) s->control().pause();
  if (user_stop) wb_.post(Message::kInfo, options_.label + " " + status);
  else if (!outcome.ok()) wb_.post(Message::kError, options_.label + ": " + status + " (recorded in " + folder_ + ")");
  else if (post_success) wb_.post(Message::kInfo, options_.label + " finished (recorded in " + folder_ + ")");
  if (on_end) on_end(outcome);
}

TaskRun::State TaskRun::state() const {
  if (!session_) return end_status_.empty() ? State::kIdle : State::kEnded;
  if (session_->finished()) return State::kEnded;
  if (background_) return State::kBackground;
  const Simulation* sim = const_cast<Workbench&>(wb_).simulation();
  return sim && sim->control().paused() ? State::kPaused : State::kRunning;
}

const char* TaskRun::pauseLabel() const { return state() == State::kPaused ? "Resume" : "Pause"; }

bool TaskRun::pauseEnabled() const {
  const State s = state();
  return s == State::kRunning || s == State::kPaused;
}

std::string TaskRun::stateLine() const {
  switch (state()) {
    case State::kIdle: return "not running";
    case State::kRunning: return "running";
    case State::kPaused: return "paused";
    case State::kBackground: return "running to the end in the background...";
    case State::kEnded: return "ended: " + end_status_;
  }
  return "";
}

void TaskRun::saveCopy(const std::string& to) const {
  if (folder_.empty() || state() != State::kEnded) ThrowUserError(to, "", "no ended run to save yet: run to the end first");
  if (fs::weakly_canonical(to) == fs::weakly_canonical(folder_)) return;
  std::error_code ec;
  if (tb::Exists(fs::path(to) / "meta.json")) fs::remove_all(to, ec);
  else if (tb::Exists(to) && !fs::is_empty(to, ec))
    ThrowUserError(to, "", "exists and is not a recording; choose another folder");
  fs::create_directories(fs::path(to).parent_path(), ec);
  // copied beside the target, then renamed: a reader never sees half a recording
  const std::string tmp = to + ".tmp-" + std::to_string(::getpid());
  fs::remove_all(tmp, ec);
  fs::copy(folder_, tmp, fs::copy_options::recursive, ec);
  if (!ec) fs::rename(tmp, to, ec);
  if (ec) {
    std::error_code ignore;
    fs::remove_all(tmp, ignore);
    ThrowUserError(to, "", "cannot copy the run's recording here: " + ec.message());
  }
}

}  // namespace tb
