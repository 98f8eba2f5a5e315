// The constraint rows of one joint-space step, from our own structs (World
// fills them from ODE's collision and its robots; no ODE type here): a
// contact point's normal row (soft ERP/CFM, the surface layer, bounce) and
// two friction rows bounded by mu times the normal force (dContactApprox1,
// the directions of ODE's dPlaneSpace), and a joint's stop and Coulomb
// friction as one row (ODE's limit motor). The rows are dWorldStep's, in
// joint coordinates.
#pragma once

#include <cstdint>

#include <Eigen/Core>

#include "engine/physics/joint_space.h"

namespace tb {

// One contact point of the step. The normal points from b towards a.
struct JointSpaceContact {
  int body_a = -1, body_b = -1;  // forest bodies; -1: static or kinematic (not stepped here)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double depth = 0.0;                                    // m
  Eigen::Vector3d velocity_b = Eigen::Vector3d::Zero();  // a kinematic b's velocity at the point
  double soft_erp = 0.2, soft_cfm = 1e-5, mu = 0.8;      // the surface (ContactParams, compliance)
  double bounce = 0.0, bounce_vel = 0.01;                // restitution (0: none) and its threshold
  uint64_t key = 0;                                      // its name across steps (the warm start)
  // out (AddContactRows): the first of its rows and its friction directions
  int row = -1;
  Eigen::Vector3d tangent[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
};

// One joint in joint space: its position, range and teach friction.
struct JointSpaceLimit {
  int body = -1;  // the forest body (= dof) it moves
  double q = 0.0, lower = 0.0, upper = 0.0;  // rad or m; lower > upper: no range
  double friction = 0.0;                     // N m or N (teach mode's Coulomb friction)
  uint64_t key = 0;
};

// ODE's dPlaneSpace: two unit directions perpendicular to n and each other.
void PlaneSpace(const Eigen::Vector3d& n, Eigen::Vector3d* p, Eigen::Vector3d* q);

// Appends c's rows to js (after velocities()); false past js's row capacity.
bool AddContactRows(JointSpaceDynamics& js, JointSpaceContact& c, double h, double surface_layer, double friction_cfm);
// Appends the joint's row when it is at a stop or under friction (else
// nothing); false past the capacity.
bool AddLimitRow(JointSpaceDynamics& js, const JointSpaceLimit& l, double h, double erp, double cfm);
// The force on a at c (world) from the last solve's multipliers.
Eigen::Vector3d ContactForce(const JointSpaceDynamics& js, const JointSpaceContact& c);

}  // namespace tb
