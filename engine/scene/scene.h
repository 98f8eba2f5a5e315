// The description of a scene as loaded from a scene file (versioned JSON):
// static or dynamic objects (primitives or meshes), robots named by URDF, an
// optional person lying on a bed, and the initial camera. Immutable once loaded.
#pragma once

#include <map>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/robot_model.h"
#include "engine/physics/stepper.h"

namespace tb {

inline constexpr int kSceneFormatVersion = 1;

struct CameraDesc {
  Eigen::Vector3d target = Eigen::Vector3d(0, 0, 0.5);  // m
  double distance = 3.0;                                  // m
  double yaw_deg = 45.0;     // about world z, 0 looks along +x
  double pitch_deg = 25.0;   // elevation above the horizon
  double fov_deg = 45.0;     // vertical field of view
};

struct ObjectDesc {
  std::string name;
  Geometry geometry;         // primitive or mesh, geometry.origin unused (pose below)
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  std::string group;         // contact group, defaults to the name
  bool dynamic = false;      // false: fixed in place
  double mass = 1.0;         // kg, when dynamic
};

struct RobotDesc {
  std::string name;
  std::string urdf_path;     // absolute
  Eigen::Isometry3d base_pose = Eigen::Isometry3d::Identity();
  std::map<std::string, double> initial_joints;   // joint name -> value (rad or m)
  std::map<std::string, std::string> link_groups; // link name -> contact group
  std::string group = "robot";                     // default contact group of its links
  // How the physics drives it; not read from scene files: a task sets it in
  // Task::adjustScene (the bed-bathing preview physics). See
  // RobotOptions::kinematic.
  struct Drive {
    bool kinematic = false;           // links follow the joint targets exactly
    std::string compliant_link;       // on a wrist ("" none; RobotOptions::compliant_link)
    double wrist_stiffness = 3000.0;  // N/m and N m/rad
    double wrist_damping = 40.0;      // N s/m and N m s/rad
    bool wrist_from_arm = false;         // the tool on a shadow of the servoed arm (RobotOptions)
    double wrist_gain_timestep = 0.001;  // s
    bool compliant_whole_group = false;  // the links fixed to the compliant one in its group join it
  } drive;
};

// A person lying supine on a bed (capsule limbs, adult 50th percentile).
struct PersonDesc {
  bool present = false;
  std::string arm_pose = "straight";  // right arm: "straight" beside the torso or "flexed" at the elbow
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // pelvis frame on the mattress
  // Soft tissue under a washcloth-sized contact: E ~ 15 kPa over ~13 cm^2 and
  // ~1 cm of tissue gives k = E A / t ~ 2 kN/m (a 10 N press sinks 5 mm).
  // 0 makes the person rigid. See World::setGroupCompliance.
  double skin_stiffness_N_m = 2000.0;
  double skin_damping_N_s_m = 20.0;
};

// The workflow a scene is made for: the GUI opens its tab, and its task binds
// to these names. All optional.
struct WorkflowDesc {
  std::string type;       // "bed_bathing", "teachme", "ami" ("" none)
  std::string robot;      // the robot the workflow drives ("" = the first robot)
  std::string tool_link;  // its tool link ("" = the workflow's default)
  std::string joint;      // the joint it drives (AMI: the adapted joint; "" = the workflow's default)
  // The arm's shoulder, elbow and wrist links (their origins), for retargeting
  // a person's skeleton onto the robot (AMI); empty when not given.
  std::vector<std::string> arm_links;
};

struct SceneDesc {
  int version = kSceneFormatVersion;
  std::string name;
  std::string source_path;
  CameraDesc camera;
  Eigen::Vector3d light_direction = Eigen::Vector3d(-0.4, -0.3, -1.0);  // towards the scene
  bool ground = true;  // a ground plane at z = 0 with a grid
  // "stepper": who steps the dynamics (WorldOptions::stepper): "auto" (joint
  // space when every dynamic body is a fixed-base robot's link), "joint_space"
  // (refused with the reason when the scene cannot), "ode".
  Stepper stepper = Stepper::kAuto;
  std::vector<ObjectDesc> objects;
  std::vector<RobotDesc> robots;
  PersonDesc person;
  WorkflowDesc workflow;
};

// The robot the scene's workflow drives: the one workflow.robot names, else
// the first; null when the scene has no robot.
const RobotDesc* WorkflowRobotDesc(const SceneDesc& desc);
RobotDesc* WorkflowRobotDesc(SceneDesc& desc);

// Loads and validates a scene file. Relative paths inside it (meshes, URDFs)
// are resolved against the scene file's folder, then the assets folder.
// Throws UserError "FILE: KEY: what to fix" on any problem.
SceneDesc LoadScene(const std::string& path);
SceneDesc ParseScene(const std::string& json_text, const std::string& source_path);

// The folder holding the bundled assets (TEACHBENCH_ASSETS env var, else the
// folder compiled in, else ./assets).
std::string AssetsDir();
// Resolves a scene name ("bed_bathing") or a path to a scene file path.
std::string ResolveScenePath(const std::string& name_or_path);
// ResolveScenePath, then throws UserError "PATH: scene file not found (give a
// path or a bundled scene name: see ASSETS/scenes)" when there is no file.
std::string CheckedScenePath(const std::string& name_or_path);

}  // namespace tb
