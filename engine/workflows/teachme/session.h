// A teaching session of TeachMe's phase 3 as a folder, so that nothing a
// teacher confirmed is ever lost and a session can be resumed, replayed and
// exported:
//
//   SESSION/session.json      manifest (version 1): the clip, the model folder,
//                             the update options
//   SESSION/journal.tbj       the append-only journal (journal.h)
//   SESSION/snapshots/policy_NNN.{json,pt}
//                             the policy after update NNN (learning layer's
//                             SaveModel: a state dict PyTorch loads)
//
// Opening a folder replays its journal through a TeachingSession (1 thread,
// the manifest's seed: the updates are the same, at the same frames, as when
// they were taught, bit for bit), so a resumed session goes on exactly where
// the killed one was, at the first untaught frame with every confirmed pose.
// Every confirm, skip and undo is journalled (fsync'ed) before it changes the
// state, and before the call returns.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/model/robot_model.h"
#include "engine/workflows/teachme/journal.h"
#include "engine/workflows/teachme/rewards.h"
#include "engine/workflows/teachme/teaching.h"

namespace tb {

inline constexpr int kTeachSessionVersion = 1;
inline constexpr const char* kTeachSessionManifestFile = "session.json";

struct TeachMeSessionOptions {
  std::string clip;    // a skeleton file (NTU .skeleton, real or generated)
  std::string models;  // a model folder (teachme pretrain / finetune)
  int update_every = kPhase3Batch;
  std::uint64_t seed = 1;
  int actions_per_frame = kPhase3ActionsPerFrame;
  // generated held-out frames per class for the L_p2 curve (0: none)
  int eval_frames = 500;
};

// SESSION/session.json's text for a session of these options (with the CRC-32
// of the model folder's network files).
std::string TeachMeSessionManifestJson(const TeachMeSessionOptions& options);
// The manifest SESSION/session.json as text (`path` names it in messages; relative
// clip and model paths resolve against `dir`). UserError "PATH: KEY: ..." for a
// broken or newer manifest, or model files whose CRC-32 changed.
TeachMeSessionOptions TeachMeSessionManifestFromJson(const std::string& text, const std::string& path,
                                                     const std::string& dir);

enum class TeachFrameStatus { kUntaught, kTaught, kSkipped };

// One point of the update plot: average L_p2 over the evaluation set
// (TeachMe, n.d., Fig. 6) and average L_p3 of the policy's predictions over the
// frames taught so far, after `update` updates and `taught` frames.
struct TeachCurvePoint {
  int update = 0;
  long taught = 0;
  double eval_L_p2 = 0.0;   // NaN without an evaluation set
  double taught_L_p3 = 0.0; // NaN before any frame is taught
};

class TeachMeSession {
 public:
  // Creates SESSION (refused when it holds a session already: UserError
  // "SESSION/session.json: already exists; open it to resume").
  static std::unique_ptr<TeachMeSession> Create(const std::string& dir, const TeachMeSessionOptions& options,
                                                bool async = true);
  // Opens SESSION and replays its journal; `read_only` writes nothing (replay,
  // export). UserError "FILE: PLACE: ..." for a broken manifest or journal.
  static std::unique_ptr<TeachMeSession> Open(const std::string& dir, bool read_only = false, bool async = true);
  ~TeachMeSession();

  int frames() const { return clip_->rows(); }
  const SkeletonFrameSet& clip() const { return *clip_; }
  const SkeletonJoints& skeleton(int frame) const { return clip_->calibrated[size_t(frame)]; }
  // z_s = rho_s(x_s) of a frame (computed once).
  const Eigen::VectorXd& latent(int frame);
  // The current policy's prediction psi_r(pi(z_s)) for a frame, clamped to the NAO limits.
  Eigen::VectorXd predict(int frame);
  // L_p2 of a pose against a frame's skeleton.
  double lp2(int frame, const Eigen::VectorXd& q);

  TeachFrameStatus status(int frame) const { return status_[size_t(frame)]; }
  // The confirmed pose of a taught frame (its latest confirm), else null.
  const Eigen::VectorXd* taughtPose(int frame) const;
  const std::string& skipReason(int frame) const { return skip_reason_[size_t(frame)]; }
  // The first frame neither taught nor skipped (frames() when none).
  int firstUntaught() const;
  int taughtCount() const;

