// The AMI workflow's Task: Taghavi et al., n.d., §IV, adaptive motion imitation replayed on a
// robot with the R_m rule. The robot of the scene's workflow block (Zeno-type
// zeno_ami, Baxter-type baxter_ami) plays its current motion, one sample
// every 22 ms to the PD servo (held in between), while the learner runs
// episode after episode on the person's recording: DDPG (Taghavi et al., n.d., Tables
// 1-2, DdpgFactorLearner) or, with method "fast", the fast estimator on each
// new window of the person's samples as they arrive (22 ms each) — one
// window, one episode. When an episode's reward beats R_m the robot switches
// to the motion of that episode's averaged factors and R_m becomes that
// reward, so R_m only rises (the paper tried an initial R_m of -100 and -35).
//
//   - The motion: the adapted joint plays F_m = a0 + alpha g(theta), theta
//     advancing by w' per sample (eq. (2) for constant factors); the
//     default's other joints that name robot joints play their own fitted
//     series at the same phase, shape 1. Before the first switch the robot
//     demonstrates the default (alpha 1, w of the default).
//   - A switch keeps the phase and ramps alpha and w' linearly over blend_s
//     (0.22 s, 10 samples), alpha held within the joint limits at each
//     intermediate speed, so the command never jumps: between two samples it
//     moves by at most alpha w' max|g'| + |d alpha| max|g| / blend samples.
//   - Factors are bounded to the safe range and to the driven joint's URDF
//     position and velocity limits (SafeRange::alphaBounds).
//   - Headless the learner runs inside the replay, deterministically:
//     episodes_per_second DDPG episodes per simulated second (episode k at
//     t = k / rate, on the first 22 ms sample at or after it); the GUI may run
//     DDPG on a worker thread instead (background_learner), as fast as it can.
//   - The person's episodes' rewards share a scale: DDPG's R sums the n - 1
//     steps of the recording; a fast window of W samples is -loss (n - 1) / W.
//
// Streams (with a recording): "ami" sampled with the built-in streams
// (command, actual and error of the driven joint, alpha, w, R_m, phase),
// event streams "ami_commands" (every 22 ms sample), "ami_episodes" (every
// learner episode), "ami_switches", and a marker per switch. summaryJson():
//   {"switches": [{"t", "episode", "reward", "alpha", "w"}], "rms_tracking_error_rad": ..,
//    "episodes", "r_m_initial", "r_m", "method", "joint", "robot_joint", "final": {"alpha", "w"},
//    "max_command_step_rad", "samples"}
//
// The replay-script driver "ami_replay" builds it from its block, and
// `teachbench ami replay` is a built-in script over it (AmiReplayRunScript):
//
//   "driver": {"type": "ami_replay", "default": "../ami/default_hammering.json",
//              "person": "../ami/fast_01.csv", "joint": "elbow_gamma", "method": "ddpg",
//              "r_m": -35, "episodes_per_second": 2, "window_samples": 0, "blend_s": 0.22,
//              "seed": 1, "harmonics": 0, "person_arm": "", "skeleton_trim_s": 0, "alpha_min": 0.2, "alpha_max": 2,
//              "w_min": 0.02, "w_max": 0.5}
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/task.h"
#include "engine/workflows/ami/ddpg_estimator.h"
#include "engine/workflows/ami/estimator.h"
#include "engine/workflows/ami/joint_recording.h"

