// A fixed-base robot as rigid bodies in joint coordinates, Pinocchio-style: a
// Multibody (the model, built once from a RobotModel: links merged into
// rigid groups by their fixed joints, each group's mass by GroupMass) and a
// MultibodyData (what a configuration computes), with free functions over
// the two: forward kinematics (model/kinematics' forwardKinematics, the one
// FK of the code), the joint-space mass matrix, the bias forces, a contact
// Jacobian row, and the default servo gains (the one gain formula). World's
// ODE bodies, its joint-space stepper and ServoedArm are all made from it,
// so there is one source for the inertias. Pure Eigen; no ODE type.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "engine/model/robot_model.h"
#include "engine/physics/joint_space.h"
#include "engine/physics/mass_props.h"

namespace tb {

struct Multibody {
  // One body per rigid group of links: the base group (link 0's; fixed, no
  // dof, body -1) and a body for each group that starts at a movable joint.
  struct Body {
    int link = -1;         // the group's root link (the joint's child)
    int dof = -1;          // the dof it moves on
    int parent = -1;       // the parent body (before this one), -1: the base
    bool revolute = true;  // else prismatic
    MassProps mass;        // in the root link's frame
  };
  RobotModel model;
  Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
  std::vector<int> group_root;               // per link: its group's root link (FixedJointGroups)
  std::vector<Eigen::Isometry3d> link_offset;  // per link: its frame in its group root's frame
  std::vector<MassProps> group_mass;         // per link that roots a group (the base's too): GroupMass
  std::vector<Body> bodies;
  std::vector<int> body_of_link;  // per link: the body carrying it, -1 the base
  std::vector<int> body_of_dof;   // per dof: its body, -1 for a dof whose group is not a body (none)

  // The robot at `base`: link groups (`own_group` starts a group of its own
  // even below a fixed joint: a compliant tool), masses with `min_body_mass`
  // for a massless group. Throws std::invalid_argument for a model without
  // links or a bad mass.
  static Multibody Build(const RobotModel& model, const Eigen::Isometry3d& base, double min_body_mass,
                         int own_group = -1);
  int numDofs() const { return model.numDofs(); }
  int numBodies() const { return int(bodies.size()); }
  // The bodies as a JointSpaceDynamics forest (masses and inertias set).
  JointSpaceDynamics forest() const;
};

struct MultibodyData {
  MultibodyData() = default;
  explicit MultibodyData(const Multibody& mb);
  std::vector<Eigen::Isometry3d> link_pose;  // world frame (base applied)
  JointSpaceDynamics js;                     // the forest at the configuration
  Eigen::VectorXd q, qd;                     // the configuration last placed (dof order)
  Eigen::MatrixXd mass_matrix;               // MassMatrix's result (dof order)
  Eigen::VectorXd bias;                      // BiasForces' result (dof order)
};

// Link poses at q (model/kinematics' forwardKinematics, then the base) and
// the forest's configuration (com, axes, joint axes and anchors per body).
void ForwardKinematics(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q);
// Places the forest's bodies from data.link_pose (after a ForwardKinematics
// or with link poses set by the caller).
void PlaceBodies(const Multibody& mb, MultibodyData& data);
// M(q), dof order (the forest's bodies are dofs one to one).
const Eigen::MatrixXd& MassMatrix(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q);
// The bias forces b(q, qd) = C(q, qd) qd + g(q) (what the joints must exert
// for qdd = 0; MuJoCo's qfrc_bias), dof order.
const Eigen::VectorXd& BiasForces(const Multibody& mb, MultibodyData& data, const Eigen::VectorXd& q,
                           const Eigen::VectorXd& qd, const Eigen::Vector3d& gravity);

// The default servo gains and the limits' caps, for an explicit PD servo
// stepped at `timestep`: kp = effort x kp_per_effort (default_kp when the
// effort is unlimited), kd critical for the distal subtree's inertia about
// the axis at q, both capped at 0.2 I / h^2 and 0.5 I / h for the child
// body alone (the explicit servo's stability); teach-mode damping stops the
// subtree within settle_time. Given kp / kd (size numDofs) replace the
// defaults.
struct ServoGains {
  Eigen::VectorXd kp, kd;           // the servo's
  Eigen::VectorXd teach_damping;    // teach mode's (never below the URDF damping)
  Eigen::VectorXd limit_kp, limit_kd;  // the caps (the soft-limit spring ODE's window needs)
};
struct GainRule {
  double timestep = 0.001;      // s
  double kp_per_effort = 20.0;  // 1/rad
  double default_kp = 100.0;
  double teach_settle_time = 0.2;  // s
  Eigen::VectorXd kp, kd;       // per dof; empty: the defaults
};
ServoGains DefaultServoGains(const Multibody& mb, const Eigen::VectorXd& q, const GainRule& rule);

}  // namespace tb
