#include "engine/runner/joint_trajectory_driver.h"

#include <algorithm>
#include <cmath>

#include "engine/core/error.h"

namespace tb {

std::unique_ptr<Task> MakeJointTrajectoryDriver(const ScriptBlock& b) {
  JointTrajectoryConfig c;
  c.file = b.file();
  c.robot = b.string("robot");
  c.csv_path = b.path("csv");
  c.sample_period_s = b.number("sample_period_ms", 22.0) * 1e-3;
  if (!(c.sample_period_s > 0) || c.sample_period_s > 10.0)
    ThrowUserError(b.file(), b.place("sample_period_ms"), "must be in (0, 10000] ms, e.g. 22");
  c.interpolate = b.boolean("interpolate", false);
  c.time_scale = b.number("time_scale", 1.0);
  if (!(c.time_scale > 0) || c.time_scale > 1000)
    ThrowUserError(b.file(), b.place("time_scale"), "must be in (0, 1000], e.g. 2 plays twice as slow");
  c.start_at_first_sample = b.boolean("start_at_first_sample", true);
  try {
    c.table = ReadCsv(c.csv_path);
  } catch (const UserError& e) {
    throw UserError(std::string(e.what()) + " (fix the trajectory CSV named by " + b.file() + ": " +
                    b.place("csv") + ")");
  }
  const CsvTable& t = c.table;
  if (t.names.empty() || (t.names[0] != "t" && t.names[0] != "time"))
    ThrowUserError(c.csv_path, "line 1", "the first column must be \"t\" (time in s), then one column per joint");
  if (t.names.size() < 2)
    ThrowUserError(c.csv_path, "line 1", "no joint columns; add one column per joint after \"t\"");
  if (t.data.rows() < 1) ThrowUserError(c.csv_path, "", "no data rows; add at least one row of t and joint values");
  for (Eigen::Index r = 1; r < t.data.rows(); ++r)
    if (!(t.data(r, 0) > t.data(r - 1, 0)))
      ThrowUserError(c.csv_path, "line " + std::to_string(t.row_lines[size_t(r)]),
                     "t must increase strictly from row to row");
  return std::make_unique<JointTrajectoryDriver>(std::move(c));
}

JointTrajectoryDriver::JointTrajectoryDriver(JointTrajectoryConfig config) : c_(std::move(config)) {}

double JointTrajectoryDriver::duration() const {
  const Eigen::MatrixXd& d = c_.table.data;
  return (d(d.rows() - 1, 0) - d(0, 0)) * c_.time_scale;
}

void JointTrajectoryDriver::attach(Simulation& sim) {
  robot_ = sim.findRobot(c_.robot);
  if (robot_ < 0) {
    std::string names;
    for (int i = 0; i < sim.numRobots(); ++i) names += (i ? ", " : "") + sim.robot(i).desc.name;
    ThrowUserError(c_.file, "driver.robot", "no robot '" + c_.robot + "' in the scene (robots: " + names + ")");
  }
  const SimRobot& r = sim.robot(robot_);
  world_index_ = r.world_index;
  const RobotModel& m = r.model;
  const int dofs = m.numDofs();
  const CsvTable& t = c_.table;
  const int cols = int(t.names.size()) - 1;
  // map CSV columns to dofs: by joint name (all of them), or positional when
  // no column names a joint and there is one column per dof
  std::vector<int> dof_of_col =
      MatchJointColumns(m, c_.robot, std::vector<std::string>(t.names.begin() + 1, t.names.end()), c_.csv_path,
                        t.header_line, 2);
  const bool by_name = cols > 0 && dof_of_col[0] >= 0;
  if (!by_name) {
    if (cols != dofs) {
      std::string joints;
      for (const Joint& j : m.joints)
        if (j.dof >= 0) joints += (joints.empty() ? "" : ",") + j.name;
      ThrowUserError(c_.csv_path, "line 1",
                     "columns after t must be joint names of '" + c_.robot + "' or exactly " +
                         std::to_string(dofs) + " values (one per dof); got " + std::to_string(cols) +
                         " columns; use the header t," + joints);
    }
    for (int k = 0; k < cols; ++k) dof_of_col[size_t(k)] = k;
  }
  // every value the servo will get, within its joint's limits (a 1e308 target
  // would otherwise saturate the servo and replay as "ok")
  for (Eigen::Index i = 0; i < t.data.rows(); ++i)
    for (int k = 0; k < cols; ++k) {
      const Joint& j = m.dofJoint(dof_of_col[size_t(k)]);
      const double v = t.data(i, k + 1);
      const double lo = j.type == JointType::kContinuous ? -1e4 : j.lower, hi = j.type == JointType::kContinuous ? 1e4 : j.upper;
      const double slack = 1e-6 * std::max(1.0, hi - lo);
      if (!std::isfinite(v) || v < lo - slack || v > hi + slack)
        ThrowUserError(c_.csv_path, "line " + std::to_string(t.row_lines[size_t(i)]) + ", column " + t.names[size_t(k + 1)],
                       std::to_string(v) + " is outside joint " + j.name + "'s limits [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "]");
    }
  const Eigen::VectorXd q0 = sim.world().q(world_index_);
  rows_.resize(t.data.rows(), dofs);
  times_.resize(size_t(t.data.rows()));
  for (Eigen::Index i = 0; i < t.data.rows(); ++i) {
    times_[size_t(i)] = t.data(i, 0) - t.data(0, 0);
    rows_.row(i) = q0.transpose();
    for (int k = 0; k < cols; ++k) rows_(i, dof_of_col[size_t(k)]) = t.data(i, k + 1);
  }
  current_.resize(dofs);
  next_.resize(dofs);
  target_.resize(dofs);
  target_qd_ = Eigen::VectorXd::Zero(dofs);
  last_sample_ = -1;
  if (c_.start_at_first_sample) sim.setJointPositions(robot_, rows_.row(0).transpose());
}

void JointTrajectoryDriver::evaluate(double t, Eigen::VectorXd* q) const {
  const double ct = t / c_.time_scale;
  if (ct <= times_.front()) {
    *q = rows_.row(0).transpose();
    return;
  }
  if (ct >= times_.back()) {
    *q = rows_.row(rows_.rows() - 1).transpose();
    return;
  }
  const size_t hi = size_t(std::upper_bound(times_.begin(), times_.end(), ct) - times_.begin());
  const size_t lo = hi - 1;
  const double a = (ct - times_[lo]) / (times_[hi] - times_[lo]);
  *q = (1.0 - a) * rows_.row(Eigen::Index(lo)).transpose() + a * rows_.row(Eigen::Index(hi)).transpose();
}

void JointTrajectoryDriver::control(Simulation& sim, double t) {
  // sample k covers [k P, (k+1) P); a tiny epsilon keeps k P itself in sample k
  const long k = long(std::floor(t / c_.sample_period_s + 1e-9));
  if (k != last_sample_) {
    evaluate(double(k) * c_.sample_period_s, &current_);
    evaluate(double(k + 1) * c_.sample_period_s, &next_);
    last_sample_ = k;
  }
  if (!c_.interpolate) {
    // zero-order hold: the servo keeps the last sample until the next one arrives
    sim.world().setJointTargets(world_index_, current_, target_qd_);
  } else {
    const double a = std::clamp((t - double(k) * c_.sample_period_s) / c_.sample_period_s, 0.0, 1.0);
    target_ = current_ + a * (next_ - current_);
    target_qd_ = (next_ - current_) / c_.sample_period_s;
    sim.world().setJointTargets(world_index_, target_, target_qd_);
  }
}

}  // namespace tb