namespace tb {

struct AdaptationInput;  // adaptation.h

inline constexpr double kAmiReplayDefaultSeconds = 30.0;

// An AMI replay's inputs as loaded already (the AMI panel loads, retargets
// and adapts the person before it replays): the task then reads no file and
// does not adapt again.
struct AmiReplayInputs {
  DefaultMotion default_motion;  // skeleton clips already retargeted onto the robot
  JointRecording person;
  // The adaptation the caller prepared (PrepareAdaptation) for its joint, with
  // the config's harmonics; null: the task prepares it on attach.
  std::shared_ptr<const AdaptationInput> adaptation;
};

// What an AMI replay is set up from (the driver block's keys).
struct AmiReplayConfig {
  std::string default_path, person_path;  // CSV, Fourier JSON (default only) or .skeleton
  std::string joint;           // column of the files ("" = the scene's workflow joint, else the person's widest)
  std::string method = "ddpg";  // ddpg | fast
  double r_m = -35.0;          // initial R_m (rad, an episodic reward)
  double episodes_per_second = 2.0;  // DDPG episodes per simulated second (headless)
  int window_samples = 0;      // fast: samples per episode (0 = one default cycle)
  double blend_s = 0.22;       // a switch's ramp (s); 0 switches at once (the phase is kept either way)
  unsigned seed = 1;
  int harmonics = 0;           // of the default's Fourier fit (0 = chosen)
  std::string person_arm;      // .skeleton inputs: right | left | "" = the robot arm's side
  double skeleton_trim_s = 0.0;  // .skeleton inputs: seconds dropped at each end
  SafeRange range;             // alpha and w' ranges; the joint limits are added from the robot
  // Not a driver key: the GUI runs DDPG on a worker thread, as fast as it can.
  bool background_learner = false;
  // Not a driver key: the inputs as loaded already (the paths above then only
  // name them in messages and meta.json).
  std::shared_ptr<const AmiReplayInputs> loaded;
};

// Checks `config`, naming each key by `source.at(key)` ("line 4: driver.r_m"
// in a script, "--r-m" on the command line). Throws UserError "FILE: PLACE:
// what". The task calls it when it is built.
void ValidateAmiReplayConfig(const AmiReplayConfig& config, const ConfigSource& source);
// An "ami_replay" driver block read into the config (types; values are the task's to check).
AmiReplayConfig AmiReplayConfigFromJson(const ScriptBlock& block);
// The driver block of `config` (absolute paths), {"type": "ami_replay", ...}.
std::string AmiReplayDriverJson(const AmiReplayConfig& config);

// One learner episode as the replay saw it.
struct AmiReplayEpisode {
  double t = 0.0;  // s, the sample it was applied at
  int episode = 0;
  double reward = 0.0, alpha = 0.0, w = 0.0;  // averaged (bounded) factors
  double r_m = 0.0;  // after the rule
  bool switched = false;
};

struct AmiSwitch {
  double t = 0.0;
  int episode = 0;
  double reward = 0.0;  // the episodic reward that beat R_m and became it
  double alpha = 0.0, w = 0.0;
};

class AmiReplayTask : public Task {
 public:
  // Checks the config and loads its inputs now (a bad file fails before any
  // run; none when config.loaded holds them); binds on attach.
  AmiReplayTask(AmiReplayConfig config, ConfigSource source);
  ~AmiReplayTask() override;

  void attach(Simulation& sim) override;
  void declareStreams(SimRecorder& recorder) override;
  void control(Simulation& sim, double t) override;
  void observe(const Simulation& sim) override;
  double duration() const override { return kAmiReplayDefaultSeconds; }
  std::string failure() const override;
  std::string summaryJson() const override;
  void orphan() override;

  // State for the panel (valid after attach(); read on the simulation's thread).
  const AmiReplayConfig& config() const { return config_; }
  const std::vector<AmiSwitch>& switches() const { return switches_; }
  const std::vector<AmiReplayEpisode>& episodes() const { return episodes_; }
  double rM() const { return r_m_; }
  Factors factors() const { return {alpha_, w_}; }     // the factors being played (during a ramp: the ramp's)
  Factors defaultFactors() const { return default_factors_; }
  double command() const { return command_; }          // rad, the driven joint's last command
  double actual() const { return actual_; }            // rad, after the last step
  double rmsTrackingError() const;                      // rad
  int samplesSent() const { return samples_; }
  // The last kHistory samples' commands and the joint's angle when each went
  // out (rad), oldest first.
  static constexpr int kHistory = 200;  // 4.4 s
  void history(std::vector<float>& commanded, std::vector<float>& actual) const;
  const std::string& joint() const { return joint_; }              // column of the files
  const std::string& robotJoint() const { return robot_joint_; }  // the robot's joint
  // The factors' range on the robot's joint (its position and velocity
  // limits added); valid after attach.
  const SafeRange& range() const { return range_; }

