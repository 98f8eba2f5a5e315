#include "engine/workflows/ami/arm_retarget.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "engine/core/error.h"
#include "engine/model/kinematics.h"
#include "engine/model/urdf_loader.h"
#include "engine/scene/scene.h"
#include "engine/scene/simulation.h"
#include "engine/skeleton/calibration.h"

namespace tb {
namespace {

// Dof ancestors of `link`, root first.
std::vector<int> AncestorDofs(const RobotModel& m, int link) {
  std::vector<int> dofs;
  for (int l = link; l >= 0;) {
    const int j = m.links[size_t(l)].parent_joint;
    if (j < 0) break;
    if (m.joints[size_t(j)].dof >= 0) dofs.push_back(m.joints[size_t(j)].dof);
    l = m.joints[size_t(j)].parent_link;
  }
  std::reverse(dofs.begin(), dofs.end());
  return dofs;
}

// How far the origin of `link` is from the axis of dof `d` at `poses` (m):
// how much the joint moves it per radian (a prismatic joint: infinitely).
double Lever(const RobotModel& m, const std::vector<Eigen::Isometry3d>& poses, int d, int link) {
  const Joint& j = m.dofJoint(d);
  if (j.type == JointType::kPrismatic) return std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d& frame = poses[size_t(j.child_link)];  // the joint frame (child at q)
  const Eigen::Vector3d axis = (frame.linear() * j.axis).normalized();
  const Eigen::Vector3d r = poses[size_t(link)].translation() - frame.translation();
  return (r - r.dot(axis) * axis).norm();
}

double Lerp(double a, double b, double s) { return a + (b - a) * s; }

// A joint of the upper arm whose axis passes within this fraction of the
// upper arm's length of the elbow turns the arm about itself (Baxter's e0,
// 0.069 m off a 0.37 m upper arm; Zeno's elbow_theta, on it).
constexpr double kRollLever = 0.3;
// The arm's two points at once by damped least squares (Levenberg-Marquardt
// on the 6 residuals, the joints of both segments): elbow - shoulder = L1 u
// and wrist - shoulder = L1 u + L2 v, so a roll of the upper arm that nudges
// the elbow point (Baxter's e0) is accounted for in the same step. The
// Jacobians come from kinematics.h (pointJacobian); buffers are sized once.
class TwoPointIk {
 public:
  TwoPointIk(const RobotModel& m, const RobotArm& arm) : m_(m), arm_(arm) {
    for (int d : arm.upper_dofs) dofs_.push_back(d);
    for (int d : arm.lower_dofs)
      if (std::find(dofs_.begin(), dofs_.end(), d) == dofs_.end()) dofs_.push_back(d);
    const int n = m.numDofs(), k = int(dofs_.size());
    lower_ = lowerLimits(m);
    upper_ = upperLimits(m);
    js_.resize(6, n);
    je_.resize(6, n);
    jw_.resize(6, n);
    j_.resize(6, k);
    q_try_.resize(n);
  }

  // Moves q (the seed) to the pose whose upper arm points along u and
  // forearm along v (unit vectors); returns the residual (m). When the seed
  // ends above `restart_above` (at a limit or a local minimum), restarts
  // with the upper arm's roll set across its range (the elbow may have to
  // bend the other way round) and takes one that halves the residual.
  double solve(const Eigen::Vector3d& u, const Eigen::Vector3d& v, Eigen::VectorXd& q, double restart_above) {
    target_.head<3>() = arm_.upper_length_m * u;
    target_.tail<3>() = arm_.upper_length_m * u + arm_.lower_length_m * v;
    best_ = q;
    double best = descend(best_);
    for (int d : arm_.lower_dofs) {
      if (best <= restart_above) break;
      if (std::find(arm_.upper_dofs.begin(), arm_.upper_dofs.end(), d) == arm_.upper_dofs.end()) continue;
      const double lo = std::isfinite(lower_[d]) ? lower_[d] : -M_PI, hi = std::isfinite(upper_[d]) ? upper_[d] : M_PI;
      for (int k = 0; k < kRestarts && best > restart_above; ++k) {
        start_ = q;
        start_[d] = lo + (k + 0.5) * (hi - lo) / kRestarts;
        const double e = descend(start_);
        if (e < 0.5 * best) {  // clearly better: another branch, not the same pose
          best = e;
          best_ = start_;
        }
      }
    }
    q = best_;
    return best;
  }

