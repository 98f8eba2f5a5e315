#include "engine/workflows/bed_bathing/executor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/collision/distance.h"
#include "engine/core/error.h"
#include "engine/recording/recording_writer.h"
#include "engine/scene/scene.h"
#include "engine/workflows/bed_bathing/session.h"

namespace tb {
namespace {

double minimumJerk(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10 - 15 * x + 6 * x * x);
}
double minimumJerkRate(double x) {  // d/dx
  x = std::clamp(x, 0.0, 1.0);
  return 30 * x * x * (1 - x) * (1 - x);
}
// 0 -> 1 -> 0 over x in [0, 1] with zero slope at both ends: the cloth leaves
// and lands on the skin at zero vertical speed (sin(pi x) would land at
// pi * lift / T, 16 cm/s for a 3 cm lift over 0.6 s).
double bump(double x) {
  const double s = std::sin(M_PI * std::clamp(x, 0.0, 1.0));
  return s * s;
}
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Eigen::Quaterniond quat(const Eigen::VectorXd& pose7) {
  return Eigen::Quaterniond(pose7[3], pose7[4], pose7[5], pose7[6]).normalized();
}

Shape shapeOf(const Geometry& g) {
  switch (g.type) {
    case GeometryType::kSphere: return SphereShape(g.size.x());
    case GeometryType::kCapsule: return CapsuleShape(g.size.x(), g.size.y());
    case GeometryType::kCylinder: return CylinderShape(g.size.x(), g.size.y());
    default: return BoxShape(g.size);
  }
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

Eigen::Quaterniond SegmentAlignment(const Trajectory& part, const Eigen::VectorXd& start, const Eigen::VectorXd& goal) {
  if (part.samples() < 2) return Eigen::Quaterniond::Identity();
  const Eigen::Vector3d from = (part.positions.row(part.samples() - 1).head<3>() - part.positions.row(0).head<3>()).transpose();
  const Eigen::Vector3d to = goal.head<3>() - start.head<3>();
  // below 1 cm of travel the direction is noise: keep the demo as it is
  if (from.norm() < 0.01 || to.norm() < 0.01) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond::FromTwoVectors(from, to).normalized();
}

Trajectory RotateTrajectory(const Trajectory& part, const Eigen::Quaterniond& turn) {
  Trajectory out = part;
  if (part.samples() == 0) return out;
  const Eigen::Vector3d pivot = part.positions.row(0).head<3>().transpose();
  const Eigen::Matrix3d r = turn.toRotationMatrix();
  Eigen::Vector4d prev = part.positions.row(0).tail<4>().transpose();
  for (Eigen::Index k = 0; k < part.samples(); ++k) {
    const Eigen::Vector3d p = part.positions.row(k).head<3>().transpose();
    out.positions.row(k).head<3>() = (pivot + r * (p - pivot)).transpose();
    const Eigen::VectorXd row = part.positions.row(k).transpose();
    Eigen::Quaterniond q = turn * quat(row);  // world-frame turn of the cloth
    Eigen::Vector4d c(q.w(), q.x(), q.y(), q.z());
    if (c.dot(prev) < 0) c = -c;  // keep the demo's sign continuity
    prev = c;
    out.positions.row(k).tail<4>() = c.transpose();
  }
  return out;
}

BedBathingPlan MakeBedBathingPlan(const WipeDemo& demo, const std::vector<WipeMotionSpec>& motions,
                                  const BedBathingPlanOptions& options) {
  if (!(options.tau_scale > 0)) ThrowUserError("--tau", "", "expected a positive duration scale");
  std::map<std::string, PoseDmp> learned;
  BedBathingPlan plan;
  for (const WipeMotionSpec& m : motions) {
    BedBathingMotion motion;
    motion.name = m.name;
    for (const WipeSegmentSpec& s : m.segments) {
      // the DMP's forcing term is in world units, not scaled by (goal - start):
      // a demo part learned along one direction and run along another pushes
      // sideways off the limb (the flexed forearm runs 90 deg from the straight
      // demo's). Each segment learns from the demo turned onto its own pair.
      Trajectory part = SegmentDemo(demo, s);
      const Eigen::Quaterniond turn = options.align_demo ? SegmentAlignment(part, s.start, s.goal)
                                                         : Eigen::Quaterniond::Identity();
      const bool aligned = turn.angularDistance(Eigen::Quaterniond::Identity()) > 1e-9;
      if (aligned) part = RotateTrajectory(part, turn);
      const std::string key = s.stroke + "/" + s.part + (aligned ? "/" + std::to_string(plan.size()) : "");
      if (!learned.count(key)) {
        DmpLearnOptions lo = options.dmp;
        lo.source = "demonstration " + s.stroke + "/" + s.part;
        learned.emplace(key, LearnPoseDmp(part, lo, options.orientation));
      }
      BedBathingSegment seg;
      seg.stroke = s.stroke;
      seg.part = s.part;
      seg.dmp = learned.at(key);
      seg.start = s.start;
      seg.goal = s.goal;
      seg.tau_s = options.tau_scale * seg.dmp.tau();
      motion.segments.push_back(std::move(seg));
    }
    plan.push_back(std::move(motion));
  }
  return plan;
}

struct BedBathingExecutor::Queries {
  DistanceQuery query;
  int cloth = -1;
  std::vector<int> arm;     // shoulder, upper arm, forearm
  std::vector<int> person;  // every part
};

BedBathingExecutor::BedBathingExecutor(Simulation& sim, BedBathingPlan plan, BedBathingSettings settings)
    : sim_(sim), plan_(std::move(plan)), settings_(std::move(settings)) {
  const std::string src = sim.scene().desc().source_path;
  if (plan_.empty() || plan_[0].segments.empty()) throw std::invalid_argument("BedBathingExecutor: empty plan");
  if (!sim.scene().desc().person.present) ThrowUserError(src, "person", "the bed-bathing task needs a person in the scene");
  robot_ = sim.findRobot(settings_.robot);
  if (robot_ < 0) ThrowUserError(src, "robots", "no robot named '" + settings_.robot + "'");
  const SimRobot& r = sim.robot(robot_);
  world_robot_ = r.world_index;
  tool_link_ = r.model.linkIndex(settings_.tool_link);
  if (tool_link_ < 0)
    ThrowUserError(r.desc.urdf_path, "links", "no tool link named '" + settings_.tool_link + "'");
  World& w = sim.world();
  tool_body_ = w.linkBody(world_robot_, tool_link_);
  tool_group_ = w.groupId(settings_.tool_group);
  robot_group_ = w.groupId(r.desc.group);
  person_group_ = w.groupId("person");
  upper_body_ = w.findBody("person/right_upper_arm");
  fore_body_ = w.findBody("person/right_forearm");
  base_inv_ = r.desc.base_pose.inverse();
  const int n = r.model.numDofs();
  if (n > 8) ThrowUserError(r.desc.urdf_path, "joints", "the bed-bathing executor supports up to 8 joints");
  for (int d = 0; d < n; ++d) joint_names_.push_back(r.model.dofJoint(d).name);

  IkOptions io;
  io.damping = 0.005;
  io.max_iterations = 20;
  io.position_tolerance = 2e-4;
  io.orientation_tolerance = 0.003;
  io.max_step = 0.1;
  ik_ = std::make_unique<IkSolver>(r.model, io);
  ik_target_.link = tool_link_;
  q_cmd_ = w.q(world_robot_);
  q_prev_cmd_ = q_cmd_;
  qd_cmd_ = Eigen::VectorXd::Zero(n);
  q_task_start_ = q_cmd_;
  action_ = Eigen::VectorXd::Zero(n);

  // distance queries
  queries_ = std::make_unique<Queries>();
  const Link& tool = r.model.links[size_t(tool_link_)];
  Eigen::Vector3d cloth_size(0.09, 0.04, 0.005);
  if (!tool.collisions.empty() && tool.collisions[0].type == GeometryType::kBox) cloth_size = tool.collisions[0].size;
  queries_->cloth = queries_->query.add("cloth", BoxShape(cloth_size));
  for (const PersonPart& p : sim.scene().person().parts) {
    int id = queries_->query.add(p.name, shapeOf(p.geometry), p.geometry.origin);
    queries_->person.push_back(id);
    if (p.name == "right_shoulder" || p.name == "right_upper_arm" || p.name == "right_forearm")
      queries_->arm.push_back(id);
  }
  markers_ = WipingMarkers(sim.scene().person());

  // approach: IK for a pose above the first start (restarts allowed: one-off goal)
  const BedBathingSegment& first = plan_[0].segments[0];
  Eigen::Vector3d start_p = first.start.head<3>();
  Eigen::Quaterniond start_q = quat(first.start);
  Eigen::Vector3d pre = start_p + settings_.approach_lift_m * Eigen::Vector3d::UnitZ();
  {
    IkOptions once = io;
    once.max_iterations = 200;
    once.random_restarts = 16;
    once.max_step = 0.3;
    IkSolver solver(r.model, once);
    IkTarget t;
    t.link = tool_link_;
    t.position = base_inv_ * pre;
    t.orientation = base_inv_.linear() * start_q.toRotationMatrix();
    q_to_ = q_cmd_;
    IkResult res = solver.solve(t, q_to_);
    if (res.position_error > 0.01 || res.orientation_error > 0.05)
      fail("cannot reach the pose above the first start (IK error " + std::to_string(res.position_error) + " m)");
  }
  // keep the redundancy near that posture while tracking
  io.q_rest = q_to_;
  io.rest_gain = 0.02;
  ik_->setOptions(io);
  q_from_ = q_cmd_;
  path_from_ = pre;
  path_to_ = start_p;
  path_q_from_ = path_q_to_ = start_q;

  // planned duration, for buffer sizes and progress
  const double period = settings_.control_every_steps * w.options().timestep;
  planned_duration_ = settings_.approach_joint_time_s +
                      settings_.approach_lift_m / settings_.approach_descent_speed_m_s;
  for (size_t m = 0; m < plan_.size(); ++m) {
    planned_duration_ += settings_.settle_s + period;
    for (const BedBathingSegment& s : plan_[m].segments) planned_duration_ += s.tau_s + period;
    if (m + 1 < plan_.size()) {
      double d = (plan_[m].segments.back().goal.head<3>() - plan_[m + 1].segments[0].start.head<3>()).norm();
      planned_duration_ += std::max(0.6, d / settings_.transition_speed_m_s) + period;
    }
  }
  samples_.reserve(size_t(planned_duration_ / period * 1.2) + 256);
  task_steps_.reserve(size_t(planned_duration_ / settings_.task_step_s * 1.2) + 64);
  events_.reserve(2 * plan_.size() + 2);
  metrics_.reserve(plan_.size());
  dmp_state_ = first.dmp.makeState();

  hook_controller_ = sim.addController([this](Simulation&) {
    if (step_count_ % settings_.control_every_steps == 0) control();
  });
  hook_observer_ = sim.addObserver([this](Simulation&) { observe(); });
}

BedBathingExecutor::~BedBathingExecutor() {
  if (hook_controller_ >= 0) sim_.removeHook(hook_controller_);
  if (hook_observer_ >= 0) sim_.removeHook(hook_observer_);
}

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

Eigen::Vector3d BedBathingExecutor::toolPosition() const {
  return sim_.world().linkPose(world_robot_, tool_link_).translation();
}

bool BedBathingExecutor::solveIk(const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  const double period = settings_.control_every_steps * sim_.world().options().timestep;
  ik_target_.position = base_inv_ * p;
  ik_target_.orientation = base_inv_.linear() * q.toRotationMatrix();
  q_prev_cmd_ = q_cmd_;
  IkResult res = ik_->solve(ik_target_, q_cmd_);  // seeded with the last solution: joint continuity
  last_ik_error_ = res.position_error;
  qd_cmd_ = (q_cmd_ - q_prev_cmd_) / period;
  sim_.world().setJointTargets(world_robot_, q_cmd_, qd_cmd_);
  return res.success;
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
  if (in_motion && !metrics_.empty()) metrics_.back().zone_max_force_N = std::max(metrics_.back().zone_max_force_N, zone_force);
}

void BedBathingExecutor::pushSample(const BedBathingSample& s) {
  if (samples_.size() < samples_.capacity()) samples_.push_back(s);
  if (on_sample) on_sample(s);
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
  MotionMetrics& mm = metrics_.back();
  mm.wiped_percent = markers_.wipedPercent();
  BedBathingEvent e{sim_.world().time(), motion_, false};
  if (events_.size() < events_.capacity()) events_.push_back(e);
  if (on_event) on_event(e);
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
  queries_->query.setPose(queries_->cloth, w.linkPose(world_robot_, tool_link_));
  ClosestResult cr = queries_->query.closest(queries_->cloth, queries_->person);
  in.tool_person_distance_m = cr.which >= 0 ? cr.result.distance : 0.0;
  action_ = ((q_cmd_ - q_task_start_) / settings_.action_scale_rad).cwiseMax(-1.0).cwiseMin(1.0);
  in.action_norm = action_.norm();
  q_task_start_ = q_cmd_;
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
  MotionMetrics& mm = metrics_.back();
  mm.reward += ts.terms.total;
  mm.cumulative_reward = cumulative_reward_;
  mm.task_steps += 1;
  if (task_steps_.size() < task_steps_.capacity()) task_steps_.push_back(ts);
  if (on_reward) on_reward(ts);
}

void BedBathingExecutor::control() {
  if (finished()) return;
  World& w = sim_.world();
  const double period = settings_.control_every_steps * w.options().timestep;
  const double task_fraction = period / settings_.task_step_s;  // of the thesis's per-step moves

  // what the last control period measured
  const Eigen::Isometry3d tool_pose = w.linkPose(world_robot_, tool_link_);
  const Eigen::Vector3d p_meas = tool_pose.translation();
  last_force_ = acc_steps_ ? acc_force_ / acc_steps_ : 0.0;
  last_tool_force_ = acc_steps_ ? acc_tool_force_ / acc_steps_ : 0.0;
  const bool contact = acc_contact_;
  const Eigen::Vector3d normal = last_normal_;
  last_speed_ = w.pointVelocity(tool_body_, p_meas).norm();
  const bool had_samples = acc_steps_ > 0;
  acc_force_ = acc_tool_force_ = acc_max_contact_force_ = 0;
  acc_steps_ = 0;
  acc_contact_ = false;

  BedBathingSample s;
  s.t = w.time();
  s.phase = phase_;
  s.motion = phase_ == BedBathingPhase::kMotion ? motion_ : -1;
  s.force_N = last_force_;
  s.tool_force_N = last_tool_force_;
  s.speed_m_s = last_speed_;
  s.contact = contact;
  s.actual = p_meas;
  s.actual_q = Eigen::Quaterniond(tool_pose.linear());
  s.q = w.q(world_robot_);
  s.q_target = q_cmd_;

  if (phase_ != BedBathingPhase::kMotion && had_samples) max_force_between_ = std::max(max_force_between_, last_force_);
  // metrics of the running motion (the period that just ended belonged to it)
  if (phase_ == BedBathingPhase::kMotion && had_samples) {
    MotionMetrics& mm = metrics_.back();
    mm.samples += 1;
    motion_speed_sum_ += last_speed_;
    mm.mean_speed_cm_s = 100.0 * motion_speed_sum_ / mm.samples;
    if (contact) {
      mm.contact_samples += 1;
      motion_force_sum_ += last_force_;
      mm.mean_force_N = motion_force_sum_ / mm.contact_samples;
    }
    mm.max_force_N = std::max(mm.max_force_N, last_force_);
    mm.duration_s += period;
    mm.wiped_percent = markers_.wipedPercent();
    task_clock_ += period;
    if (task_clock_ >= settings_.task_step_s - 1e-9) {
      taskStep();
      task_clock_ = 0;
    }
  }

  phase_time_ += period;
  Eigen::Vector3d p_cmd = hold_p_;
  Eigen::Quaterniond q_cmd = hold_q_;
  switch (phase_) {
    case BedBathingPhase::kApproach: {
      if (approach_stage_ == 0) {
        const double x = phase_time_ / settings_.approach_joint_time_s;
        q_prev_cmd_ = q_cmd_;
        q_cmd_ = q_from_ + (q_to_ - q_from_) * minimumJerk(x);
        qd_cmd_ = (q_to_ - q_from_) * minimumJerkRate(x) / settings_.approach_joint_time_s;
        w.setJointTargets(world_robot_, q_cmd_, qd_cmd_);
        s.commanded = path_from_;
        if (x >= 1) {
          approach_stage_ = 1;
          phase_time_ = 0;
          path_duration_ = std::max(0.5, (path_to_ - path_from_).norm() / settings_.approach_descent_speed_m_s);
        }
        pushSample(s);
        return;
      }
      const double x = phase_time_ / path_duration_;
      p_cmd = path_from_ + (path_to_ - path_from_) * minimumJerk(x);
      q_cmd = path_q_to_;
      hold_p_ = p_cmd;
      hold_q_ = q_cmd;
      if (x >= 1) beginMotion(0);
      break;
    }
    case BedBathingPhase::kSettle: {
      if (phase_time_ >= settings_.settle_s - 1e-9) {
        phase_ = BedBathingPhase::kMotion;
        MotionMetrics mm;
        mm.name = plan_[size_t(motion_)].name;
        metrics_.push_back(mm);
        motion_force_sum_ = motion_speed_sum_ = 0;
        task_clock_ = 0;
        task_new_markers_ = 0;
        q_task_start_ = q_cmd_;
        BedBathingEvent e{w.time(), motion_, true};
        if (events_.size() < events_.capacity()) events_.push_back(e);
        if (on_event) on_event(e);
        segment_ = 0;
        startSegment();
      }
      break;
    }
    case BedBathingPhase::kMotion: {
      const BedBathingMotion& motion = plan_[size_t(motion_)];
      const BedBathingSegment& seg = motion.segments[size_t(segment_)];
      // phase slow-down from the tracking error of the last command
      coupling_.tracking_error = (hold_p_ - p_meas).norm();
      coupling_.slowdown_gain = settings_.slowdown_gain_1_m2;
      const ComplianceSettings& c = settings_.compliance;
      // Compliance and avoid zones act on the running DMP through its coupling
      // term (an output offset), decided from the last period's measurements
      // and the DMP's position before this step.
      // avoid zones: lift while the nominal (un-lifted) cloth is over a zone
      const Eigen::Vector3d nominal = dmp_state_.position.x.head<3>() + offset_;
      double target_lift = 0;
      for (const AvoidZone& z : settings_.zones) {
        const Eigen::Vector3d dir = settings_.avoid.along_normal ? z.normal : Eigen::Vector3d::UnitZ();
        Eigen::Vector3d r = nominal - z.center;
        r -= r.dot(dir) * dir;
        const double inner = z.radius_m + settings_.avoid.footprint_m;
        const double wgt = smoothstep(1.0 - (r.norm() - inner) / settings_.avoid.band_m);
        const double lift = wgt * z.strength * settings_.avoid.lift_height_m;
        if (lift > target_lift) {
          target_lift = lift;
          lift_dir_ = dir;
        }
      }
      if (target_lift > lift_) {
        lift_ = std::min(target_lift, lift_ + settings_.avoid.rise_speed_m_s * period);
      } else {
        const double v = std::clamp(settings_.avoid.descend_gain_1_s * lift_ + settings_.avoid.descend_min_m_s,
                                    0.0, settings_.avoid.descend_max_m_s);
        lift_ = std::max(target_lift, lift_ - v * period);
      }
      // compliance: the thesis's per-task-step moves, spread over the control steps
      if (c.retreat && last_force_ > c.force_limit_N) {
        offset_ += c.retreat_step_m * task_fraction * normal;
      } else if (c.approach && !contact && lift_ < 1e-4 && target_lift <= 0) {
        // gap of the command (the arm lags it by a few mm): the approach slows
        // down as the command reaches the skin, so the cloth arrives slowly
        queries_->query.setPose(queries_->cloth, commandPose());
        ClosestResult cr = queries_->query.closest(queries_->cloth, queries_->arm);
        if (cr.which >= 0) {
          Eigen::Vector3d to_arm = cr.result.distance > 1e-6 ? Eigen::Vector3d(cr.result.point_b - cr.result.point_a)
                                                             : Eigen::Vector3d(-cr.result.normal);
          const double gap = std::max(0.0, cr.result.distance);
          const double speed = std::min(c.approach_step_m / settings_.task_step_s,
                                        c.approach_gain_1_s * gap + c.approach_touch_m_s);
          if (to_arm.norm() > 1e-9) offset_ += speed * period * to_arm.normalized();
        }
      }
      if (offset_.norm() > c.max_offset_m) offset_ *= c.max_offset_m / offset_.norm();
      coupling_.position_offset = offset_ + lift_ * lift_dir_;
      seg.dmp.step(dmp_state_, period, coupling_);
      p_cmd = dmp_state_.p;  // the DMP's output: its position plus the coupling offset
      if (c.limit_touch_speed && (c.retreat || c.approach)) {
        queries_->query.setPose(queries_->cloth, commandPose());
        ClosestResult cr = queries_->query.closest(queries_->cloth, queries_->arm);
        if (cr.which >= 0 && cr.result.distance < c.touch_band_m) {
          const Eigen::Vector3d to_arm = -cr.result.normal;  // normal points from the arm to the cloth
          const double allowed = (c.approach_gain_1_s * std::max(0.0, cr.result.distance) + c.approach_touch_m_s) * period;
          const double toward = (p_cmd - hold_p_).dot(to_arm);
          if (toward > allowed) {
            offset_ -= (toward - allowed) * to_arm;
            p_cmd -= (toward - allowed) * to_arm;
          }
        }
      }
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
      break;
    }
    case BedBathingPhase::kTransition: {
      const double x = phase_time_ / path_duration_;
      p_cmd = path_from_ + (path_to_ - path_from_) * minimumJerk(x) +
              path_lift_ * bump(x) * Eigen::Vector3d::UnitZ();
      q_cmd = path_q_from_.slerp(minimumJerk(x), path_q_to_);
      hold_p_ = p_cmd;
      hold_q_ = q_cmd;
      if (x >= 1) beginMotion(motion_ + 1);
      break;
    }
    case BedBathingPhase::kDone:
    case BedBathingPhase::kFailed:
      break;
  }
  solveIk(p_cmd, q_cmd);
  s.commanded = p_cmd;
  s.offset = offset_;
  s.lift_m = lift_;
  s.ik_error_m = last_ik_error_;
  pushSample(s);
}

long BedBathingExecutor::runToEnd(double max_sim_s) {
  long n = 0;
  const double t_end = sim_.world().time() + max_sim_s;
  while (!finished() && sim_.world().time() < t_end) {
    if (sim_.step() == StepStatus::kDiverged) {
      fail("physics diverged: " + sim_.world().divergenceMessage());
      break;
    }
    ++n;
  }
  return n;
}

// ---- recording ---------------------------------------------------------------

const std::vector<std::string>& BedBathingRewardColumns() {
  static const std::vector<std::string> c = {"t",        "reward",   "cumulative_reward", "distance",
                                             "action",   "wiping",   "velocity",          "force_nontarget",
                                             "high_forces", "new_markers", "motion"};
  return c;
}

const std::vector<std::string>& BedBathingRewardUnits() {
  static const std::vector<std::string> u = {"s", "", "", "", "", "", "", "", "", "", ""};
  return u;
}

void BedBathingRewardRow(const BedBathingTaskStep& ts, double* r) {
  const double v[kBedBathingRewardColumns] = {ts.t,           ts.terms.total,          ts.cumulative,
                                              ts.terms.distance, ts.terms.action,      ts.terms.wiping,
                                              ts.terms.velocity, ts.terms.force_nontarget, ts.terms.high_forces,
                                              double(ts.new_markers), double(ts.motion)};
  std::copy(v, v + kBedBathingRewardColumns, r);
}

void BedBathingEventText(const BedBathingEvent& e, const BedBathingPlan& plan, char* text, size_t size) {
  const char* name = e.motion >= 0 && e.motion < int(plan.size()) ? plan[size_t(e.motion)].name.c_str() : "?";
  std::snprintf(text, size, "%s%s", e.start ? "motion started: " : "motion finished: ", name);
}

struct BedBathingRecorder::Impl {
  RecordingWriter writer;
  const BedBathingPlan* plan = nullptr;
  BedBathingExecutor* executor = nullptr;  // null when writing after the fact
  int s_time = -1, s_q = -1, s_qt = -1, s_pose = -1, s_force = -1, s_off = -1, s_rew = -1;
  bool closed = false;
  std::function<void(const BedBathingSample&)> prev_sample;
  std::function<void(const BedBathingTaskStep&)> prev_reward;
  std::function<void(const BedBathingEvent&)> prev_event;

  void open(const BedBathingExecutor& ex, const std::string& dir, const std::string& scene, bool overwrite,
            bool sync) {
    plan = &ex.plan();
    const double period = ex.settings().control_every_steps * ex.simulationTimestep();
    RecordingInfo info;
    info.scene = scene;
    info.rates_hz = {{"physics", 1.0 / ex.simulationTimestep()}, {"control", 1.0 / period},
                     {"task", 1.0 / ex.settings().task_step_s}};
    info.attributes = {{"workflow", "dmp_bed_bathing"},
                       {"tau_scale", ex.plan().empty() || ex.plan()[0].segments.empty() ? "" :
                            std::to_string(ex.plan()[0].segments[0].tau_s / ex.plan()[0].segments[0].dmp.tau())},
                       {"force_limit_N", std::to_string(ex.settings().compliance.force_limit_N)}};
    RecordingWriterOptions wo;
    wo.overwrite = overwrite;
    wo.sync_to_disk = sync;
    writer.create(dir, info, wo);
    const double rate = 1.0 / period;
    const std::vector<std::string>& joints = ex.jointNames();
    const std::vector<std::string> rad(joints.size(), "rad");
    s_time = writer.addStream("time", StreamKind::kTime, {"t"}, {"s"}, rate);
    s_q = writer.addStream("joint_positions", StreamKind::kJointPositions, joints, rad, rate);
    s_qt = writer.addStream("joint_targets", StreamKind::kJointTargets, joints, rad, rate);
    s_pose = writer.addStream("tool_pose", StreamKind::kLinkPoses, {"x", "y", "z", "qw", "qx", "qy", "qz"},
                              {"m", "m", "m", "", "", "", ""}, rate);
    s_force = writer.addStream("forces", StreamKind::kContactForces, {"total_on_person", "tool_on_person", "contact"},
                               {"N", "N", ""}, rate);
    s_off = writer.addStream("compliance", StreamKind::kCustom,
                             {"offset_x", "offset_y", "offset_z", "lift", "speed", "motion", "commanded_x",
                              "commanded_y", "commanded_z", "ik_error"},
                             {"m", "m", "m", "m", "m/s", "", "m", "m", "m", "m"}, rate);
    s_rew = writer.addStream("reward", StreamKind::kReward, BedBathingRewardColumns(), BedBathingRewardUnits(), 0.0);
    writer.start();
  }

  // all three allocate nothing: rows are fixed arrays, marker texts a stack buffer
  void sample(const BedBathingSample& s) {
    if (closed) return;
    const double t = s.t;
    writer.append(s_time, &t);
    writer.append(s_q, s.q.data());
    writer.append(s_qt, s.q_target.data());
    const double pose[7] = {s.actual.x(),     s.actual.y(),     s.actual.z(),    s.actual_q.w(),
                            s.actual_q.x(),   s.actual_q.y(),   s.actual_q.z()};
    writer.append(s_pose, pose);
    const double f[3] = {s.force_N, s.tool_force_N, s.contact ? 1.0 : 0.0};
    writer.append(s_force, f);
    const double o[10] = {s.offset.x(),    s.offset.y(),    s.offset.z(),    s.lift_m,       s.speed_m_s,
                          double(s.motion), s.commanded.x(), s.commanded.y(), s.commanded.z(), s.ik_error_m};
    writer.append(s_off, o);
  }
  void task(const BedBathingTaskStep& ts) {
    if (closed) return;
    double r[kBedBathingRewardColumns];
    BedBathingRewardRow(ts, r);
    writer.append(s_rew, r);
  }
  void event(const BedBathingEvent& e) {
    if (closed || e.motion < 0 || e.motion >= int(plan->size())) return;
    char text[256];
    BedBathingEventText(e, *plan, text, sizeof text);
    writer.mark(e.t, text);
  }
  void close() {
    if (closed) return;
    closed = true;
    writer.close();
  }
};

BedBathingRecorder::BedBathingRecorder(BedBathingExecutor& ex, const std::string& dir, const std::string& scene,
                                       bool overwrite)
    : impl_(std::make_unique<Impl>()) {
  impl_->open(ex, dir, scene, overwrite, /*sync=*/true);
  impl_->executor = &ex;
  Impl* m = impl_.get();
  m->prev_sample = std::move(ex.on_sample);
  m->prev_reward = std::move(ex.on_reward);
  m->prev_event = std::move(ex.on_event);
  ex.on_sample = [m](const BedBathingSample& s) {
    m->sample(s);
    if (m->prev_sample) m->prev_sample(s);
  };
  ex.on_reward = [m](const BedBathingTaskStep& ts) {
    m->task(ts);
    if (m->prev_reward) m->prev_reward(ts);
  };
  ex.on_event = [m](const BedBathingEvent& e) {
    m->event(e);
    if (m->prev_event) m->prev_event(e);
  };
}

BedBathingRecorder::~BedBathingRecorder() {
  try {
    close();
  } catch (...) {  // a failed final write leaves the recording incomplete, never a crash
  }
}

void BedBathingRecorder::close() {
  if (impl_->executor) {  // give the executor its hooks back
    impl_->executor->on_sample = std::move(impl_->prev_sample);
    impl_->executor->on_reward = std::move(impl_->prev_reward);
    impl_->executor->on_event = std::move(impl_->prev_event);
    impl_->executor = nullptr;
  }
  impl_->close();
}

void BedBathingRecorder::flush() {
  if (!impl_->closed) impl_->writer.flush();
}

const std::string& BedBathingRecorder::dir() const { return impl_->writer.dir(); }

void WriteBedBathingRecording(const BedBathingExecutor& ex, const std::string& dir, const std::string& scene,
                              bool overwrite) {
  BedBathingRecorder::Impl r;
  r.open(ex, dir, scene, overwrite, /*sync=*/false);
  size_t next_event = 0;
  const auto& events = ex.events();
  for (const BedBathingSample& s : ex.samples()) {
    while (next_event < events.size() && events[next_event].t <= s.t + 1e-12) r.event(events[next_event++]);
    r.sample(s);
  }
  while (next_event < events.size()) r.event(events[next_event++]);
  for (const BedBathingTaskStep& ts : ex.taskSteps()) r.task(ts);
  r.close();
}

// ---- whole run -----------------------------------------------------------------

BedBathingRunSetup PrepareBedBathingRun(const BedBathingRunOptions& o, const BedBathingSession* session,
                                        const PersonBody& person, bool flexed) {
  const WipePairsFile pairs = LoadWipePairs(o.pairs_path.empty() ? BundledWipePairsPath() : o.pairs_path);
  const WipeDemo demo = session ? LoadSessionDemo(*session)
                                : LoadWipeDemo(o.demo_path.empty() ? BundledWipeDemoPath() : o.demo_path, pairs);
  // a session's pairs; an explicit pairs file's; otherwise the four pairs
  // computed for this person (for the bundled scenes, the bundled file's)
  const std::vector<WipeMotionSpec> motions =
      session ? session->motions
              : !o.pairs_path.empty() ? (flexed ? pairs.flexed : pairs.straight) : MakeWipeMotions(person, flexed);
  BedBathingRunSetup setup;
  BedBathingPlanOptions po = o.plan;
  po.tau_scale = o.tau_scale;
  if (session) {
    setup.settings.zones = session->zones;
    setup.settings.compliance = session->compliance;
    po = session->plan;
  } else {
    setup.settings.zones = o.zones_path.empty() ? o.zones : LoadAvoidZones(o.zones_path);
    setup.settings.compliance.force_limit_N = o.force_limit_N;
    setup.settings.compliance.retreat = o.compliance;
    setup.settings.compliance.approach = o.compliance && o.approach;
  }
  setup.tau_scale = po.tau_scale;
  setup.plan = MakeBedBathingPlan(demo, motions, po);
  return setup;
}

BedBathingRunResult RunBedBathing(const BedBathingRunOptions& o) {
  std::unique_ptr<BedBathingSession> session;
  if (!o.session_path.empty()) session = std::make_unique<BedBathingSession>(LoadBedBathingSession(o.session_path));
  const std::string scene = !o.scene.empty() ? o.scene : session ? session->scene : "bed_bathing";
  SceneDesc desc = LoadScene(ResolveScenePath(scene));
  if (!o.arm.empty()) {
    if (o.arm != "straight" && o.arm != "flexed")
      ThrowUserError("--arm", "", "expected straight or flexed, got '" + o.arm + "'");
    desc.person.arm_pose = o.arm;
  }
  if (!desc.person.present) ThrowUserError(desc.source_path, "person", "the bed-bathing task needs a person");
  const bool flexed = desc.person.arm_pose == "flexed";
  if (!(o.force_limit_N > 0)) ThrowUserError("--force-limit", "", "expected a positive force (N)");
  if (o.skin_stiffness_N_m >= 0) desc.person.skin_stiffness_N_m = o.skin_stiffness_N_m;
  if (o.skin_damping_N_s_m >= 0) desc.person.skin_damping_N_s_m = o.skin_damping_N_s_m;
  if (desc.person.skin_stiffness_N_m == 0) desc.person.skin_damping_N_s_m = 0;
  SimulationOptions so;
  so.timestep = 0.001;
  Simulation sim(desc, so);

  BedBathingRunSetup setup = PrepareBedBathingRun(o, session.get(), sim.scene().person(), flexed);
  const double tau_scale = setup.tau_scale;
  BedBathingExecutor ex(sim, std::move(setup.plan), std::move(setup.settings));
  BedBathingRunResult result;
  std::unique_ptr<BedBathingRecorder> recorder;
  if (!o.recording_dir.empty())
    recorder = std::make_unique<BedBathingRecorder>(ex, o.recording_dir, desc.name, o.overwrite_recording);
  result.physics_steps = ex.runToEnd(ex.plannedDuration() * 2 + 10);
  if (recorder) recorder->close();
  result.motions = ex.metrics();
  result.arm = flexed ? "flexed" : "straight";
  result.tau_scale = tau_scale;
  result.sim_time_s = sim.world().time();
  result.markers_total = ex.markers().size();
  result.markers_wiped = ex.markers().wiped();
  result.max_force_between_motions_N = ex.maxForceBetweenMotions();
  result.failure = ex.failure();
  if (!ex.finished() && result.failure.empty()) result.failure = "did not finish within the time budget";
  return result;
}

std::string MotionMetricsToJson(const std::vector<MotionMetrics>& motions) {
  nlohmann::json list = nlohmann::json::array();
  for (const MotionMetrics& m : motions)
    list.push_back({{"name", m.name},
                    {"mean_force_N", m.mean_force_N},
                    {"max_force_N", m.max_force_N},
                    {"mean_speed_cm_s", m.mean_speed_cm_s},
                    {"reward", m.reward},
                    {"cumulative_reward", m.cumulative_reward},
                    {"wiped_percent", m.wiped_percent},
                    {"zone_max_force_N", m.zone_max_force_N}});
  return nlohmann::json({{"motions", list}}).dump(2);
}

std::string FormatMotionMetricsTable(const std::vector<MotionMetrics>& motions) {
  std::ostringstream out;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %10s %10s %12s %9s %11s %9s %11s\n", "motion", "mean F[N]", "max F[N]",
                "speed[cm/s]", "reward", "cumulative", "wiped[%]", "zone F[N]");
  out << line;
  for (const MotionMetrics& m : motions) {
    std::snprintf(line, sizeof line, "%-14s %10.2f %10.2f %12.2f %9.2f %11.2f %9.1f %11.2f\n", m.name.c_str(),
                  m.mean_force_N, m.max_force_N, m.mean_speed_cm_s, m.reward, m.cumulative_reward, m.wiped_percent,
                  m.zone_max_force_N);
    out << line;
  }
  return out.str();
}

}  // namespace tb
