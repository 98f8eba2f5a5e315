// The TeachMe workflow's Task: a scripted teaching session (TeachMe, n.d., phase 3) in the
// `nao_teaching` scene. Each taught frame lasts frame_period_s of simulated
// time: when it starts, the current policy's prediction for the frame is
// scored (L_p2, L_p3, teacher error) and the robot's PD targets move to the
// scripted teacher's pose (smoothly, over the first 60 % of the frame, as a
// hand would), so the recording shows the robot following the frames; when it
// ends the frame is confirmed. Every update_every frames a
// phase-3 update runs on a worker thread while the frames go on; it is swapped
// in when the next frame starts (waiting only if it has not finished, so the
// recording does not depend on the machine's speed). After the last frame a
// partial batch gets its own update.
//
// Its recording adds a "teachme" event stream (one row per taught frame: t,
// frame, taught, L_p2, L_p3, teacher_error_rad, wrist_yaw_error_rad, policy)
// and markers for updates; summaryJson() is the update table
// ({"updates": [...]}, the first entry at 0 frames), the same table
// `teachme teach` prints.
//
//   "driver": {"type": "teachme_teach", "models": "../models/teachme",
//              "teacher": "generated", "frames": 1024, "update_every": 64,
//              "eval_frames": 5000, "motions": "both", "actions_per_frame": 16,
//              "seed": 1, "frame_period_s": 0.25, "policy_script": "actor.pt",
//              "models_out": "../models/teachme_taught"}
//
// Only "models" is required.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/task.h"
#include "engine/workflows/teachme/teaching.h"

namespace tb {

struct TeachMeTeachConfig {
  std::string models_dir;        // a model folder (teachme pretrain)
  std::string teacher = "generated";  // the scripted teacher over generated frames (the only kind)
  int frames = 1024;             // frames to teach
  int update_every = kPhase3Batch;
  int eval_frames = 5000;        // per class; 0: no evaluation
  std::string motions = "both";  // "both" | "waving" | "saluting"
  int actions_per_frame = kPhase3ActionsPerFrame;
  std::uint64_t seed = 1;
  double frame_period_s = 0.25;  // simulated time per taught frame (Task only)
  std::string policy_script;     // a TorchScript actor to start from ("" none)
  std::string models_out;        // where the Task writes the taught models ("" none)
  bool overwrite = false;        // models_out may replace an existing folder
};

// Checks the numbers and names; `place(key)` names the key ("driver.frames",
// "--frames"). UserError "FILE: PLACE: what to fix".
void ValidateTeachMeTeachConfig(const TeachMeTeachConfig& config, const std::string& file,
                                const std::function<std::string(const std::string& key)>& place);
std::vector<SkeletonMotion> TeachMeMotions(const std::string& motions);
// The driver block (absolute paths), {"type": "teachme_teach", ...}.
std::string TeachMeTeachDriverJson(const TeachMeTeachConfig& config);

// What a teaching run needs: the models (with the policy script imported), the
// scripted teacher's frames, the evaluator and the session options. Loading it
// reads the model folder, so a bad folder fails before any run.
struct TeachMeTeachSetup {
  std::unique_ptr<RobotModel> nao;  // the NAO model the rewards use (the bundled URDF)
  std::unique_ptr<TeachMeModels> models;
  std::shared_ptr<const SkeletonFrameSet> frames;  // in teaching order, with teacher poses
  std::shared_ptr<const TeachMeEvaluator> evaluator;  // null without evaluation
  TeachSessionOptions session;
};
TeachMeTeachSetup MakeTeachMeTeachSetup(const TeachMeTeachConfig& config);

// The teaching loop without a simulation (what `teachme teach` runs without
// --record): every frame predicted, scored and confirmed in order, then a
// partial batch flushed. The same table as the Task's, bit for bit.
struct TeachMeTeachResult {
  std::vector<TeachUpdateRow> updates;
  std::unique_ptr<TeachMeModels> models;  // after phase 3
};
TeachMeTeachResult RunTeachMeTeachDirect(TeachMeTeachSetup& setup, bool async = false,
                                         const std::function<void(const TeachUpdateRow&)>& on_update = {});

inline constexpr int kTeachMeStreamColumns = 8;
std::vector<std::string> TeachMeStreamColumns();
std::vector<std::string> TeachMeStreamUnits();

class TeachMeTask : public Task {
 public:
  explicit TeachMeTask(TeachMeTeachConfig config, std::string source = "");
  ~TeachMeTask() override;

  void attach(Simulation& sim) override;
  void declareStreams(SimRecorder& recorder) override;
  void control(Simulation& sim, double t) override;
  double duration() const override;
  bool endsByItself() const override { return true; }
  bool finished() const override { return finished_; }
  std::string summaryJson() const override;

  const TeachingSession* session() const { return session_.get(); }
  const TeachMeTeachConfig& config() const { return config_; }

 private:
  void showFrame(Simulation& sim, int i);
  void end();

  TeachMeTeachConfig config_;
  std::string source_;
  TeachMeTeachSetup setup_;
  std::unique_ptr<TeachingSession> session_;
  int world_robot_ = -1;
  std::array<int, kNaoArmJointCount> dofs_{};
  Eigen::VectorXd targets_, target_rates_;
  Eigen::Matrix<double, kNaoArmJointCount, 1> from_, to_;  // the arm move of the frame on show
  double frame_start_ = 0.0;
  int shown_ = -1;              // the frame on show
  int update_started_at_ = -1;  // frame during which the running update started
  Eigen::VectorXd z_shown_;
  bool finished_ = false;
  SimRecorder* recorder_ = nullptr;
  int stream_ = -1;
  std::unique_ptr<Lp2Reward> reward_;
  int policy_version_ = 0;
};

// Registers "teachme_teach" with the replay driver registry (idempotent).
void RegisterTeachMeReplayDriver();
std::unique_ptr<Task> MakeTeachMeReplayDriver(const ScriptBlock& block);

// ---- `teachme teach --record DIR`: a built-in script over the runner ---------------

// The physics step of a teaching run: the NAO's explicit PD servo (gains capped
// for the light wrist links, engine/physics/world.cc) tracks stably at 0.25 ms;
// at 1 ms and 0.5 ms the wrists drift and the run diverges within a second.
inline constexpr double kTeachMeTimestep = 0.00025;
// Recorded: time, joint positions and targets every 40 physics steps (100 Hz),
// markers, plus the task's stream.
inline constexpr int kTeachMeRecordEverySteps = 40;
ReplayScript TeachMeTeachRunScript(const TeachMeTeachConfig& config, const std::string& scene = "nao_teaching");

}  // namespace tb
