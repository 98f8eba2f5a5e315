// Executes learned wipe DMPs in the bed-bathing scene (seed 003 §5.2-5.4):
// every control step the DMP pose of the washcloth goes through damped IK to PD
// joint targets, with force compliance, avoid zones, wiping markers, the
// BedBathing reward and the thesis's per-motion metrics (Tables 4-6).
// Compliance (retreat / approach offset) and the avoid-zone lift act on the
// running DMP through its coupling term (PoseCoupling::position_offset), the
// tracking error through its phase slow-down.
//
// Rates: physics 1 ms (Simulation timestep). Control every 10 physics steps
// (100 Hz): the thesis fed one DMP sample per Assistive Gym step (0.1 s, PyBullet
// interpolating with its PD); ODE's PD servo needs denser targets, so we step the
// DMP at 10 ms and give the servo a velocity feed-forward. Reward, action and the
// compliance step sizes are per Assistive Gym task step of 0.1 s (an episode is
// 200 of them); compliance moves are spread over the ten control steps of a task
// step (0.5 cm per 0.1 s = 5 cm/s retreat, 1 cm per 0.1 s = 10 cm/s approach).
//
// tau: `tau_scale` multiplies the demonstrated duration of each DMP segment
// (tau = 2 runs a stroke in twice the demo's time at half its speed, the
// thesis's convention); the DMP's own tau is that duration in seconds.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/kinematics.h"
#include "engine/motion/dmp_pose.h"
#include "engine/scene/simulation.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/reward.h"
#include "engine/workflows/bed_bathing/wipe_demo.h"
#include "engine/workflows/bed_bathing/wiping_markers.h"

