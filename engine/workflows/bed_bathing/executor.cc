#include "engine/workflows/bed_bathing/executor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "engine/control/profiles.h"
#include "engine/core/error.h"

namespace tb {
namespace {

Eigen::Quaterniond quat(const Eigen::VectorXd& pose7) {
  return Eigen::Quaterniond(pose7[3], pose7[4], pose7[5], pose7[6]).normalized();
}

// The tracking IK: a few iterations per control step from the last solution.
IkOptions TrackingIk() {
  IkOptions io;
  io.damping = 0.005;
  io.max_iterations = 20;
  io.position_tolerance = 2e-4;
  io.orientation_tolerance = 0.003;
  io.max_step = 0.1;
  return io;
}

// The robot and tool link the settings name, else the scene's workflow block,
// else the first robot and its last link. Throws UserError naming the scene.
void BindRobot(const Simulation& sim, const BedBathingSettings& s, int* robot, int* tool_link) {
  const SceneDesc& desc = sim.scene().desc();
  const std::string& src = desc.source_path;
  if (sim.numRobots() == 0) ThrowUserError(src, "robots", "the bed-bathing task needs a robot with a tool in the scene");
  const std::string robot_name = !s.robot.empty() ? s.robot : desc.workflow.robot;
  *robot = robot_name.empty() ? 0 : sim.findRobot(robot_name);
  if (*robot < 0)
    ThrowUserError(src, s.robot.empty() ? "workflow.robot" : "robot", "no robot named '" + robot_name + "' in the scene");
  const SimRobot& r = sim.robot(*robot);
  const std::string link = !s.tool_link.empty() ? s.tool_link : desc.workflow.tool_link;
  *tool_link = link.empty() ? int(r.model.links.size()) - 1 : r.model.linkIndex(link);
  if (*tool_link < 0)
    ThrowUserError(src, s.tool_link.empty() ? "workflow.tool_link" : "tool_link",
                   "robot '" + r.desc.name + "' (" + r.desc.urdf_path + ") has no link named '" + link + "'");
}

}  // namespace

const char* bedBathingPhaseName(BedBathingPhase phase) {
  switch (phase) {
    case BedBathingPhase::kApproach: return "approach";
    case BedBathingPhase::kSettle: return "settle";
    case BedBathingPhase::kMotion: return "motion";
    case BedBathingPhase::kTransition: return "transition";
    case BedBathingPhase::kDone: return "done";
    case BedBathingPhase::kFailed: return "failed";
  }
  return "?";
}

int BedBathingControlEverySteps(const BedBathingSettings& s, double timestep) {
  const double n = std::round(s.control_period_s / timestep);
  return n >= 1 && n < 1e6 ? int(n) : 1;
}

double PlannedBedBathingDuration(const BedBathingPlan& plan, const BedBathingSettings& s, double timestep) {
  const double period = BedBathingControlEverySteps(s, timestep) * timestep;
  double d = s.approach_joint_time_s + s.approach_lift_m / s.approach_descent_speed_m_s;
  for (size_t m = 0; m < plan.size(); ++m) {
    d += s.settle_s + period;
    for (const BedBathingSegment& seg : plan[m].segments) d += seg.tau_s + period;
    if (m + 1 < plan.size()) {
      const double gap = (plan[m].segments.back().goal.head<3>() - plan[m + 1].segments[0].start.head<3>()).norm();
      d += std::max(0.6, gap / s.transition_speed_m_s) + period;
    }
  }
  return d;
}

BedBathingExecutor::BedBathingExecutor(Simulation& sim, BedBathingPlan plan, BedBathingSettings settings)
    : sim_(sim), plan_(std::move(plan)), settings_(std::move(settings)) {
  const std::string src = sim.scene().desc().source_path;
  if (plan_.empty() || plan_[0].segments.empty()) throw std::invalid_argument("BedBathingExecutor: empty plan");
  if (!sim.scene().desc().person.present) ThrowUserError(src, "person", "the bed-bathing task needs a person in the scene");
  BindRobot(sim, settings_, &robot_, &tool_link_);
  const SimRobot& r = sim.robot(robot_);
  world_robot_ = r.world_index;
  World& w = sim.world();
  timestep_ = w.options().timestep;
  control_every_ = BedBathingControlEverySteps(settings_, timestep_);
  tool_body_ = w.linkBody(world_robot_, tool_link_);
  const std::string& tool_name = r.model.links[size_t(tool_link_)].name;
  const auto group = r.desc.link_groups.find(tool_name);
  tool_group_ = w.groupId(group != r.desc.link_groups.end() ? group->second : r.desc.group);
  person_group_ = w.groupId(kPersonGroup);
  const PersonBody& person = sim.scene().person();
  upper_body_ = w.findBody(PersonBodyName(person.right_arm.upper_arm));
  fore_body_ = w.findBody(PersonBodyName(person.right_arm.forearm));
  const int n = r.model.numDofs();
  for (int d = 0; d < n; ++d) joint_names_.push_back(r.model.dofJoint(d).name);

  IkOptions io = TrackingIk();
  const Eigen::VectorXd q0 = w.q(world_robot_);
  tracker_ = std::make_unique<CartesianTracker>(r.model, tool_link_, r.desc.base_pose, io, q0);
  q_task_start_ = q0;
  action_ = Eigen::VectorXd::Zero(n);
  move_q_ = Eigen::VectorXd::Zero(n);
  move_qd_ = Eigen::VectorXd::Zero(n);

  const Link& tool = r.model.links[size_t(tool_link_)];
  Eigen::Vector3d cloth_size(0.09, 0.04, 0.005);
  if (!tool.collisions.empty() && tool.collisions[0].type == GeometryType::kBox) cloth_size = tool.collisions[0].size;
  proximity_ = std::make_unique<PersonProximity>(person, cloth_size);
  markers_ = WipingMarkers(person);

  // approach: IK for a pose above the first start (restarts allowed: one-off goal)
  const BedBathingSegment& first = plan_[0].segments[0];
  const Eigen::Vector3d start_p = first.start.head<3>();
  const Eigen::Quaterniond start_q = quat(first.start);
  const Eigen::Vector3d pre = start_p + settings_.approach_lift_m * Eigen::Vector3d::UnitZ();
  Eigen::VectorXd q_above = q0;
  {
    IkOptions once = io;
    once.max_iterations = 200;
    once.random_restarts = 16;
    once.max_step = 0.3;
    IkSolver solver(r.model, once);
    const Eigen::Isometry3d base_inv = r.desc.base_pose.inverse();
    IkTarget t;
    t.link = tool_link_;
    t.position = base_inv * pre;
    t.orientation = base_inv.linear() * start_q.toRotationMatrix();
    IkResult res = solver.solve(t, q_above);
    if (res.position_error > 0.01 || res.orientation_error > 0.05)
      fail("cannot reach the pose above the first start (IK error " + std::to_string(res.position_error) + " m)");
  }
  // keep the redundancy near that posture while tracking
  io.q_rest = q_above;
  io.rest_gain = 0.02;
  tracker_->setOptions(io);
  approach_move_ = JointMove(q0, q_above, settings_.approach_joint_time_s);
  path_from_ = pre;
  path_to_ = start_p;
  path_q_from_ = path_q_to_ = start_q;

  planned_duration_ = PlannedBedBathingDuration(plan_, settings_, timestep_);
  const double period = controlPeriod();
  samples_.reserve(size_t(planned_duration_ / period * 1.2) + 256);
  task_steps_.reserve(size_t(planned_duration_ / settings_.task_step_s * 1.2) + 64);
  events_.reserve(2 * plan_.size() + 2);
  metrics_.reserve(plan_.size());  // the accumulator points into it: never reallocated
  dmp_state_ = first.dmp.makeState();
}

BedBathingExecutor::~BedBathingExecutor() = default;

void BedBathingExecutor::preStep() {
  if (step_count_ % control_every_ == 0) control();
}

void BedBathingExecutor::postStep() { observe(); }

void BedBathingExecutor::fail(const std::string& why) {
  phase_ = BedBathingPhase::kFailed;
  failure_ = why;
}

Eigen::Isometry3d BedBathingExecutor::commandPose() const {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = hold_q_.toRotationMatrix();
  t.translation() = hold_p_;
  return t;
}

void BedBathingExecutor::track(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  tracker_->track(p, q, controlPeriod());
  sim_.world().setJointTargets(world_robot_, tracker_->q(), tracker_->qd());
}

void BedBathingExecutor::observe() {
  ++step_count_;
  const World& w = sim_.world();
  double total = 0, tool = 0, best = -1;
  bool contact = false;
  double zone_force = 0;
  const bool in_motion = phase_ == BedBathingPhase::kMotion;
  for (const Contact& c : w.contacts()) {
    const bool a_person = c.group_a == person_group_, b_person = c.group_b == person_group_;
    if (a_person == b_person) continue;
    const BodyId other = a_person ? c.body_b : c.body_a;
    if (w.bodyRobot(other) != world_robot_) continue;
    const double f = std::abs(c.normal_force);
    const bool is_tool = (a_person ? c.group_b : c.group_a) == tool_group_;
    contact = true;
    total += f;
    if (is_tool) tool += f;
    if (f > best) {
      best = f;
      // the normal points from b to a: moving a along it separates them
      acc_normal_ = a_person ? Eigen::Vector3d(-c.normal) : c.normal;
    }
    for (const AvoidZone& z : settings_.zones)
      if (InsideZone(z, c.position)) zone_force += f;
    if (in_motion && is_tool) {
      const BodyId person_body = a_person ? c.body_a : c.body_b;
      if (person_body == upper_body_) task_new_markers_ += markers_.wipe(MarkerLimb::kUpperArm, c.position);
      else if (person_body == fore_body_) task_new_markers_ += markers_.wipe(MarkerLimb::kForearm, c.position);
    }
  }
  if (best > acc_max_contact_force_) {
    acc_max_contact_force_ = best;
    last_normal_ = acc_normal_;
  }
  acc_force_ += total;
  acc_tool_force_ += tool;
  acc_contact_ = acc_contact_ || contact;
  ++acc_steps_;
  if (in_motion && !metrics_.empty()) motion_metrics_.addZoneForce(zone_force);
}

void BedBathingExecutor::pushSample(const BedBathingSample& s) {
  last_sample_ = s;
  if (samples_.size() < samples_.capacity()) samples_.push_back(s);
  if (on_sample) on_sample(s);
}

void BedBathingExecutor::pushEvent(const BedBathingEvent& e) {
  if (events_.size() < events_.capacity()) events_.push_back(e);
  if (on_event) on_event(e);
}

void BedBathingExecutor::beginMotion(int m) {
  motion_ = m;
  segment_ = 0;
  phase_ = BedBathingPhase::kSettle;
  phase_time_ = 0;
  offset_.setZero();
  hold_p_ = plan_[size_t(m)].segments[0].start.head<3>();
  hold_q_ = quat(plan_[size_t(m)].segments[0].start);
}

void BedBathingExecutor::startSegment() {
  const BedBathingSegment& s = plan_[size_t(motion_)].segments[size_t(segment_)];
  s.dmp.reset(dmp_state_, s.start, s.goal, s.tau_s);
  phase_time_ = 0;
}

void BedBathingExecutor::endMotion() {
  metrics_.back().wiped_percent = markers_.wipedPercent();
  pushEvent({sim_.world().time(), motion_, false});
  if (motion_ + 1 < int(plan_.size())) {
    phase_ = BedBathingPhase::kTransition;
    phase_time_ = 0;
    path_from_ = hold_p_;
    path_q_from_ = hold_q_;
    const Eigen::VectorXd& next = plan_[size_t(motion_ + 1)].segments[0].start;
    path_to_ = next.head<3>();
    path_q_to_ = quat(next);
    path_duration_ = std::max(0.6, (path_to_ - path_from_).norm() / settings_.transition_speed_m_s);
    path_lift_ = settings_.transition_lift_m;
    offset_.setZero();
    lift_ = 0;
  } else {
    phase_ = BedBathingPhase::kDone;
  }
}

void BedBathingExecutor::taskStep() {
  const World& w = sim_.world();
  BedBathingRewardInputs in;
  const ClosestResult cr = proximity_->closestToPerson(w.linkPose(world_robot_, tool_link_));
  in.tool_person_distance_m = cr.which >= 0 ? cr.result.distance : 0.0;
  const Eigen::VectorXd& q_cmd = tracker_->q();
  action_ = ((q_cmd - q_task_start_) / settings_.action_scale_rad).cwiseMax(-1.0).cwiseMin(1.0);
  in.action_norm = action_.norm();
  q_task_start_ = q_cmd;
  in.new_markers = task_new_markers_;
  task_new_markers_ = 0;
  in.tool_speed_m_s = last_speed_;
  in.total_force_on_person_N = last_force_;
  in.tool_force_on_person_N = last_tool_force_;
  BedBathingTaskStep ts;
  ts.t = w.time();
  ts.motion = motion_;
  ts.terms = BedBathingReward(in, settings_.reward);
  ts.new_markers = in.new_markers;
  cumulative_reward_ += ts.terms.total;
  ts.cumulative = cumulative_reward_;
  motion_metrics_.addTaskStep(ts.terms.total, cumulative_reward_);
  if (task_steps_.size() < task_steps_.capacity()) task_steps_.push_back(ts);
  if (on_reward) on_reward(ts);
}

// What the last control period measured, as the sample this step reports.
BedBathingSample BedBathingExecutor::measure() {
  const World& w = sim_.world();
  const Eigen::Isometry3d tool_pose = w.linkPose(world_robot_, tool_link_);
  const Eigen::Vector3d p_meas = tool_pose.translation();
  last_force_ = acc_steps_ ? acc_force_ / acc_steps_ : 0.0;
  last_tool_force_ = acc_steps_ ? acc_tool_force_ / acc_steps_ : 0.0;
  last_speed_ = w.pointVelocity(tool_body_, p_meas).norm();

  BedBathingSample s;
  s.t = w.time();
  s.phase = phase_;
  s.motion = phase_ == BedBathingPhase::kMotion ? motion_ : -1;
  s.force_N = last_force_;
  s.tool_force_N = last_tool_force_;
  s.speed_m_s = last_speed_;
  s.contact = acc_contact_;
  s.actual = p_meas;
  s.actual_q = Eigen::Quaterniond(tool_pose.linear());
  return s;
}

// The period that just ended belonged to the running motion: its metrics and,
// every task step, the reward.
void BedBathingExecutor::updateMotionMetrics(const BedBathingSample& s) {
  const double period = controlPeriod();
  motion_metrics_.addSample(s.force_N, s.contact, s.speed_m_s, period, markers_.wipedPercent());
  task_clock_ += period;
  if (task_clock_ >= settings_.task_step_s - 1e-9) {
    taskStep();
    task_clock_ = 0;
  }
}

void BedBathingExecutor::control() {
  if (finished()) return;
  BedBathingSample s = measure();
  const bool had_samples = acc_steps_ > 0;
  acc_force_ = acc_tool_force_ = acc_max_contact_force_ = 0;
  acc_steps_ = 0;
  acc_contact_ = false;
  if (phase_ != BedBathingPhase::kMotion && had_samples) max_force_between_ = std::max(max_force_between_, last_force_);
  if (phase_ == BedBathingPhase::kMotion && had_samples) updateMotionMetrics(s);

  phase_time_ += controlPeriod();
  // the phase's command for the cloth (the last one held by default)
  Eigen::Vector3d p_cmd = hold_p_;
  Eigen::Quaterniond q_cmd = hold_q_;
  switch (phase_) {
    case BedBathingPhase::kApproach:
      if (controlApproach(s, p_cmd, q_cmd)) {  // the joint-space move sent its own targets
        pushSample(s);
        return;
      }
      break;
    case BedBathingPhase::kSettle: controlSettle(); break;
    case BedBathingPhase::kMotion: controlMotion(s, p_cmd, q_cmd); break;
    case BedBathingPhase::kTransition: controlTransition(p_cmd, q_cmd); break;
    case BedBathingPhase::kDone:
    case BedBathingPhase::kFailed: break;
  }
  track(p_cmd, q_cmd);
  s.commanded = p_cmd;
  s.offset = offset_;
  s.lift_m = lift_;
  s.ik_error_m = tracker_->lastPositionError();
  pushSample(s);
}

// Stage 0: a joint-space min-jerk move to the pose above the first start
// (returns true: no IK this step); stage 1: a straight descent onto it.
bool BedBathingExecutor::controlApproach(BedBathingSample& s, Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd) {
  if (approach_stage_ == 0) {
    approach_move_.evaluate(phase_time_, move_q_, move_qd_);
    tracker_->setCommand(move_q_, move_qd_);
    sim_.world().setJointTargets(world_robot_, tracker_->q(), tracker_->qd());
    s.commanded = path_from_;
    if (approach_move_.done(phase_time_)) {
      approach_stage_ = 1;
      phase_time_ = 0;
      path_duration_ = std::max(0.5, (path_to_ - path_from_).norm() / settings_.approach_descent_speed_m_s);
    }
    return true;
  }
  const double x = phase_time_ / path_duration_;
  p_cmd = path_from_ + (path_to_ - path_from_) * MinimumJerk(x);
  q_cmd = path_q_to_;
  hold_p_ = p_cmd;
  hold_q_ = q_cmd;
  if (x >= 1) beginMotion(0);
  return false;
}

void BedBathingExecutor::controlSettle() {
  if (phase_time_ < settings_.settle_s - 1e-9) return;
  phase_ = BedBathingPhase::kMotion;
  MotionMetrics mm;
  mm.name = plan_[size_t(motion_)].name;
  metrics_.push_back(mm);
  motion_metrics_.begin(&metrics_.back());
  task_clock_ = 0;
  task_new_markers_ = 0;
  q_task_start_ = tracker_->q();
  pushEvent({sim_.world().time(), motion_, true});
  segment_ = 0;
  startSegment();
}

void BedBathingExecutor::controlMotion(const BedBathingSample& s, Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd) {
  const double period = controlPeriod();
  const BedBathingMotion& motion = plan_[size_t(motion_)];
  const BedBathingSegment& seg = motion.segments[size_t(segment_)];
  // phase slow-down from the tracking error of the last command
  coupling_.tracking_error = (hold_p_ - s.actual).norm();
  coupling_.slowdown_gain = settings_.slowdown_gain_1_m2;
  // Compliance and avoid zones act on the running DMP through its coupling
  // term (an output offset), decided from the last period's measurements
  // and the DMP's position before this step.
  // avoid zones: lift while the nominal (un-lifted) cloth is over a zone
  const Eigen::Vector3d nominal = dmp_state_.position.x.head<3>() + offset_;
  const double target_lift = TargetZoneLift(settings_.zones, settings_.avoid, nominal, &lift_dir_);
  lift_ = StepZoneLift(settings_.avoid, lift_, target_lift, period);
  ComplianceMeasurement m;
  m.force_N = last_force_;
  m.contact = s.contact;
  m.normal = last_normal_;
  const bool lifted = !(lift_ < 1e-4 && target_lift <= 0);
  UpdateComplianceOffset(settings_.compliance, m, lifted, period, settings_.task_step_s, *proximity_, commandPose(),
                         offset_);
  coupling_.position_offset = offset_ + lift_ * lift_dir_;
  seg.dmp.step(dmp_state_, period, coupling_);
  p_cmd = dmp_state_.p;  // the DMP's output: its position plus the coupling offset
  LimitTouchSpeed(settings_.compliance, *proximity_, commandPose(), hold_p_, period, p_cmd, offset_);
  q_cmd = dmp_state_.q;
  hold_p_ = p_cmd;
  hold_q_ = q_cmd;
  if (phase_time_ >= seg.tau_s - 1e-9) {
    if (segment_ + 1 < int(motion.segments.size())) {
      ++segment_;
      startSegment();
    } else {
      endMotion();
    }
  }
}

// A straight move to the next motion's start, lifted by a sin^2 bump.
void BedBathingExecutor::controlTransition(Eigen::Vector3d& p_cmd, Eigen::Quaterniond& q_cmd) {
  const double x = phase_time_ / path_duration_;
  p_cmd = path_from_ + (path_to_ - path_from_) * MinimumJerk(x) + path_lift_ * Bump(x) * Eigen::Vector3d::UnitZ();
  q_cmd = path_q_from_.slerp(MinimumJerk(x), path_q_to_);
  hold_p_ = p_cmd;
  hold_q_ = q_cmd;
  if (x >= 1) beginMotion(motion_ + 1);
}

}  // namespace tb
