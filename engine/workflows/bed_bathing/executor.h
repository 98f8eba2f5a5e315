// Executes a bed-bathing plan (plan.h) on the scene's robot (RL for Robotic Assisted Tasks,
// n.d., §5.2-5.4): every control step the DMP pose of the washcloth goes
// through the Cartesian tracker (damped IK) to PD joint targets, with force
// compliance (compliance.h), avoid zones (avoid_zones.h), wiping markers, the
// BedBathing reward and the thesis's per-motion metrics (metrics.h). The
// executor is driven by its Task (task.h): preStep() before and postStep()
// after every physics step.
//
// Rates: physics 1 ms (Simulation timestep). Control every 10 physics steps
// (100 Hz): the thesis fed one DMP sample per Assistive Gym step (0.1 s, PyBullet
// interpolating with its PD); ODE's PD servo needs denser targets, so we step the
// DMP at 10 ms and give the servo a velocity feed-forward. Reward, action and the
// compliance step sizes are per Assistive Gym task step of 0.1 s (an episode is
// 200 of them); compliance moves are spread over the ten control steps of a task
// step (0.5 cm per 0.1 s = 5 cm/s retreat, 1 cm per 0.1 s = 10 cm/s approach).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/control/cartesian_tracker.h"
#include "engine/control/joint_move.h"
#include "engine/motion/dmp_pose.h"
#include "engine/scene/simulation.h"
#include "engine/workflows/bed_bathing/avoid_zones.h"
#include "engine/workflows/bed_bathing/compliance.h"
#include "engine/workflows/bed_bathing/metrics.h"
#include "engine/workflows/bed_bathing/plan.h"
#include "engine/workflows/bed_bathing/proximity.h"
#include "engine/workflows/bed_bathing/reward.h"
#include "engine/workflows/bed_bathing/wiping_markers.h"

namespace tb {

struct BedBathingSettings {
  // The control step (s): a whole number of physics steps, round(period / timestep)
  // (10 at the default 1 ms; the preview physics steps coarser).
  double control_period_s = 0.01;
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
  // The robot and its tool link: "" = the scene's workflow block ("robot",
  // "tool_link"), else the scene's first robot and its last link. The tool's
  // contact group is the tool link's group in the scene.
  std::string robot, tool_link;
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
  // Binds to `sim` and starts with the approach. The plan must have at least
  // one motion. Throws UserError when the scene has no person or no robot /
  // tool link of the configured names.
  BedBathingExecutor(Simulation& sim, BedBathingPlan plan, BedBathingSettings settings = {});
  ~BedBathingExecutor();
  BedBathingExecutor(const BedBathingExecutor&) = delete;
  BedBathingExecutor& operator=(const BedBathingExecutor&) = delete;

  // Before and after every physics step (its Task calls them).
  void preStep();
  void postStep();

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
  // The last control sample (held between control steps).
  const BedBathingSample& lastSample() const { return last_sample_; }
  double simulationTimestep() const { return timestep_; }
  double controlPeriod() const { return control_every_ * timestep_; }
  int controlEverySteps() const { return control_every_; }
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

 private:
  // control(): measure the last period, then one function per phase
  void control();
  BedBathingSample measure();
  void updateMotionMetrics(const BedBathingSample& s);
  bool controlApproach(BedBathingSample& s, Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd);
  void controlSettle();
  void controlMotion(const BedBathingSample& s, Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd);
  void controlTransition(Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd);
  void observe();
  void beginMotion(int m);
  void startSegment();
  void endMotion();
  void pushSample(const BedBathingSample& s);
  void pushEvent(const BedBathingEvent& e);
  void taskStep();
  void track(const Eigen::Vector3d& p, const Eigen::Quaterniond& q);
  Eigen::Isometry3d commandPose() const;  // the last IK target (cloth), world
  void fail(const std::string& why);

  Simulation& sim_;
  BedBathingPlan plan_;
  BedBathingSettings settings_;
  double timestep_ = 0.001;
  int control_every_ = 10;  // physics steps per control step
  int robot_ = -1, world_robot_ = -1, tool_link_ = -1;
  BodyId tool_body_ = -1;
  GroupId tool_group_ = -1, person_group_ = -1;
  BodyId upper_body_ = -1, fore_body_ = -1;
  std::unique_ptr<CartesianTracker> tracker_;
  Eigen::VectorXd q_task_start_, action_;
  std::unique_ptr<PersonProximity> proximity_;

  BedBathingPhase phase_ = BedBathingPhase::kApproach;
  std::string failure_;
  int motion_ = -1, segment_ = -1;
  long step_count_ = 0;
  double phase_time_ = 0;  // s in the current phase / segment
  PoseDmpState dmp_state_;
  PoseCoupling coupling_;
  // approach / transition path
  JointMove approach_move_;
  Eigen::VectorXd move_q_, move_qd_;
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

  WipingMarkers markers_;
  std::vector<MotionMetrics> metrics_;
  MotionMetricsAccumulator motion_metrics_;
  std::vector<BedBathingSample> samples_;
  BedBathingSample last_sample_;
  std::vector<BedBathingTaskStep> task_steps_;
  std::vector<BedBathingEvent> events_;
  double cumulative_reward_ = 0;
  double planned_duration_ = 0;
  double max_force_between_ = 0;
  std::vector<std::string> joint_names_;
};

// Physics steps per control step at `timestep_s`.
int BedBathingControlEverySteps(const BedBathingSettings& settings, double timestep_s);
// The planned simulated time (s) of running `plan` with `settings` at physics
// step `timestep_s`: the approach, each motion's settle and segments, the
// transitions between motions. Sizes the buffers and the runner's safety cap.
double PlannedBedBathingDuration(const BedBathingPlan& plan, const BedBathingSettings& settings, double timestep_s);

}  // namespace tb
