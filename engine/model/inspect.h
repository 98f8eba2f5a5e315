// The `teachbench inspect ROBOT.urdf [--q JSON]` output: a robot's joints and
// its link poses at given joint values, as JSON, for users and scripts.
#pragma once

#include <map>
#include <string>

#include <Eigen/Core>

#include "engine/model/robot_model.h"

namespace tb {

// {"robot": name,
//  "joints": [{"name", "type", "parent", "child", "axis": [x,y,z], "lower",
//              "upper", "effort", "velocity"}, ...],      (model order)
//  "links": {"link_name": {"position": [x,y,z], "quaternion": [w,x,y,z]}, ...}}
// type is "revolute" | "continuous" | "prismatic" | "fixed"; lower/upper are
// null for continuous and fixed joints. Link poses are in the URDF root frame
// at `q` (joints not named are 0). Indented by 2, ends with a newline.
// Throws UserError "--q: unknown joint ..." for a name that is not a movable joint.
std::string InspectJson(const RobotModel& model, const std::map<std::string, double>& q);

// Parses the --q option text, a JSON object {"joint_name": value, ...} (rad
// or m). Throws UserError "--q: ..." for bad JSON, a non-number value or a
// name that is not a movable joint of `model` (the message lists them).
std::map<std::string, double> ParseJointValuesJson(const RobotModel& model,
                                                   const std::string& json_text);

// Joint vector (size numDofs) from named values; unnamed joints are 0.
// Throws UserError "--q: unknown joint ..." like ParseJointValuesJson.
Eigen::VectorXd JointVectorFromMap(const RobotModel& model,
                                   const std::map<std::string, double>& q);

// "revolute", "continuous", "prismatic" or "fixed".
const char* JointTypeName(JointType type);

}  // namespace tb
