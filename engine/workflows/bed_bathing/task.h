// The bed-bathing workflow's Task: the four bed-bathing wipe motions (RL for Robotic Assisted Tasks, n.d.,
// §5.2-5.4) as one run of the one runner. It learns the wipe DMPs from the
// demonstration for the scene's person (or takes a plan made elsewhere, as the
// DMP panel does), runs them with BedBathingExecutor and ends when the last
// motion finishes. Its recording adds a "bed_bathing" stream (per recorded
// step: the last control sample's force, speed and compliance state), a
// "reward" event stream (10 Hz task steps) and the motion markers;
// result() holds the metrics table (summaryJson() is its JSON).
//
// One typed path: a BedBathingConfig goes straight to the Task, which checks
// it once (naming each value by where it came from, ConfigSource) and reads
// its files once (session, demonstration, pairs, zones). `teachbench dmp run`
// builds the config from its options; the replay-script driver
// "dmp_bed_bathing" parses its block into the same config
// (BedBathingConfigFromJson):
//
//   "driver": {"type": "dmp_bed_bathing", "tau": 2, "zones": "../zones/elbow_10cm.json",
//              "force_limit_N": 10, "compliance": true, "approach": true,
//              "forcing": "gaussian", "bases": 4, "K": 100, "D": 20, "width": 1,
//              "orientation": "quaternion", "align_demo": true, "demo": "...csv",
//              "pairs": "...json", "session": "...json", "arm": "straight",
//              "skin_stiffness_N_m": 2000, "skin_damping_N_s_m": 20}
//
// Every key is optional; "session" (a DMP panel session) replaces the
// demo, learning, tau, compliance, pairs and zones keys.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/task.h"
#include "engine/workflows/bed_bathing/executor.h"
#include "engine/workflows/bed_bathing/physics.h"
#include "engine/workflows/bed_bathing/session.h"

namespace tb {

// What a bed-bathing run is set up from (the driver block's keys).
struct BedBathingConfig {
  std::string session_path;            // a DMP panel session ("" none)
  std::string arm;                     // "" = the scene's, "straight" | "flexed"
  double tau_scale = 2.0;
  std::string zones_path;              // "" = no zones
  double force_limit_N = 10.0;
  bool compliance = true;              // retreat and approach
  bool approach = true;                // approach alone (false: Table 4's setup)
  std::string demo_path;               // "" = the bundled demo and pairs
  std::string pairs_path;              // "" = computed for the scene's person
  double skin_stiffness_N_m = -1;      // < 0: the scene's (PersonDesc)
  double skin_damping_N_s_m = -1;
  BedBathingPhysics physics = BedBathingPhysics::kFull;
  BedBathingPlanOptions plan;          // its tau_scale is replaced by tau_scale above
};

// Checks the numbers and names of `config`, naming each by `source.at(key)`
// ("line 3: driver.tau" in a script, "--tau" on the command line). Throws
// UserError "FILE: PLACE: what to fix". The Task calls it when it is built.
void ValidateBedBathingConfig(const BedBathingConfig& config, const ConfigSource& source);
// A "dmp_bed_bathing" driver block read into the config: every key's type,
// the keys a session excludes; the values are checked by the Task.
BedBathingConfig BedBathingConfigFromJson(const ScriptBlock& block);
// The driver block of `config` (absolute paths), {"type": "dmp_bed_bathing",
// ...}: what meta.json records of a `dmp run`.
std::string BedBathingDriverJson(const BedBathingConfig& config);

// The files a config names, each read once: the session (its demo and pairs),
// or the demonstration, the start/goal pairs and the zones. A file's error
// names the key or option that chose it ("(named by s.json: line 4: driver.demo)").
struct BedBathingInputs {
  std::optional<BedBathingSession> session;
  WipePairsFile pairs;   // the pairs file's (or the bundled) strokes and motions
  WipeDemo demo;
  std::vector<AvoidZone> zones;
};
BedBathingInputs LoadBedBathingInputs(const BedBathingConfig& config, const ConfigSource& source);

// What a bed-bathing run gives: the task's results (BedBathingTask::result())
// and the run's (RunBedBathing, RunBedBathingPlan).
struct BedBathingResult {
  // the task
  std::vector<MotionMetrics> motions;
  std::vector<BedBathingSample> samples;  // every control step
  BedBathingPhase phase = BedBathingPhase::kApproach;
  double tau_scale = 0;
  BedBathingPhysics physics = BedBathingPhysics::kFull;
  int markers_total = 0, markers_wiped = 0;
  double cumulative_reward = 0;
  double max_force_between_motions_N = 0;  // approach, settles, transitions
  // the run
  std::string arm;
  long physics_steps = 0;
  double sim_time_s = 0, wall_time_s = 0;  // wall: the stepping alone
  RunOutcome outcome;
  std::string dir;  // the recording ("" none)
  // the physics (issue 24)
  std::string stepper;       // who stepped: "joint_space" | "ode"
  SolverStats solver;        // the contact solves
  std::string solver_json;   // the same as SolverStatsJson writes it (what dmp run --json prints)
  std::string stepper_note;  // why ODE, when the scene's auto rule chose it ("" otherwise)
};
// The DMP panel's name for its preview's result.
using BedBathingPlanRun = BedBathingResult;

class BedBathingTask : public Task {
 public:
  // From a config: checks it (UserError naming `source`'s keys) and reads its
  // files now (a bad file fails before any run); learns the plan for the
  // scene's person on attach.
  BedBathingTask(BedBathingConfig config, ConfigSource source);
  // A plan and settings made elsewhere (the DMP panel's edited plan).
  BedBathingTask(BedBathingPlan plan, BedBathingSettings settings,
                 BedBathingPhysics physics = BedBathingPhysics::kFull);
  ~BedBathingTask() override;

