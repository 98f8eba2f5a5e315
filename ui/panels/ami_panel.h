// The "AMI" tab (the AMI workflow, Taghavi et al., n.d.): load the robot's default motion and a
// person (CSV, NTU skeleton clip retargeted onto the scene's robot, or one of
// the generated subjects), compare default, person and adapted sequences
// (Figs. 4-5), adapt with the fast estimator and train DDPG in a background
// job with its curves live (Fig. 3: episodic reward, alpha_ave, w_ave), see
// both answers and their DTW costs and % decrease (Tables 3-4), replay on the
// scene's robot with the R_m rule (§IV: the workflow's Task through the one
// runner and recorder, so the recording has `teachbench ami replay`'s
// streams) and watch R_m and the switches on a timeline, then export the
// adapted motion (CSV) and the run (the recording).
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/workflows/ami/adaptation.h"
#include "engine/workflows/ami/people.h"
#include "engine/workflows/ami/task.h"
#include "ui/panels/ami_multijoint_section.h"
#include "ui/panels/task_run.h"
#include "ui/widgets/ui_rect.h"
#include "ui/workbench.h"

namespace tb {

class AmiPanel : public Panel {
 public:
  explicit AmiPanel(Workbench& wb);
  ~AmiPanel() override;
  const char* title() const override { return "AMI"; }
  const char* workflow() const override { return "ami"; }
  void draw() override;

  // Named widgets of the last frame, for tests and scripts: "load_default",
  // "subject", "load_subject", "load_person", "adapt_fast", "train_ddpg",
  // "cancel_ddpg", "replay", "run_to_end", "stop_replay", "deterministic",
  // "export_adapted", "save_run"; invalid if not drawn.
  UiRect itemRect(const std::string& name) const;

  // Inputs (what the path fields and the subject list hold; the buttons load).
  void setDefaultPath(const std::string& path);
  void setPersonPath(const std::string& path);
  void selectSubject(const std::string& id);  // "fast_01", ...
  const std::vector<SubjectSpec>& subjects() const { return subjects_; }
  bool loaded() const { return input_.has_value(); }
  const AdaptationInput* input() const { return input_ ? &*input_ : nullptr; }
  const std::string& personSource() const { return person_label_; }

  // Answers (after "Adapt (fast)" and a finished DDPG training).
  const AdaptationResult* fastResult() const { return fast_ ? &*fast_ : nullptr; }
  const AdaptationResult* ddpgResult() const { return ddpg_ ? &*ddpg_ : nullptr; }
  // DDPG's training curves so far (copied from the job every frame).
  const std::vector<float>& curveReward() const { return curve_reward_; }
  const std::vector<float>& curveAlpha() const { return curve_alpha_; }
  const std::vector<float>& curveW() const { return curve_w_; }
  bool training() const { return training_; }
  void setTrainingEpisodes(int episodes) { train_episodes_ = episodes; }

  // Replay settings and state.
  void setReplaySeconds(double s) { replay_seconds_ = float(s); }
  void setInitialRm(double r) { r_m_ = float(r); }
  void setReplayMethod(const std::string& method) { replay_method_ = method == "fast" ? 1 : 0; }
  void setEpisodesPerSecond(double r) { episodes_per_second_ = float(r); }
  bool deterministic() const { return deterministic_; }
  const AmiReplayTask* replayTask() const { return static_cast<const AmiReplayTask*>(run_.task()); }
  bool replayRunning() const { return run_.active(); }
  bool runningInBackground() const { return run_.background(); }
  std::string runRecording() const { return run_.folder(); }
  const TaskRun& run() const { return run_; }
  void setRecordingPath(const std::string& path);
  void setExportPath(const std::string& path);
  // The adapted motion (DDPG's answer when there is one, else the fast one) as
  // a recording CSV, sampled over the default's length. Throws UserError.
  void exportAdapted(const std::string& path);

  // The "Multi-joint (Multi-Joint AMI, n.d.)" sub-tab; showMultiJoint() brings it to the front.
  AmiMultiJointSection& multiJoint() { return *multijoint_; }
  void showMultiJoint() { select_tab_ = 1; }

 private:
  void rebind();
  void loadInputs(const std::string& default_path, const std::string& person_path, const std::string& label);
  void adaptFast();
  void startTraining();
  void pollTraining();
  void startReplay(bool paused);
  void runToEnd();
  AmiReplayConfig replayConfig() const;
  void drawInputs();
  void drawSequences();
  void drawAdapt();
  void drawTraining();
  void drawReplay(Simulation& sim);
  void drawExport();
  void remember(const std::string& name);

  Workbench& wb_;
  Simulation* bound_ = nullptr;
  ItemRects rects_;

  // inputs
  std::vector<SubjectSpec> subjects_;
  std::vector<std::string> subject_files_;
  int subject_ = 0;
  char default_buf_[512] = "";
  char person_buf_[512] = "";
  std::string default_path_, person_path_;  // what was loaded
  std::string person_label_;
  std::optional<AdaptationInput> input_;
  std::shared_ptr<const AmiReplayInputs> replay_inputs_;  // the loaded files and input_, for the replay task
  std::string input_note_;
  double paper_percent_ = -1;  // the paper's % decrease for a generated subject (-1 none)

  // answers
  std::optional<AdaptationResult> fast_, ddpg_;
  std::vector<float> plot_default_, plot_person_, plot_fast_, plot_ddpg_;

  // DDPG training in a job; the job appends to `shared_` under its mutex
  struct Shared {
    std::mutex mutex;
    std::vector<float> reward, alpha, w;
  };
  std::shared_ptr<Shared> shared_;
  bool training_ = false;
  int train_episodes_ = 300, train_seed_ = 1;
  std::vector<float> curve_reward_, curve_alpha_, curve_w_;

  // the replay: an AmiReplayTask on the scene's simulation
  float r_m_ = -35.0f, replay_seconds_ = 30.0f, episodes_per_second_ = 2.0f;
  int replay_method_ = 0;  // 0 ddpg, 1 fast
  bool deterministic_ = false;  // headless pacing instead of a learner thread
  TaskRun run_;
  char recording_buf_[512] = "";
  char export_buf_[512] = "";
  std::vector<float> plot_command_, plot_actual_, plot_reward_, plot_rm_;
  std::vector<float> switch_marks_;  // switch times as fractions of the timeline

  std::unique_ptr<AmiMultiJointSection> multijoint_;
  int select_tab_ = -1;  // a sub-tab to bring to the front on the next frame
};

}  // namespace tb