  // The whole arm's configuration for one frame: descents from q and from
  // kGlobalStarts poses spread over the limits (a fixed sequence, so runs
  // repeat); the lowest residual wins, the nearest to q among equals.
  double solveGlobal(const Eigen::Vector3d& u, const Eigen::Vector3d& v, Eigen::VectorXd& q) {
    target_.head<3>() = arm_.upper_length_m * u;
    target_.tail<3>() = arm_.upper_length_m * u + arm_.lower_length_m * v;
    const Eigen::VectorXd seed = q;
    best_ = q;
    double best = descend(best_);
    uint64_t state = 0x9E3779B97F4A7C15ull;
    for (int k = 0; k < kGlobalStarts; ++k) {
      start_ = seed;
      for (int d : dofs_) {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        const double r = double(state >> 11) * 0x1.0p-53;
        const double lo = std::isfinite(lower_[d]) ? lower_[d] : -M_PI, hi = std::isfinite(upper_[d]) ? upper_[d] : M_PI;
        start_[d] = lo + r * (hi - lo);
      }
      const double e = descend(start_);
      const bool equal = std::abs(e - best) < 1e-6;
      if ((!equal && e < best) || (equal && (start_ - seed).norm() < (best_ - seed).norm())) {
        best = e;
        best_ = start_;
      }
    }
    q = best_;
    return best;
  }

 private:
  double descend(Eigen::VectorXd& q) {
    double err = residual(q, poses_);
    double lambda = 1e-3;
    for (int it = 0; it < kMaxIterations && err > kTolerance; ++it) {
      // d(e - s)/dq and d(w - s)/dq on the arm's dofs
      pointJacobian(m_, poses_, arm_.shoulder_link, Eigen::Vector3d::Zero(), js_);
      pointJacobian(m_, poses_, arm_.elbow_link, Eigen::Vector3d::Zero(), je_);
      pointJacobian(m_, poses_, arm_.wrist_link, Eigen::Vector3d::Zero(), jw_);
      for (size_t c = 0; c < dofs_.size(); ++c) {
        const int d = dofs_[c];
        j_.block<3, 1>(0, Eigen::Index(c)) = je_.block<3, 1>(0, d) - js_.block<3, 1>(0, d);
        j_.block<3, 1>(3, Eigen::Index(c)) = jw_.block<3, 1>(0, d) - js_.block<3, 1>(0, d);
      }
      bool improved = false;
      for (int tries = 0; tries < 12 && !improved; ++tries) {
        a_ = j_ * j_.transpose();
        a_.diagonal().array() += lambda * lambda;
        y_ = a_.ldlt().solve(r_);
        dq_ = j_.transpose() * y_;
        const double big = dq_.cwiseAbs().maxCoeff();
        if (big > kMaxStep) dq_ *= kMaxStep / big;
        q_try_ = q;
        for (size_t c = 0; c < dofs_.size(); ++c) {
          const int d = dofs_[c];
          q_try_[d] = std::clamp(q[d] + dq_[Eigen::Index(c)], lower_[d], upper_[d]);
        }
        const Eigen::Matrix<double, 6, 1> r_keep = r_;
        const double e_try = residual(q_try_, poses_try_);
        if (e_try < err) {
          q = q_try_;
          err = e_try;
          poses_.swap(poses_try_);
          lambda = std::max(1e-6, lambda * 0.3);
          improved = true;
        } else {
          r_ = r_keep;
          lambda *= 10.0;
        }
      }
      if (!improved) break;  // at a limit or a local minimum: the best found
    }
    return err;
  }

  // Fills poses and r_ = target - [e - s; w - s]; returns |r_|.
  double residual(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses) {
    forwardKinematics(m_, q, poses);
    const Eigen::Vector3d s = poses[size_t(arm_.shoulder_link)].translation();
    r_.head<3>() = target_.head<3>() - (poses[size_t(arm_.elbow_link)].translation() - s);
    r_.tail<3>() = target_.tail<3>() - (poses[size_t(arm_.wrist_link)].translation() - s);
    return r_.norm();
  }

