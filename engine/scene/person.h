// A person lying supine on a bed, as capsule limbs with adult 50th-percentile
// sizes (right upper arm 0.279 m long, radius 0.043 m; forearm 0.257 m, radius
// 0.033 m). The head points along +x of the person frame, the face up (+z), so
// the right arm lies on the +y side. Parts are fixed in place.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/model/robot_model.h"
#include "engine/scene/scene.h"

namespace tb {

struct PersonPart {
  std::string name;          // e.g. "right_upper_arm"
  Geometry geometry;         // capsule/sphere/box; geometry.origin is the world pose
};

struct PersonBody {
  std::vector<PersonPart> parts;
  // Names in `parts` of the right arm's parts: the limb the bed-bathing task
  // washes and avoid zones are painted on.
  struct ArmParts {
    std::string shoulder = "right_shoulder", upper_arm = "right_upper_arm", forearm = "right_forearm",
                hand = "right_hand";
  } right_arm;
  // landmarks of the right arm in world coordinates (m)
  Eigen::Vector3d right_shoulder, right_elbow, right_wrist;
  double upper_arm_radius = 0.043, forearm_radius = 0.033;
  double upper_arm_length = 0.279, forearm_length = 0.257;
};

// The person's contact group in the physics world, and the prefix of its
// parts' body names ("person/right_forearm").
inline constexpr const char* kPersonGroup = "person";
std::string PersonBodyName(const std::string& part);
// The names of the person's parts (MakePerson's, the same for every pose):
// what an avoid zone's "part" may name.
const std::vector<std::string>& PersonPartNames();

// Mattress top height above the floor used by the bundled bed (m).
inline constexpr double kMattressTopZ = 0.55;

// Builds the person described by `desc` (desc.pose places the pelvis centre on
// the mattress surface).
PersonBody MakePerson(const PersonDesc& desc);

}  // namespace tb
