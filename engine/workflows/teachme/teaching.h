// Phase 3 as a teaching session (TeachMe, n.d., §III-E): frames are shown, the
// teacher answers each with a NAO pose (x_gt), and every `update_every`
// confirmed frames the policy is updated on that batch with L_p3, on a worker
// thread so the caller (the GUI, the Task) keeps taking frames. After each
// update the policy is evaluated on a held-out set: the update table.
//
// Deterministic whatever the machine's speed: an update starts from the
// policy the previous update produced (a batch that fills while one runs waits
// for it), so the same frames and seed give the same policies and table, with
// or without the worker thread.
//
// The scripted teacher is the generator's careful teacher: it answers each
// generated frame with the pose the generator knows (generator.h TeacherPose),
// wrist yaw included.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/learning/async_update.h"
#include "engine/workflows/teachme/evaluation.h"
#include "engine/workflows/teachme/models.h"
#include "engine/workflows/teachme/phases.h"

namespace tb {

struct TeachUpdateRow {
  long taught = 0;          // frames taught when measured (row 0: 0, before any update)
  TeachMeEvaluation eval;   // the policy after this update on the evaluation set
  Phase3UpdateStats stats;  // the update's own numbers (zeros in row 0)
};

struct TeachSessionOptions {
  int update_every = kPhase3Batch;  // 64, the paper's online batch
  Phase3Options phase3;
  std::uint64_t seed = 1;
  bool async = true;        // updates on a worker thread (false: inside confirm())
  std::string source;       // what the taught frames are, for the manifest ("scripted teacher ...", "TAUGHT.csv")
};

class TeachingSession {
 public:
  // `models`: the phase-2 (or an earlier phase-3) models. `evaluator` may be
  // null (no evaluation; rows then hold the update stats only).
  TeachingSession(TeachMeModels models, const TeachSessionOptions& options,
                  std::shared_ptr<const TeachMeEvaluator> evaluator);
  ~TeachingSession();
  TeachingSession(const TeachingSession&) = delete;
  TeachingSession& operator=(const TeachingSession&) = delete;

  // z_s = rho_s(x_s) of one calibrated skeleton.
  Eigen::VectorXd latent(const SkeletonJoints& calibrated) const;
  // The current policy's pose psi_r(pi(z_s)) (10 joints, as decoded).
  Eigen::VectorXd predict(const Eigen::VectorXd& z_s) const;

  // Adds a taught frame (its latent and the teacher's 10 joints). When
  // update_every frames are waiting and no update runs, starts one; returns
  // true when it did. Throws std::invalid_argument for sizes or non-finite values.
  //
  // Batches are fixed by the order of calls, never by timing: a batch is
  // closed when update_every frames past the last closed batch are taught (or
  // requestUpdate() closes a partial one), and closed batches run in order.
  bool confirm(const Eigen::VectorXd& z_s, const Eigen::VectorXd& x_gt);
  // Closes the frames taught since the last closed batch into a batch of their
  // own (an update on demand) and starts it when no update runs. False when
  // there is nothing to close.
  bool requestUpdate();
  // Removes the last taught frame, allowed while its batch is not closed
  // (canUndo()); std::logic_error otherwise.
  void undoLast();
  bool canUndo() const { return taught() > closed_; }
  // Swaps in a finished update (then starts the next waiting batch); true when
  // it swapped. Never blocks.
  bool poll();
  // Waits for the running update and any waiting full batches, swapping each in.
  void wait();
  // Waits for the running update only and swaps it in (the next closed batch
  // then starts); false when none ran.
  bool waitOne();
  // Whether later updates run on a worker thread (a session replayed on the
  // caller's thread goes async afterwards); results are the same either way.
  void setAsync(bool async) { options_.async = async; }
  // Called on the worker thread when an update's work (update + evaluation)
  // has ended, before it is swapped in: a GUI can show the update as a job.
  void setWorkerDoneHook(std::function<void()> hook) { worker_done_ = std::move(hook); }
  // Where async updates run: `run(work)` must call work() once, on any
  // thread (a GUI's background job, which shows it in its status bar);
  // unset, each update gets a thread of its own.
  using Executor = std::function<void(std::function<void()> work)>;
  void setExecutor(Executor run) { executor_ = std::move(run); }
  // The number the running update will have (1, 2, ...; 0 when none runs).
  int runningUpdate() const { return job_.valid() ? int(rows_.size()) : 0; }
  // Drops update `update` and every closed batch after it: a running one's
  // result is waited for and thrown away, the policy stays, and their frames
  // wait again for the next batch (the next confirm that fills one, or
  // requestUpdate()). False when that update has been swapped in already
  // (or none of that number was closed).
  bool cancelFrom(int update);
  // Replaying a journal: closed batches wait (instead of running at once)
  // until runPending(), so that a later cancel finds them not yet run.
  void setDeferred(bool deferred) { deferred_ = deferred; }
  // Runs waiting closed batches, in order, on this thread, those numbered
  // below `before_update` (all when 0), calling `after_each` after each.
  void runPending(int before_update, const std::function<void()>& after_each);
  // Starts an update on the frames waiting in a partial batch (if any) and waits.
  void flush();