  static constexpr int kMaxIterations = 100;
  static constexpr double kTolerance = 1e-7;  // m
  static constexpr double kMaxStep = 0.3;     // rad per iteration
  static constexpr int kRestarts = 8;
  static constexpr int kGlobalStarts = 32;

  const RobotModel& m_;
  const RobotArm& arm_;
  std::vector<int> dofs_;
  Eigen::VectorXd lower_, upper_, q_try_, dq_, y_, best_, start_;
  Eigen::MatrixXd js_, je_, jw_, j_;
  Eigen::Matrix<double, 6, 6> a_;
  Eigen::Matrix<double, 6, 1> target_, r_;
  std::vector<Eigen::Isometry3d> poses_, poses_try_;
};

}  // namespace

bool IsSkeletonPath(const std::string& path) {
  const std::string ext = ".skeleton";
  if (path.size() < ext.size()) return false;
  for (size_t i = 0; i < ext.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(path[path.size() - ext.size() + i])) != ext[i]) return false;
  return true;
}

RobotArm FindRobotArm(const RobotModel& m, const std::vector<std::string>& names,
                      const Eigen::Ref<const Eigen::VectorXd>& q0, const std::string& source,
                      const std::string& place) {
  if (names.size() != 3)
    ThrowUserError(source, place, "needs the arm's [shoulder, elbow, wrist] links to retarget a skeleton onto '" +
                                      m.name + "'");
  RobotArm arm;
  int* links[3] = {&arm.shoulder_link, &arm.elbow_link, &arm.wrist_link};
  for (int k = 0; k < 3; ++k) {
    *links[k] = m.linkIndex(names[size_t(k)]);
    if (*links[k] < 0) ThrowUserError(source, place, "no link '" + names[size_t(k)] + "' in robot '" + m.name + "'");
  }
  // Whether a joint moves a point is checked at q0 and at two poses inside
  // the limits, so a straight arm (an axis through the wrist) does not hide it.
  std::vector<std::vector<Eigen::Isometry3d>> probes(3);
  Eigen::VectorXd q = q0;
  forwardKinematics(m, q, probes[0]);
  for (int k = 1; k <= 2; ++k) {
    for (int d = 0; d < m.numDofs(); ++d) {
      const Joint& j = m.dofJoint(d);
      const double lo = std::isfinite(j.lower) ? j.lower : -3.0, hi = std::isfinite(j.upper) ? j.upper : 3.0;
      q[d] = lo + (k == 1 ? 0.37 : 0.71) * (hi - lo);
    }
    forwardKinematics(m, q, probes[size_t(k)]);
  }
  auto lever = [&](int d, int link) {
    double l = 0.0;
    for (const auto& poses : probes) l = std::max(l, Lever(m, poses, d, link));
    return l;
  };
  const double upper_length = (probes[0][size_t(arm.elbow_link)].translation() -
                               probes[0][size_t(arm.shoulder_link)].translation()).norm();
  std::vector<int> rolls;  // turn the upper arm about itself: they set the plane the elbow bends in
  for (int d : AncestorDofs(m, arm.elbow_link)) {
    const double l = lever(d, arm.elbow_link);
    if (l > 1e-6) arm.upper_dofs.push_back(d);
    if (l > 1e-6 && l < kRollLever * upper_length) rolls.push_back(d);
  }
  for (int d : AncestorDofs(m, arm.wrist_link)) {
    const bool upper = std::find(arm.upper_dofs.begin(), arm.upper_dofs.end(), d) != arm.upper_dofs.end();
    const bool roll = std::find(rolls.begin(), rolls.end(), d) != rolls.end();
    if ((!upper || roll) && lever(d, arm.wrist_link) > 1e-6) arm.lower_dofs.push_back(d);
  }
  std::vector<Eigen::Isometry3d>& poses = probes[0];
  if (arm.upper_dofs.empty())
    ThrowUserError(source, place, "no joint moves the elbow link '" + names[1] + "': is the chain shoulder, elbow, wrist?");
  if (arm.lower_dofs.empty())
    ThrowUserError(source, place, "no joint between '" + names[1] + "' and '" + names[2] +
                                      "' moves the wrist: is the chain shoulder, elbow, wrist?");
  const Eigen::Vector3d s = poses[size_t(arm.shoulder_link)].translation();
  const Eigen::Vector3d e = poses[size_t(arm.elbow_link)].translation();
  const Eigen::Vector3d w = poses[size_t(arm.wrist_link)].translation();
  arm.upper_length_m = (e - s).norm();
  arm.lower_length_m = (w - e).norm();
  if (arm.upper_length_m < 1e-4 || arm.lower_length_m < 1e-4)
    ThrowUserError(source, place, "the shoulder, elbow and wrist links must be apart (upper arm " +
                                      std::to_string(arm.upper_length_m) + " m, forearm " +
                                      std::to_string(arm.lower_length_m) + " m)");
  arm.right = s.y() < 0.0;
  return arm;
}