  // Journals then applies. `x_gt` is clamped to the NAO limits (what the robot
  // can show). Confirming a taught frame again teaches it again (both poses
  // go into the updates; the latest is the frame's pose). Returns true when a
  // policy update started.
  bool confirm(int frame, const Eigen::VectorXd& x_gt);
  void skip(int frame, const std::string& reason);
  // Undoes the last confirm while its batch is not closed; returns its frame,
  // or -1 when there is nothing to undo.
  bool canUndo() const;
  int undo();
  // An update now on the frames taught since the last batch (journalled).
  bool requestUpdate();
  // Swaps in a finished update: snapshot + journal record. Never blocks.
  bool poll();
  // Waits for running and closed updates.
  void wait();

  bool updating() const { return teaching_->updating(); }
  // See TeachingSession::setWorkerDoneHook and setExecutor (a GUI runs the
  // updates as its own background jobs).
  void setWorkerDoneHook(std::function<void()> hook) { teaching_->setWorkerDoneHook(std::move(hook)); }
  void setExecutor(TeachingSession::Executor run) { teaching_->setExecutor(std::move(run)); }
  // Cancels the running policy update (journalled): its result is thrown
  // away, the policy stays, and its frames (and any closed batch waiting
  // after it) go into the next update. Returns the cancelled update's number,
  // 0 when none was running.
  int cancelUpdate();
  const TeachingSession& teaching() const { return *teaching_; }
  const std::vector<TeachCurvePoint>& curve() const { return curve_; }
  const TeachMeSessionOptions& options() const { return options_; }
  const std::string& dir() const { return dir_; }
  const TeachJournal& journal() const { return *journal_; }
  // What opening found: "" or the torn-record line.
  const std::string& resumeReport() const { return journal_->torn(); }
  // The models with the current policy (phase 3 when updated).
  TeachMeModels result() const { return teaching_->result(); }
  const RobotModel& nao() const { return *nao_; }

  // The taught dataset as the TAUGHT.csv `teachme finetune` reads: one row per
  // confirm the updates used or will use (undone ones left out), in teaching
  // order, the clip as an absolute path.
  void exportTaughtCsv(const std::string& path) const;
  // The taught dataset as a recording folder (`teachbench export DIR --format
  // csv|hdf5|json` then gives CSV, robomimic HDF5 or JSON): one event stream
  // "taught", a row per confirm of exportTaughtCsv's, columns t (the confirm's
  // 0-based place in teaching order, "-"), frame (kept-frame index),
  // file_frame, z_s_0..4, the 10 x_gt joints, pred_<joint> x 10 (the prediction
  // on show), L_p2, L_p3, then the 75 calibrated skeleton coordinates
  // j<k>_x|y|z (m). Throws UserError when DIR holds something else.
  void exportTaughtRecording(const std::string& dir, bool overwrite = false) const;

 private:
  TeachMeSession() = default;
  void load(const std::string& dir, const TeachMeSessionOptions& options, bool read_only, bool async);
  void apply(const TeachRecord& r, bool replaying);
  void addCurvePoint(int update, long taught);
  bool handleUpdates();

  std::string dir_;
  TeachMeSessionOptions options_;
  bool read_only_ = false;
  std::unique_ptr<RobotModel> nao_;
  std::unique_ptr<Lp2Reward> reward_;
  std::shared_ptr<const SkeletonFrameSet> clip_;
  std::unique_ptr<TeachingSession> teaching_;
  std::unique_ptr<TeachJournal> journal_;
  std::vector<TeachFrameStatus> status_;
  std::vector<std::string> skip_reason_;
  std::vector<Eigen::VectorXd> latent_;
  std::vector<bool> has_latent_;
  // effective confirms in teaching order: frame and pose (undo pops)
  std::vector<int> confirmed_frames_;
  std::vector<Eigen::VectorXd> confirmed_poses_;
  std::vector<TeachRecord> confirmed_records_;  // the journal's records of those confirms
  std::vector<TeachCurvePoint> curve_;
  int updates_taken_ = 0;
};

// `teachbench teachme replay SESSION --out MODELS2`: the session's journal
// replayed headless on one thread; the policy after the same updates, bit for
// bit (`out` "" writes none), and the taught frames as TAUGHT.csv (`taught_csv`
// "" writes none), and as a recording folder (`recording`, exportTaughtRecording).
// -> {"session", "models", "frames_taught", "frames_in_updates",
// "updates", "skipped", "torn" (when a torn last record was dropped)}.
std::string ReplayTeachMeSession(const std::string& session_dir, const std::string& out, bool overwrite,
                                 const std::string& taught_csv = "", const std::string& recording = "");

}  // namespace tb
