// The "joint_trajectory" replay driver: plays a joint trajectory from a CSV
// (header "t" then joint names, or "t" plus one column per dof in order) by
// sending one sample every sample_period_ms to the robot's PD servo, as AMI
// does with 22 ms, held in between (or linearly interpolated per physics step
// with "interpolate": true). "time_scale" s > 0 slows the motion down: the CSV
// row at time t plays at simulation time s * t.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/core/csv.h"
#include "engine/runner/script.h"

namespace tb {

struct JointTrajectoryConfig {
  std::string file;              // the script (for error messages)
  std::string robot;             // robot name in the scene
  std::string csv_path;
  CsvTable table;                // column 0 "t" [s], strictly increasing
  double sample_period_s = 0.022;
  bool interpolate = false;
  double time_scale = 1.0;
  bool start_at_first_sample = true;  // teleport the robot to row 0 before the first step
};

class JointTrajectoryDriver : public Task {
 public:
  explicit JointTrajectoryDriver(JointTrajectoryConfig config);
  void attach(Simulation& sim) override;
  void control(Simulation& sim, double t) override;
  double duration() const override;

  // The trajectory at CSV-scaled time t [s] of the replay (clamped to the
  // ends, linear between rows), all dofs of the robot; valid after attach().
  void evaluate(double t, Eigen::VectorXd* q) const;
  int robot() const { return robot_; }

 private:
  JointTrajectoryConfig c_;
  int robot_ = -1, world_index_ = -1;
  std::vector<double> times_;  // s, shifted so the first row is at 0
  Eigen::MatrixXd rows_;       // rows x dofs (unspecified joints hold their initial value)
  long last_sample_ = -1;
  Eigen::VectorXd current_, next_, target_, target_qd_;
};

// Parses a driver block of type "joint_trajectory" (used by the registry).
std::unique_ptr<Task> MakeJointTrajectoryDriver(const ScriptBlock& block);

}  // namespace tb