JointRecording RetargetSkeleton(const SkeletonClip& clip, const RobotModel& m, const RobotArm& arm,
                                const Eigen::Ref<const Eigen::VectorXd>& q0, const ArmRetargetOptions& o,
                                const std::string& source) {
  if (!o.side.empty() && o.side != "right" && o.side != "left")
    ThrowUserError(source, "arm", "expected right or left, got '" + o.side + "'");
  const bool right = o.side.empty() ? arm.right : o.side == "right";
  const int js = NtuIndex(right ? kNtuRightShoulder : kNtuLeftShoulder);
  const int je = NtuIndex(right ? kNtuRightElbow : kNtuLeftElbow);
  const int jw = NtuIndex(right ? kNtuRightWrist : kNtuLeftWrist);
  const int dofs = m.numDofs();

  // the arm's directions per usable frame
  std::vector<double> times;
  std::vector<Eigen::Vector3d> us, vs;
  SkeletonJoints calibrated;
  for (const SkeletonFrame& f : clip.frames) {
    if (CalibrateSkeleton(f.joints, calibrated) != CalibrationStatus::kOk) continue;
    const Eigen::Vector3d u = calibrated[size_t(je)] - calibrated[size_t(js)];
    const Eigen::Vector3d v = calibrated[size_t(jw)] - calibrated[size_t(je)];
    if (u.norm() < 1e-6 || v.norm() < 1e-6) continue;
    times.push_back(f.frame / o.frame_rate_hz);
    us.push_back(u.normalized());
    vs.push_back(v.normalized());
  }
  if (!(o.trim_s >= 0.0) || !std::isfinite(o.trim_s))
    ThrowUserError(source, "trim", "must be a number of seconds >= 0");
  if (o.trim_s > 0.0 && !times.empty()) {
    const double t0 = times.front() + o.trim_s, t1 = times.back() - o.trim_s;
    size_t keep = 0;
    for (size_t k = 0; k < times.size(); ++k) {
      if (times[k] < t0 - 1e-9 || times[k] > t1 + 1e-9) continue;
      times[keep] = times[k];
      us[keep] = us[k];
      vs[keep] = vs[k];
      ++keep;
    }
    times.resize(keep);
    us.resize(keep);
    vs.resize(keep);
  }
  // The arm's configuration (which way the elbow bends) is chosen at the
  // middle frame, where the motion is under way, by a global search; from there
  // each frame is seeded with its neighbour's answer, forwards then
  // backwards, without restarts, so the angles are continuous (a pose out of
  // reach is reached as near as the limits allow, never by a jump).
  TwoPointIk ik(m, arm);
  std::vector<Eigen::VectorXd> angles(times.size());
  const size_t pivot = times.size() / 2;
  const double kNever = std::numeric_limits<double>::infinity();
  auto sweep = [&](long from, long to, long step, Eigen::VectorXd q) {
    for (long k = from; k != to; k += step) {
      ik.solve(us[size_t(k)], vs[size_t(k)], q, kNever);
      angles[size_t(k)] = q;
    }
  };
  if (!times.empty()) {
    Eigen::VectorXd q = q0;
    clampToLimits(m, q);
    ik.solveGlobal(us[pivot], vs[pivot], q);
    angles[pivot] = q;
    sweep(long(pivot) + 1, long(times.size()), 1, q);
    sweep(long(pivot) - 1, -1, -1, q);
  }
  if (angles.size() < 2)
    ThrowUserError(source, "", std::to_string(angles.size()) +
                                   " usable frames (shoulder, elbow and wrist tracked, calibratable" +
                                   (o.trim_s > 0 ? ", after trimming " + std::to_string(o.trim_s) + " s at each end" : "") +
                                   "); need at least 2");

  JointRecording rec;
  rec.source = source;
  rec.sample_period_s = o.sample_period_s;
  rec.t0 = 0.0;
  for (int d = 0; d < dofs; ++d) rec.joints.push_back(m.dofJoint(d).name);
  const double span = times.back() - times.front();
  const int n = int(std::floor(span / o.sample_period_s + 1e-9)) + 1;
  rec.angles.resize(n, dofs);
  size_t k = 0;
  for (int i = 0; i < n; ++i) {
    const double t = times.front() + i * o.sample_period_s;
    while (k + 2 < times.size() && times[k + 1] < t) ++k;
    const double s = std::clamp((t - times[k]) / (times[k + 1] - times[k]), 0.0, 1.0);
    for (int d = 0; d < dofs; ++d) rec.angles(i, d) = Lerp(angles[k][d], angles[k + 1][d], s);
  }
  char note[200];
  std::snprintf(note, sizeof note,
                "%s arm of %zu skeleton frames retargeted onto '%s' (upper arm %.3f m, forearm %.3f m), "
                "resampled to %.0f ms",
                right ? "right" : "left", angles.size(), m.name.c_str(), arm.upper_length_m, arm.lower_length_m,
                o.sample_period_s * 1e3);
  rec.notes.push_back(note);
  return rec;
}