  void adjustScene(SceneDesc& desc) const override;  // the arm pose and skin the config names
  void attach(Simulation& sim) override;
  void declareStreams(SimRecorder& recorder) override;
  void control(Simulation& sim, double t) override;
  void observe(const Simulation& sim) override;
  double duration() const override;
  bool endsByItself() const override { return true; }
  bool finished() const override;
  std::string failure() const override;
  std::string summaryJson() const override;  // BedBathingTaskSummaryJson(result())

  // The task's part of the result (valid after attach(); empty before).
  BedBathingResult result() const;
  // Valid after attach().
  BedBathingExecutor* executor() { return executor_.get(); }
  const BedBathingExecutor* executor() const { return executor_.get(); }
  double tauScale() const { return tau_scale_; }
  BedBathingPhysics physics() const { return physics_; }
  // The session the config named (read once, when the task was built), or null.
  const BedBathingSession* session() const;

 private:
  struct Inputs;
  std::unique_ptr<Inputs> inputs_;  // config mode: the config and its files
  std::unique_ptr<BedBathingPlan> plan_;  // plan mode
  BedBathingSettings settings_;
  double tau_scale_ = 2.0;
  BedBathingPhysics physics_ = BedBathingPhysics::kFull;
  std::unique_ptr<BedBathingExecutor> executor_;
  SimRecorder* recorder_ = nullptr;
  int reward_stream_ = -1;
};

// summary.json's "driver" of a bed-bathing run: {"motions": [...]
// (MotionMetricsToJson), "phase", "tau", "physics", "markers_wiped",
// "markers_total", "cumulative_reward", "max_force_between_motions_N"}.
std::string BedBathingTaskSummaryJson(const BedBathingResult& result);

// Registers "dmp_bed_bathing" with the replay driver registry (idempotent).
void RegisterBedBathingReplayDriver();
// Parses a driver block of that type (used by the registry).
std::unique_ptr<Task> MakeBedBathingReplayDriver(const ScriptBlock& block);

// ---- `teachbench dmp run`: a built-in script over the runner -------------------

// What the recording of a bed-bathing run holds, for `dmp run --out` and the
// DMP panel (the bundled assets/scripts/dmp_bed_bathing.json records the same):
// time, joint positions and targets, the cloth's pose and the contact forces
// tool/robot <-> person every 10 physics steps, plus the task's streams.
inline constexpr int kBedBathingRecordEverySteps = 10;  // at 1 ms: every 10 ms
// The same 10 ms in steps of `timestep_s` (the preview physics steps coarser).
int BedBathingRecordEverySteps(double timestep_s);
std::vector<std::string> BedBathingRecordCategories();
SimRecorderOptions BedBathingRecorderOptions(const Simulation& sim);

struct BedBathingRunOptions : BedBathingConfig {
  std::string scene = "bed_bathing";   // name or path ("" with a session: the session's)
  Stepper stepper = Stepper::kAuto;    // `--stepper` (kAuto: the session's, else the scene's)
  std::string recording_dir;           // "" = no recording
  bool overwrite_recording = false;
};

// `teachbench dmp run`'s names for the config's keys (--tau, --force-limit, ...).
ConfigSource DmpRunSource();

// `dmp run --json`: {"motions": [...] (MotionMetricsToJson), "arm", "tau",
// "physics", "physics_steps", "sim_time_s", "wall_time_s" (the run alone,
// without start-up and learning), "markers_wiped", "markers_total",
// "max_force_between_motions_N", "stepper" ("joint_space" | "ode"), "solver"
// (the contact solves: {"solves", "unconverged", "worst_residual", ...})}.
std::string BedBathingRunResultToJson(const BedBathingResult& result);

// The one-run script `dmp run` executes, built in code (no JSON): the task
// made from `options` (checked and its files read here, once), the scene
// loaded once, and the recording layout above.
ReplayScript BedBathingRunScript(const BedBathingRunOptions& options, const ConfigSource& source = DmpRunSource());
// Runs it headless (RunScript). Throws UserError for bad inputs.
BedBathingResult RunBedBathing(const BedBathingRunOptions& options, const ReplayRunOptions& run_options = {},
                               const ConfigSource& source = DmpRunSource());
// The same for a task built already from `options` and `source` (`dmp
// sweep` builds every point's before the first runs).
BedBathingResult RunBedBathing(std::unique_ptr<BedBathingTask> task, const BedBathingRunOptions& options,
                               const ConfigSource& source, const ReplayRunOptions& run_options = {});

// One run of a plan made elsewhere (the DMP panel's live preview, tests):
// `scene` with the physics mode applied, the task through a TaskSession, no
// recording. `cancel` (may be null) stops it between steps (outcome kCancelled).
BedBathingResult RunBedBathingPlan(SceneDesc scene, const BedBathingPlan& plan, const BedBathingSettings& settings,
                                   BedBathingPhysics physics, const std::atomic<bool>* cancel = nullptr,
                                   const SimulationOptions& sim_options = {});

// The plan for `person`'s arm pose from the loaded inputs (no file read).
struct BedBathingRunSetup {
  BedBathingPlan plan;
  BedBathingSettings settings;
  double tau_scale = 2.0;
};
BedBathingRunSetup PrepareBedBathingRun(const BedBathingConfig& config, const BedBathingInputs& inputs,
                                        const PersonBody& person, bool flexed);

}  // namespace tb