namespace tb {

// Force compliance (thesis §4.3, §5.3), all editable.
struct ComplianceSettings {
  bool retreat = true;           // force above the limit -> move away along the contact normal
  bool approach = true;          // no contact at all -> move towards the closest arm part
  double force_limit_N = 10.0;   // on the person, tool + robot
  double retreat_step_m = 0.005;   // per task step (0.1 s)
  double approach_step_m = 0.01;   // per task step
  // The approach slows down near the skin so touching it does not hit it:
  // speed = min(approach_step / task_step, gain * gap + touch speed), gap the
  // FCL distance cloth -> arm (without it a rigid arm sees a 50 N impact).
  double approach_gain_1_s = 5.0;
  double approach_touch_m_s = 0.01;
  // The same speed limit applied to the DMP's own path: the command never moves
  // towards the arm faster than gain * gap + touch speed (the excess goes into
  // the offset), so a path dipping into the arm or dropping onto the forearm at
  // the elbow lands softly instead of as an impact on a rigid limb.
  bool limit_touch_speed = true;
  double touch_band_m = 0.02;  // limit applies when the gap is below this
  double max_offset_m = 0.12;      // |accumulated offset| cap
};

// Avoid zones (thesis §5.4): over a zone the cloth lifts, and comes back down
// progressively after it.
struct AvoidSettings {
  double lift_height_m = 0.10;  // full lift (times the zone's strength)
  bool along_normal = false;    // lift along the zone's skin normal instead of world up
  // The lift starts when the cloth footprint (its half length, 4.5 cm) is within
  // `band_m` of the zone's edge and is full when it touches the edge (smoothstep).
  double footprint_m = 0.045;
  double band_m = 0.03;
  double rise_speed_m_s = 0.4;
  // Coming down: speed = min(max, gain * lift + min): fast when high, ~1 cm/s
  // when the cloth is about to touch again (no force spike).
  double descend_max_m_s = 0.15, descend_gain_1_s = 2.0, descend_min_m_s = 0.005;
};

struct BedBathingSettings {
  int control_every_steps = 10;    // physics steps per control step (1 ms each)
  double task_step_s = 0.1;        // reward / action / compliance step (Assistive Gym)
  ComplianceSettings compliance;
  AvoidSettings avoid;
  std::vector<AvoidZone> zones;
  BedBathingRewardWeights reward;
  double action_scale_rad = 0.05;  // Assistive Gym's action multiplier
  // Approach before the first motion: joint-space move to a pose this far above
  // the first start (world up), then a straight descent onto it.
  double approach_lift_m = 0.08;
  double approach_joint_time_s = 2.0;
  double approach_descent_speed_m_s = 0.05;
  // Between motions: a straight move lifted by a sin^2 bump (lands at zero speed).
  double transition_lift_m = 0.03;
  double transition_speed_m_s = 0.1;
  double settle_s = 0.3;  // hold at each motion's start before its DMP runs
  // DMP phase slow-down while the cloth lags the command: tau*ds = -alpha s /
  // (1 + gain * err^2), err in m (1e4: half speed at 1 cm). Off by default, as
  // in the thesis: a stalled phase lets the ROS-compatible forcing run away.
  double slowdown_gain_1_m2 = 0.0;
  std::string robot = "sawyer";
  std::string tool_link = "tool_cloth";
  std::string tool_group = "tool";
};

// One DMP of a motion with its run's start, goal and duration.
struct BedBathingSegment {
  std::string stroke, part;  // which demo part it was learned from
  PoseDmp dmp;
  Eigen::VectorXd start, goal;  // 7-vectors, world
  double tau_s = 1.0;
};
struct BedBathingMotion {
  std::string name;
  std::vector<BedBathingSegment> segments;
};
using BedBathingPlan = std::vector<BedBathingMotion>;

struct BedBathingPlanOptions {
  double tau_scale = 2.0;
  DmpLearnOptions dmp;
  OrientationMode orientation = OrientationMode::kQuaternion;
  // Turn each demo part onto its segment's start -> goal direction before
  // learning (see SegmentAlignment): the DMP's forcing term is in world units,
  // not rotation invariant, so the straight-arm forearm demo run along the
  // flexed forearm (80 deg off) leaves the limb by ~6 cm. Nearly a no-op
  // for the straight arm (the parts already run along their pairs to within a
  // few degrees). false: the thesis's plain split.
  bool align_demo = true;
};
// The minimal rotation taking the demo part's first -> last position onto
// start -> goal (7-vectors); identity when either is under 1 cm long.
Eigen::Quaterniond SegmentAlignment(const Trajectory& part, const Eigen::VectorXd& start, const Eigen::VectorXd& goal);
// `part` (t, x, y, z, qw, qx, qy, qz) turned by `turn` about its first position;
// orientations turned in the world frame.
Trajectory RotateTrajectory(const Trajectory& part, const Eigen::Quaterniond& turn);
// Learns one DMP per distinct (stroke, part) of `motions` from `demo` and sets
// each segment's start, goal and tau = tau_scale * its demo duration.
BedBathingPlan MakeBedBathingPlan(const WipeDemo& demo, const std::vector<WipeMotionSpec>& motions,
                                  const BedBathingPlanOptions& options);

// The thesis's per-motion features (Tables 4-6). Force samples are the mean of
// the per-physics-step total normal force person<->robot (tool included) over
// each 10 ms control step; a contact sample is one with any contact.
struct MotionMetrics {
  std::string name;
  double mean_force_N = 0;      // over contact samples
  double max_force_N = 0;       // largest sample
  double mean_speed_cm_s = 0;   // measured cloth speed, over all control steps of the motion
  double reward = 0;            // sum over the motion's task steps
  double cumulative_reward = 0;  // up to the end of this motion
  double wiped_percent = 0;     // markers wiped so far (cumulative), % of all
  double zone_max_force_N = 0;  // largest per-physics-step force of contacts inside avoid zones
  int samples = 0, contact_samples = 0, task_steps = 0;
  double duration_s = 0;
};

enum class BedBathingPhase { kApproach, kSettle, kMotion, kTransition, kDone, kFailed };
const char* bedBathingPhaseName(BedBathingPhase phase);

// One control step, for plots and recordings.
struct BedBathingSample {
  double t = 0;      // s, simulation time
  int motion = -1;   // index into the plan while in a motion, else -1
  BedBathingPhase phase = BedBathingPhase::kApproach;
  double force_N = 0, tool_force_N = 0;  // period means, on the person
  double speed_m_s = 0;
  bool contact = false;
  Eigen::Vector3d commanded = Eigen::Vector3d::Zero();  // IK target (m, world)
  Eigen::Vector3d actual = Eigen::Vector3d::Zero();     // measured cloth centre
  Eigen::Quaterniond actual_q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();     // compliance offset
  double lift_m = 0;
  double ik_error_m = 0;
  // joint positions and servo targets (rad), fixed storage: no allocation per sample
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1> q, q_target;
};

// One 0.1 s task step of a motion: its reward terms.
struct BedBathingTaskStep {
  double t = 0;
  int motion = -1;
  BedBathingRewardTerms terms;
  double cumulative = 0;
  int new_markers = 0;
};

// A motion switch (for recording markers).
struct BedBathingEvent {
  double t = 0;
  int motion = -1;
  bool start = true;  // started, else finished
};

class BedBathingExecutor {
 public:
  // Attaches to `sim` (controller + observer hooks) and starts with the approach.
  // The plan must have at least one motion. Throws UserError when the scene has
  // no person or no robot/tool of the configured names.
  BedBathingExecutor(Simulation& sim, BedBathingPlan plan, BedBathingSettings settings = {});
  ~BedBathingExecutor();  // detaches
  BedBathingExecutor(const BedBathingExecutor&) = delete;
  BedBathingExecutor& operator=(const BedBathingExecutor&) = delete;