RetargetRobot MakeRetargetRobot(const RobotModel& model, const std::vector<std::string>& arm_links,
                                const Eigen::Ref<const Eigen::VectorXd>& q0, const std::string& scene) {
  RetargetRobot r;
  r.scene = scene;
  r.model = model;
  r.q0 = q0;
  clampToLimits(r.model, r.q0);
  r.arm = FindRobotArm(r.model, arm_links, r.q0, scene, "workflow.arm_links");
  return r;
}

RetargetRobot LoadRetargetRobot(const std::string& scene_name_or_path) {
  const std::string path = ResolveScenePath(scene_name_or_path);
  const SceneDesc desc = LoadScene(path);
  const RobotDesc* robot = nullptr;
  for (const RobotDesc& r : desc.robots)
    if (r.name == desc.workflow.robot || (desc.workflow.robot.empty() && !robot)) robot = &r;
  if (!robot) ThrowUserError(path, "robots", "no robot to retarget a skeleton onto");
  const RobotModel model = LoadUrdf(robot->urdf_path);
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(model.numDofs());
  for (const auto& [name, value] : robot->initial_joints) {
    const int j = model.jointIndex(name);
    if (j >= 0 && model.joints[size_t(j)].dof >= 0) q0[model.joints[size_t(j)].dof] = value;
  }
  RetargetRobot r = MakeRetargetRobot(model, desc.workflow.arm_links, q0, path);
  r.joint = desc.workflow.joint;
  return r;
}

JointRecording LoadAmiRecording(const std::string& path, const RetargetRobot* robot, const ArmRetargetOptions& o) {
  if (!IsSkeletonPath(path)) return LoadJointRecording(path, o.sample_period_s);
  if (!robot)
    ThrowUserError(path, "", "a skeleton clip becomes joint angles of a robot: name the scene (--scene zeno_ami)");
  const SkeletonClip clip = LoadSkeletonClip(path);
  return RetargetSkeleton(clip, robot->model, robot->arm, robot->q0, o, path);
}

DefaultMotion LoadAmiDefaultMotion(const std::string& path, const RetargetRobot* robot, const ArmRetargetOptions& o) {
  if (!IsSkeletonPath(path)) return LoadDefaultMotion(path);
  DefaultMotion d;
  d.samples = LoadAmiRecording(path, robot, o);
  return d;
}

int FindAmiRobot(const Simulation& sim, const std::string& task) {
  const SceneDesc& desc = sim.scene().desc();
  const std::string scene = desc.source_path.empty() ? std::string("scene") : desc.source_path;
  if (sim.numRobots() == 0) ThrowUserError(scene, "robots", task + " needs a robot (e.g. the zeno_ami scene)");
  const int robot = desc.workflow.robot.empty() ? 0 : sim.findRobot(desc.workflow.robot);
  if (robot < 0) ThrowUserError(scene, "workflow.robot", "no robot '" + desc.workflow.robot + "'");
  return robot;
}

}  // namespace tb