  bool updating() const { return job_.valid(); }
  long taught() const { return long(x_gt_.size()); }
  // Taught frames not yet in a started update.
  int waitingFrames() const { return int(x_gt_.size()) - next_batch_start_; }
  const std::vector<TeachUpdateRow>& updates() const { return rows_; }
  const TeachMeModels& models() const { return models_; }
  const GaussianPolicy& policy() const { return models_.policy; }
  // The models with the current policy and the manifest updated for phase 3.
  TeachMeModels result() const;

 private:
  struct JobResult {
    Phase3Trainer trainer;
    TeachUpdateRow row;
  };
  void start(int count);
  void take();

  TeachMeModels models_;
  TeachSessionOptions options_;
  std::shared_ptr<const TeachMeEvaluator> evaluator_;
  Phase3Trainer trainer_;
  void startClosed();

  std::vector<Eigen::VectorXd> z_s_, x_gt_;
  int next_batch_start_ = 0;
  std::vector<int> batch_ends_;  // closed batches' ends (taught counts), in order
  int closed_ = 0;               // taught frames in closed batches
  long frames_in_updates_ = 0;
  std::vector<TeachUpdateRow> rows_;
  AsyncUpdate<JobResult> job_;
  std::function<void()> worker_done_;
  Executor executor_;
  long job_end_ = 0;
  int job_start_ = 0;      // the running batch's first taught frame
  bool deferred_ = false;
};

// The scripted teacher over a set of generated frames with teacher poses, in
// teaching order: the scripted session shows frame i and the teacher answers
// with the generator's pose.
class ScriptedTeacher {
 public:
  explicit ScriptedTeacher(std::shared_ptr<const SkeletonFrameSet> frames);
  int size() const { return frames_->rows(); }
  const SkeletonJoints& skeleton(int i) const { return frames_->calibrated[size_t(i)]; }
  SkeletonMotion motion(int i) const { return frames_->motion[size_t(i)]; }
  Eigen::VectorXd answer(int i) const { return frames_->teacher.row(i).transpose(); }
  const SkeletonFrameSet& frames() const { return *frames_; }

 private:
  std::shared_ptr<const SkeletonFrameSet> frames_;
};

// The scripted teacher's frames: generated clips of the teaching subjects
// (TeachMeSubjects::kTeach*), every 3rd kept frame (a teacher steps through a
// clip), classes alternating frame by frame; `frames` in all.
SkeletonFrameSet MakeTeachingFrames(const RobotModel& nao, int frames, std::uint64_t seed = 1,
                                    const std::vector<SkeletonMotion>& motions = {SkeletonMotion::kWaving,
                                                                                  SkeletonMotion::kSaluting});

// The update table {"updates": [{"taught", "L_p2", "L_p3", "teacher_error_rad",
// "wrist_yaw_error_rad", "per_class": {...}, "update": {...}}, ...]}.
std::string TeachUpdatesToJson(const std::vector<TeachUpdateRow>& rows);

}  // namespace tb