 private:
  struct Inputs;
  void runDueEpisodes(double t);
  void applyEpisode(const AmiEpisode& e, const Factors& f, double t);
  void stopLearner();

  AmiReplayConfig config_;
  ConfigSource source_;
  std::unique_ptr<Inputs> in_;
  int robot_ = -1, world_index_ = -1, dof_ = -1;
  std::string joint_, robot_joint_;
  SafeRange range_;
  Factors default_factors_;
  // the motion
  long sample_ = -1;
  double theta_ = 0.0, alpha_ = 1.0, w_ = 0.11;
  double ramp_alpha0_ = 1.0, ramp_alpha1_ = 1.0, ramp_w0_ = 0.11, ramp_w1_ = 0.11;
  int ramp_left_ = 0, ramp_samples_ = 0;
  Eigen::VectorXd target_, zero_qd_;
  double command_ = 0.0, actual_ = 0.0, last_command_ = 0.0, max_step_ = 0.0;
  int samples_ = 0;
  std::vector<float> hist_cmd_, hist_act_;  // rings of kHistory
  // the learner and the rule
  std::unique_ptr<DdpgFactorLearner> ddpg_;
  std::unique_ptr<FastEstimator> fast_;
  int episodes_run_ = 0;
  double r_m_ = 0.0;
  std::vector<AmiReplayEpisode> episodes_;
  std::vector<AmiSwitch> switches_;
  // background learner (GUI)
  std::thread worker_;
  std::atomic<bool> stop_{false};
  std::mutex queue_mutex_;
  std::vector<std::pair<AmiEpisode, Factors>> queue_;
  std::string worker_error_;
  // tracking error of the driven joint, every step after the first sample
  double err_sq_ = 0.0;
  long err_n_ = 0;
  // recording
  SimRecorder* recorder_ = nullptr;
  int commands_stream_ = -1, episodes_stream_ = -1, switches_stream_ = -1;
  bool orphaned_ = false;
};

// Registers "ami_replay" with the replay driver registry (idempotent).
void RegisterAmiReplayDriver();
std::unique_ptr<Task> MakeAmiReplayDriver(const ScriptBlock& block);

// ---- `teachbench ami replay`: a built-in script over the runner --------------------

// What an AMI replay's recording holds, for `ami replay --out`, the bundled
// assets/scripts/ami_replay.json and the AMI panel: time, joint positions,
// targets and tracking error of the robot every 2 physics steps, markers,
// plus the task's streams.
inline constexpr int kAmiRecordEverySteps = 2;
std::vector<std::string> AmiRecordCategories();
SimRecorderOptions AmiRecorderOptions();

struct AmiReplayRunOptions : AmiReplayConfig {
  std::string scene = "zeno_ami";  // name or path
  double seconds = kAmiReplayDefaultSeconds;
  std::string recording_dir;  // "" = no recording
  bool overwrite_recording = false;
};

// `teachbench ami replay`'s names for the config's keys (--r-m, --window, ...).
ConfigSource AmiReplaySource();

// The one-run script `ami replay` executes, built in code: the task made from
// `options` (checked and its files read here, once) and the recording layout.
ReplayScript AmiReplayRunScript(const AmiReplayRunOptions& options, const ConfigSource& source = AmiReplaySource());

struct AmiReplayRunResult {
  std::string summary_json;  // the task's summaryJson()
  RunOutcome status;         // how the run ended
  std::string dir;           // the recording ("" none)
  double sim_time_s = 0, wall_time_s = 0;
};
// Runs it headless (RunScript). Throws UserError for bad inputs.
AmiReplayRunResult RunAmiReplay(const AmiReplayRunOptions& options, const ReplayRunOptions& run_options = {},
                                const ConfigSource& source = AmiReplaySource());

}  // namespace tb