  BedBathingPhase phase() const { return phase_; }
  bool finished() const { return phase_ == BedBathingPhase::kDone || phase_ == BedBathingPhase::kFailed; }
  const std::string& failure() const { return failure_; }
  int currentMotion() const { return motion_; }
  const BedBathingPlan& plan() const { return plan_; }
  // Settings may be edited between steps (force limit, compliance on/off, zones).
  BedBathingSettings& settings() { return settings_; }
  const BedBathingSettings& settings() const { return settings_; }

  // Metrics of the finished motions, then the running one (partial) if any.
  const std::vector<MotionMetrics>& metrics() const { return metrics_; }
  const std::vector<BedBathingSample>& samples() const { return samples_; }
  const std::vector<BedBathingTaskStep>& taskSteps() const { return task_steps_; }
  const std::vector<BedBathingEvent>& events() const { return events_; }
  Simulation& simulation() { return sim_; }
  double simulationTimestep() const { return sim_.world().options().timestep; }
  int robotIndex() const { return robot_; }
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  const WipingMarkers& markers() const { return markers_; }
  double cumulativeReward() const { return cumulative_reward_; }
  // Planned simulated time of the whole run (s), for sizing and progress.
  double plannedDuration() const { return planned_duration_; }
  const Eigen::Vector3d& lastContactNormal() const { return last_normal_; }
  // Largest 10 ms force sample on the person outside the motions (approach,
  // settles, transitions), which the thesis's metrics do not count.
  double maxForceBetweenMotions() const { return max_force_between_; }

  // Called after every control step / task step / motion switch (same thread as
  // Simulation::step; keep them allocation-free for a real-time loop).
  std::function<void(const BedBathingSample&)> on_sample;
  std::function<void(const BedBathingTaskStep&)> on_reward;
  std::function<void(const BedBathingEvent&)> on_event;

  // Forget the simulation without touching it (it was already destroyed, e.g.
  // a new scene replaced it); the destructor then leaves it alone.
  void abandon() { hook_controller_ = hook_observer_ = -1; }

  // Runs physics steps until finished (or max_sim_s of simulated time); returns steps.
  long runToEnd(double max_sim_s = 1e9);

