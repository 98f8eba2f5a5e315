// A fixed-base arm as World steps it when it is dynamic, built from the
// model alone: its link groups (fixed joints merged) as a JointSpaceDynamics
// forest, and the default servo gains World::addRobot gives it. World uses it
// for the preview physics' wrist (RobotOptions::wrist_from_arm): a shadow of
// the dynamic arm carries the compliant tool while the kinematic links stay
// at the targets. Pure Eigen; no ODE type.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/robot_model.h"
#include "engine/physics/joint_space.h"

namespace tb {

class ServoedArm {
 public:
  struct Gains {
    double kp_per_effort = 20.0;  // as RobotOptions
    double default_kp = 100.0;
    double min_body_mass = 0.01;   // kg
    double gain_timestep = 0.001;  // s: the step the default gains' stability caps are for
    Eigen::VectorXd kp, kd;        // per dof; empty: the defaults
  };

  ServoedArm() = default;
  // The arm `model` on a fixed base at `base`, its gains computed at q0 with
  // World::addRobot's formulas: kp = effort x kp_per_effort (default_kp when
  // unlimited), kd critical for the distal subtree about the axis, both capped
  // for the child body alone at gain_timestep. Throws std::invalid_argument
  // for a q0 of the wrong size or non-finite, or bad gains.
  ServoedArm(const RobotModel& model, const Eigen::Isometry3d& base, const Eigen::VectorXd& q0, const Gains& gains);

  const Eigen::VectorXd& kp() const { return kp_; }
  const Eigen::VectorXd& kd() const { return kd_; }            // the servo's
  const Eigen::VectorXd& damping() const { return damping_; }  // the URDF joint damping

  // The bodies as a forest (masses and inertias set, the configuration not):
  // body k starts at link bodyLink(k), has its com at bodyCom(k) in that
  // link's frame and moves on dof bodyDof(k); bodyOfLink(l) is the body
  // carrying link l (-1: the fixed base).
  const JointSpaceDynamics& forest() const { return forest_; }
  int bodyLink(int k) const { return body_link_[size_t(k)]; }
  const Eigen::Vector3d& bodyCom(int k) const { return body_com_[size_t(k)]; }
  int bodyDof(int k) const { return body_dof_[size_t(k)]; }
  int bodyOfLink(int link) const { return body_of_link_[size_t(link)]; }

 private:
  JointSpaceDynamics forest_;
  std::vector<int> body_link_, body_dof_, body_of_link_;
  std::vector<Eigen::Vector3d> body_com_;
  Eigen::VectorXd kp_, kd_, damping_;
};

}  // namespace tb
