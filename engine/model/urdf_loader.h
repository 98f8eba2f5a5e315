// Loads a URDF file into a tb::RobotModel (links parent-before-child, joints,
// limits, inertials, visual and collision geometry, colours), resolving mesh
// paths. Every problem with the file is a one-line tb::UserError.
#pragma once

#include <string>

#include "engine/model/robot_model.h"

namespace tb {

// Reads and parses the URDF at `path`. Throws UserError "PATH: PLACE: WHAT"
// for a missing file, broken XML, an unsupported joint type (floating,
// planar), a joint naming an undefined link, incomplete inertials or
// geometry, an unknown package or a mesh file that does not exist.
RobotModel LoadUrdf(const std::string& path);

// Same, from XML text; `source_path` names the file in messages and is the
// base for relative mesh paths and the package folder walk.
RobotModel LoadUrdfFromString(const std::string& xml, const std::string& source_path);

}  // namespace tb