 private:
  void control();
  void observe();
  void beginMotion(int m);
  void startSegment();
  void endMotion();
  void pushSample(const BedBathingSample& s);
  void taskStep();
  bool solveIk(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
  Eigen::Vector3d toolPosition() const;
  Eigen::Isometry3d commandPose() const;  // the last IK target (cloth), world
  void fail(const std::string& why);

  Simulation& sim_;
  BedBathingPlan plan_;
  BedBathingSettings settings_;
  int robot_ = -1, world_robot_ = -1, tool_link_ = -1;
  BodyId tool_body_ = -1;
  GroupId tool_group_ = -1, robot_group_ = -1, person_group_ = -1;
  BodyId upper_body_ = -1, fore_body_ = -1;
  std::unique_ptr<IkSolver> ik_;
  IkTarget ik_target_;
  Eigen::VectorXd q_cmd_, q_prev_cmd_, qd_cmd_, q_task_start_, action_;
  Eigen::Isometry3d base_inv_ = Eigen::Isometry3d::Identity();
  int hook_controller_ = -1, hook_observer_ = -1;

  // distance queries: cloth box vs the arm parts (approach rule), and vs every
  // person part (reward distance)
  struct Queries;
  std::unique_ptr<Queries> queries_;

  BedBathingPhase phase_ = BedBathingPhase::kApproach;
  std::string failure_;
  int motion_ = -1, segment_ = -1;
  long step_count_ = 0;
  double phase_time_ = 0;  // s in the current phase / segment
  PoseDmpState dmp_state_;
  PoseCoupling coupling_;
  // approach / transition path
  Eigen::VectorXd q_from_, q_to_;
  Eigen::Vector3d path_from_ = Eigen::Vector3d::Zero(), path_to_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond path_q_from_ = Eigen::Quaterniond::Identity(), path_q_to_ = Eigen::Quaterniond::Identity();
  double path_duration_ = 0, path_lift_ = 0;
  int approach_stage_ = 0;
  Eigen::Vector3d hold_p_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond hold_q_ = Eigen::Quaterniond::Identity();

  // compliance and avoid-zone state
  Eigen::Vector3d offset_ = Eigen::Vector3d::Zero();
  double lift_ = 0;
  Eigen::Vector3d lift_dir_ = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d last_normal_ = Eigen::Vector3d::UnitZ();

  // per control period accumulators (filled by observe())
  double acc_force_ = 0, acc_tool_force_ = 0, acc_max_contact_force_ = 0;
  int acc_steps_ = 0;
  bool acc_contact_ = false;
  Eigen::Vector3d acc_normal_ = Eigen::Vector3d::UnitZ();
  // per task step accumulators
  int task_new_markers_ = 0;
  double task_clock_ = 0;
  double last_force_ = 0, last_tool_force_ = 0, last_speed_ = 0;
  double last_ik_error_ = 0;

  WipingMarkers markers_;
  std::vector<MotionMetrics> metrics_;
  std::vector<BedBathingSample> samples_;
  std::vector<BedBathingTaskStep> task_steps_;
  std::vector<BedBathingEvent> events_;
  double cumulative_reward_ = 0;
  double motion_force_sum_ = 0, motion_speed_sum_ = 0;
  double planned_duration_ = 0;
  double max_force_between_ = 0;
  std::vector<std::string> joint_names_;
};

// Everything `teachbench dmp run` does, as options.
struct BedBathingRunOptions {
  // A DMP panel session (bed_bathing_session.h): its scene (unless `scene` is
  // set), demo, learning options, tau, compliance, start/goal pairs and zones
  // replace the fields below; empty: none.
  std::string session_path;
  std::string scene = "bed_bathing";   // name or path ("" with a session: the session's)
  std::string arm = "";                // "straight" | "flexed" | "" (the scene's)
  double tau_scale = 2.0;
  std::string zones_path;              // empty: no zones
  std::vector<AvoidZone> zones;        // used when zones_path is empty
  double force_limit_N = 10.0;
  bool compliance = true;              // retreat and approach
  bool approach = true;                // approach alone (false: Table 4's setup)
  std::string demo_path;               // empty: bundled demo and pairs
  std::string pairs_path;
  double skin_stiffness_N_m = -1;      // < 0: the scene's (PersonDesc)
  double skin_damping_N_s_m = -1;
  std::string recording_dir;           // empty: no recording
  bool overwrite_recording = false;
  BedBathingPlanOptions plan;          // tau_scale above wins
};

struct BedBathingRunResult {
  std::vector<MotionMetrics> motions;
  std::string arm;
  double tau_scale = 0;
  long physics_steps = 0;
  double sim_time_s = 0;
  int markers_total = 0, markers_wiped = 0;
  double max_force_between_motions_N = 0;  // approach, settles, transitions
  std::string failure;  // empty on success
};

struct BedBathingSession;  // bed_bathing_session.h

// What a run executes: the plan learned from the demo (or the session's) and
// the executor settings (zones, compliance) from the options or the session.
struct BedBathingRunSetup {
  BedBathingPlan plan;
  BedBathingSettings settings;
  double tau_scale = 2.0;
};
// Loads the demo, pairs and zones `options` (or `session`, may be null) name
// and learns the plan for `person`'s arm pose. Throws UserError for bad inputs.
BedBathingRunSetup PrepareBedBathingRun(const BedBathingRunOptions& options, const BedBathingSession* session,
                                        const PersonBody& person, bool flexed);

// Loads the scene (with the arm override), demo and pairs, learns, executes the
// four motions and (optionally) records. Throws UserError for bad inputs.
BedBathingRunResult RunBedBathing(const BedBathingRunOptions& options);

// The recording layout of a bed-bathing run (tb::RecordingWriter): time
// (100 Hz), joint_positions, joint_targets, tool_pose (cloth x y z qw qx qy
// qz), forces (total / tool on the person, N, contact flag), compliance
// (offset, lift, speed, motion index, commanded position, IK error), reward
// (10 Hz task steps: t, total, cumulative, the six terms, new markers, motion)
// and markers "motion started: NAME" / "motion finished: NAME".
//
// The reward stream's layout, shared by every writer of it: 11 columns (t,
// reward, cumulative_reward, the six reward terms, new_markers, motion), their
// units, one row of a task step, and a motion event's marker text.
inline constexpr int kBedBathingRewardColumns = 11;
const std::vector<std::string>& BedBathingRewardColumns();
const std::vector<std::string>& BedBathingRewardUnits();
void BedBathingRewardRow(const BedBathingTaskStep& step, double* row);  // no allocation
// "motion started: NAME" / "motion finished: NAME" into `text` (no allocation).
void BedBathingEventText(const BedBathingEvent& event, const BedBathingPlan& plan, char* text, size_t size);

// BedBathingRecorder streams a run while it executes: it hooks the executor's
// on_sample / on_reward / on_event (calling any hooks set before it) and the
// writer's background thread flushes every 0.5 s of simulated time, so a run
// killed midway leaves a readable recording marked incomplete. Construct it
// right after the executor, before the first step.
class BedBathingRecorder {
 public:
  // Throws UserError when the folder holds a recording (and !overwrite) or
  // cannot be written.
  BedBathingRecorder(BedBathingExecutor& executor, const std::string& dir, const std::string& scene, bool overwrite);
  ~BedBathingRecorder();  // closes (marks the recording complete)
  BedBathingRecorder(const BedBathingRecorder&) = delete;
  BedBathingRecorder& operator=(const BedBathingRecorder&) = delete;
  // Waits until everything recorded so far is in the files (the writer also
  // flushes by itself every 0.5 s of simulated time, without waiting).
  void flush();
  // Flushes and marks the recording complete; further samples are ignored.
  void close();
  const std::string& dir() const;

 private:
  friend void WriteBedBathingRecording(const BedBathingExecutor&, const std::string&, const std::string&, bool);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Writes a finished (or stopped) execution after the fact, same layout, from
// the executor's kept samples (the GUI's "save recording").
void WriteBedBathingRecording(const BedBathingExecutor& executor, const std::string& dir,
                              const std::string& scene, bool overwrite);

// {"motions": [{"name", "mean_force_N", "max_force_N", "mean_speed_cm_s", "reward",
// "cumulative_reward", "wiped_percent", "zone_max_force_N"}, ...]}
std::string MotionMetricsToJson(const std::vector<MotionMetrics>& motions);
// A fixed-width text table, one row per motion (plus a header).
std::string FormatMotionMetricsTable(const std::vector<MotionMetrics>& motions);

}  // namespace tb
