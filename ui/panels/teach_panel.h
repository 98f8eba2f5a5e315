// The "Teach" tab (TeachMe, n.d., phase 3): open a skeleton
// clip and a model folder in a teaching session folder, see the calibrated
// skeleton beside the NAO with the four L_p2 segments coloured, step through
// the frames, pose the arms (IK drag, twist, sliders, mirror), confirm with
// Enter, and watch the policy update every N confirms in the background with
// its curve (average L_p2 over the evaluation set, average L_p3 over the
// taught frames). Every confirm, skip and undo is in the session's journal
// (engine/workflows/teachme/session.h) before the next frame shows.
#pragma once

#include <array>
#include <atomic>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Core>

#include "engine/skeleton/nao_arm.h"
#include "engine/workflows/teachme/session.h"
#include "ui/widgets/ui_rect.h"
#include "ui/workbench.h"

namespace tb {

class TeachPanel : public Panel {
 public:
  explicit TeachPanel(Workbench& wb);
  ~TeachPanel() override;
  const char* title() const override { return "Teach"; }
  const char* workflow() const override { return "teachme"; }
  void draw() override;

  // How a frame's pose starts.
  enum class StartPose { kPrediction = 0, kPreviousTaught = 1, kPreviousNudged = 2 };

  // Named widgets of the last frame ("new_session", "open_session",
  // "confirm", "skip", "prev", "next", "undo", "update_now", "mirror_l2r",
  // "mirror_r2l", "scrubber", "export_taught", "save_models"); invalid when not drawn.
  UiRect itemRect(const std::string& name) const;

  // The actions behind the buttons and keys (tests and scripts call them
  // between frames; the panel enqueues them). Errors go to the message log.
  bool newSession(const std::string& clip, const std::string& models, const std::string& dir);
  bool openSession(const std::string& dir);
  void confirm();                        // Enter
  void skip(const std::string& reason);  // Space (the reason field's text)
  void next();                           // Right
  void previous();                       // Left
  void jump(int frame);
  void undo();                           // Ctrl+Z
  void updateNow();
  void mirror(bool left_to_right);
  // The taught frames as the TAUGHT.csv `teachme finetune` reads; the models
  // with the current policy as a model folder (phase 3 once updated).
  bool exportTaught(const std::string& path);
  bool saveModels(const std::string& dir);

  void setPaths(const std::string& clip, const std::string& models, const std::string& dir);
  // What the fields hold (the defaults, or what was remembered).
  std::string modelsPath() const { return models_buf_; }
  std::string sessionPath() const { return session_buf_; }
  std::string clipPath() const { return clip_buf_; }
  void setUpdateEvery(int n) { update_every_ = n; }
  void setEvalFrames(int n) { eval_frames_ = n; }
  void setPretrainFrames(int frames) { pretrain_frames_ = frames; }  // "Pretrain here" (tests)
  void setStartPose(StartPose s) { start_pose_ = s; }
  void setAutoAdvance(bool on) { auto_advance_ = on; }

  TeachMeSession* session() { return session_.get(); }
  int frame() const { return frame_; }
  // The robot's 10 arm joints now (TeachMe order, rad).
  Eigen::VectorXd armPose() const;
  // L_p2 of the pose on screen, L_p3 of the policy's prediction against it.
  double liveLp2() const { return live_lp2_; }
  double liveLp3() const { return live_lp3_; }
  const Eigen::VectorXd& prediction() const { return prediction_; }
  // Status-bar jobs started for policy updates.
  int updateJobs() const { return update_jobs_; }
  // Runs on an update job's thread before the update's work (tests hold an
  // update there to press Cancel while it runs).
  void setBeforeUpdateWork(std::function<void()> hook) { before_update_work_ = std::move(hook); }

 private:
  void rebind();
  void showFrame(int frame);
  void setArmPose(const Eigen::VectorXd& q10);
  Eigen::VectorXd startPose(int frame);
  void afterSessionOpened();
  void drawSessionBox();
  void drawNavigator();
  void drawPosing();
  void drawUpdates();
  void drawExport();
  void drawScrubber();
  void drawSkeleton();
  void handleKeys();
  void refreshLive();
  void remember(const std::string& name);
  // An update the session starts runs as a workbench job (the status bar's,
  // with Cancel); its end swaps it in, or drops it when cancelled.
  void runUpdate(std::function<void()> work);
  void updateEnded(Job& job, int update);

  Workbench& wb_;
  ItemRects rects_;
  std::unique_ptr<TeachMeSession> session_;
  // updates whose work has ended (counted on the worker thread), for the
  // status-bar job that shows the running one
  int update_jobs_ = 0;
  std::function<void()> before_update_work_;
  int robot_ = -1;  // the scene's NAO
  std::array<int, kNaoArmJointCount> dofs_{};
  std::unique_ptr<NaoArmKinematics> kin_;
  int frame_ = 0;
  Eigen::VectorXd prediction_;
  double live_lp2_ = 0, live_lp3_ = 0;
  StartPose start_pose_ = StartPose::kPrediction;
  bool auto_advance_ = true;
  bool pause_while_teaching_ = true;
  bool overlay_skeleton_ = false;
  int update_every_ = kPhase3Batch, eval_frames_ = 500;
  int jump_to_ = 0;
  char clip_buf_[512] = "";
  char models_buf_[512] = "";
  // "Pretrain here" (no model folder yet): phases 1-2 as a background job
  bool pretraining_ = false;
  int pretrain_frames_ = 100000;
  void startPretrain(const std::string& out);
  char session_buf_[512] = "teach_session";
  char reason_buf_[128] = "bad skeleton";
  char taught_buf_[512] = "TAUGHT.csv";
  char models_out_buf_[512] = "models/teachme_taught";
};

}  // namespace tb
