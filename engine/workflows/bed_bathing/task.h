// The bed-bathing workflow's Task: the four bed-bathing wipe motions (RL for Robotic Assisted Tasks, n.d.,
// §5.2-5.4) as one run of the one runner. It learns the wipe DMPs from the
// demonstration for the scene's person (or takes a plan made elsewhere, as the
// DMP panel does), runs them with BedBathingExecutor and ends when the last
// motion finishes. Its recording adds a "bed_bathing" stream (per recorded
// step: the last control sample's force, speed and compliance state), a
// "reward" event stream (10 Hz task steps) and the motion markers;
// summaryJson() holds the metrics table.
//
// The replay-script driver "dmp_bed_bathing" builds it from its block, and
// `teachbench dmp run` is a built-in script over it (BedBathingRunScript):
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
#include <string>
#include <vector>

#include "engine/runner/runner.h"
#include "engine/runner/script.h"
#include "engine/runner/task.h"
#include "engine/workflows/bed_bathing/executor.h"
#include "engine/workflows/bed_bathing/physics.h"

namespace tb {

struct BedBathingSession;  // session.h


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

// Checks the numbers and names of `config`; `place(key)` names a key in the
// message ("driver.tau" in a script, "--tau" on the command line). Throws
// UserError "FILE: PLACE: what to fix".
void ValidateBedBathingConfig(const BedBathingConfig& config, const std::string& file,
                              const std::function<std::string(const std::string& key)>& place);
// The driver block of `config` (absolute paths), {"type": "dmp_bed_bathing", ...}.
std::string BedBathingDriverJson(const BedBathingConfig& config);

class BedBathingTask : public Task {
 public:
  // From a config: loads the demo, pairs, zones and session now (a bad file
  // fails before any run), learns the plan for the scene's person on attach.
  explicit BedBathingTask(BedBathingConfig config, std::string source = "");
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
  std::string summaryJson() const override;

  // Valid after attach().
  BedBathingExecutor* executor() { return executor_.get(); }
  const BedBathingExecutor* executor() const { return executor_.get(); }
  double tauScale() const { return tau_scale_; }
  BedBathingPhysics physics() const { return physics_; }

 private:
  struct Inputs;
  std::unique_ptr<Inputs> inputs_;  // config mode: demo, pairs, zones, session
  std::unique_ptr<BedBathingPlan> plan_;  // plan mode
  BedBathingSettings settings_;
  double tau_scale_ = 2.0;
  BedBathingPhysics physics_ = BedBathingPhysics::kFull;
  std::unique_ptr<BedBathingExecutor> executor_;
  SimRecorder* recorder_ = nullptr;
  int reward_stream_ = -1;
};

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

struct BedBathingRunResult {
  std::vector<MotionMetrics> motions;
  std::string arm;
  double tau_scale = 0;
  BedBathingPhysics physics = BedBathingPhysics::kFull;
  long physics_steps = 0;
  double sim_time_s = 0, wall_time_s = 0;
  int markers_total = 0, markers_wiped = 0;
  double max_force_between_motions_N = 0;  // approach, settles, transitions
  std::string failure;  // empty on success
  std::string dir;      // the recording ("" none)
  std::string stepper;       // who stepped: "joint_space" | "ode"
  std::string solver;        // the contact solver's counts (SolverStatsJson)
  std::string stepper_note;  // why ODE, when the scene's auto rule chose it ("" otherwise)
};

// `dmp run --json`: {"motions": [...] (MotionMetricsToJson), "arm", "tau",
// "physics", "physics_steps", "sim_time_s", "wall_time_s" (the run alone,
// without start-up and learning), "markers_wiped", "markers_total",
// "max_force_between_motions_N", "stepper" ("joint_space" | "ode"), "solver"
// (the contact solves: {"solves", "unconverged", "worst_residual", ...})}.
std::string BedBathingRunResultToJson(const BedBathingRunResult& result);

// The one-run script `dmp run` executes: the scene, the driver block of the
// options and the recording layout above.
ReplayScript BedBathingRunScript(const BedBathingRunOptions& options);
// Runs it headless (RunScript). Throws UserError for bad inputs.
BedBathingRunResult RunBedBathing(const BedBathingRunOptions& options, const ReplayRunOptions& run_options = {});

// One run of a plan made elsewhere (the DMP panel's live preview, tests):
// `scene` with the physics mode applied, the task through a TaskSession, no
// recording. `cancel` (may be null) stops it between steps.
struct BedBathingPlanRun {
  std::vector<MotionMetrics> motions;
  std::vector<BedBathingSample> samples;  // every control step
  double max_force_between_motions_N = 0;
  int markers_total = 0, markers_wiped = 0;
  double cumulative_reward = 0;
  long physics_steps = 0;
  double sim_time_s = 0, wall_time_s = 0;  // wall: the stepping alone
  bool cancelled = false;
  std::string failure;  // "" ok
  std::string stepper;  // who stepped: "joint_space" | "ode"
  SolverStats solver;   // the contact solves
};
BedBathingPlanRun RunBedBathingPlan(SceneDesc scene, const BedBathingPlan& plan, const BedBathingSettings& settings,
                                    BedBathingPhysics physics, const std::atomic<bool>* cancel = nullptr,
                                    const SimulationOptions& sim_options = {});

// Loads the demo, pairs and zones `config` (or `session`, may be null) names
// and learns the plan for `person`'s arm pose. Throws UserError for bad inputs.
struct BedBathingRunSetup {
  BedBathingPlan plan;
  BedBathingSettings settings;
  double tau_scale = 2.0;
};
BedBathingRunSetup PrepareBedBathingRun(const BedBathingConfig& config, const BedBathingSession* session,
                                        const PersonBody& person, bool flexed);

}  // namespace tb
