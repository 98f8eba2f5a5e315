// The immutable description of a robot: links, joints, limits, inertials and
// geometry, as loaded from URDF. Nothing here changes while a simulation runs;
// joint values live in the caller's state (an Eigen::VectorXd of size num_dofs).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace tb {

enum class GeometryType { kBox, kCylinder, kSphere, kCapsule, kMesh };

// One visual or collision shape attached to a link.
struct Geometry {
  GeometryType type = GeometryType::kBox;
  // box: full extents (x, y, z); sphere: (radius, 0, 0);
  // cylinder and capsule: (radius, length, 0), axis along local z,
  // capsule length excludes the hemispherical caps.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_path;                       // absolute path after package:// resolution
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // in the link frame
  Eigen::Vector4f rgba{0.7f, 0.7f, 0.72f, 1.0f};
};

// Mass properties in the link frame.
struct Inertial {
  double mass = 0.0;                                      // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();          // m, in link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();      // kg m^2 about com, link-frame axes
};

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // child frame in parent frame at q=0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // unit, in the joint (child) frame
  double lower = 0.0, upper = 0.0;  // rad or m; continuous joints: -inf..inf
  double effort = 0.0;              // N m or N (0 = unlimited)
  double velocity = 0.0;            // rad/s or m/s (0 = unlimited)
  double damping = 0.0;
  int dof = -1;                     // index into q, -1 for fixed joints
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root link
  Inertial inertial;
  std::vector<Geometry> visuals;
  std::vector<Geometry> collisions;
};

// A robot as a tree. Links are stored parent-before-child (root first), so a
// forward pass over `links` computes every pose from already-known parents.
struct RobotModel {
  std::string name;
  std::string source_path;        // the URDF it came from, for messages
  std::vector<Link> links;
  std::vector<Joint> joints;
  std::vector<int> dof_joints;    // dof index -> joint index

  int numDofs() const { return static_cast<int>(dof_joints.size()); }
  int linkIndex(const std::string& link_name) const;    // -1 when absent
  int jointIndex(const std::string& joint_name) const;  // -1 when absent
  const Joint& dofJoint(int dof) const { return joints[dof_joints[dof]]; }
};

// The dof of each column of a joint table (a CSV's joint columns, `names`):
// either every name is a movable joint of `model` (its dofs), or none is (all
// -1: a table of another robot's joints, or values given by position). A mix
// is a misspelt or foreign joint: UserError "CSV: line L, column C ('right_j7'):
// robot 'sawyer' has no joint 'right_j7'; did you mean ...? (its joints not in
// the file: ...)", as is a name that is one edit from a joint while none match
// (a misspelling, not another robot). `first_column` is the 1-based column of
// names[0] in the file, `header_line` the header's line.
std::vector<int> MatchJointColumns(const RobotModel& model, const std::string& robot_name,
                                   const std::vector<std::string>& names, const std::string& csv, int header_line,
                                   int first_column);

}  // namespace tb
