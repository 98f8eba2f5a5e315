// The bed-bathing run's physics mode (full or preview) and how it sets up the
// scene's robot.
#pragma once

#include <string>

#include "engine/scene/scene.h"

namespace tb {

// How a bed-bathing run is simulated. kFull: the whole arm's dynamics (in
// joint coordinates, WorldOptions::joint_space: PD servos, contacts on every
// link). kPreview: the arm kinematic, its links at the IK solution exactly,
// the tool on a 6-D spring-damper wrist (RobotOptions::kinematic) against the
// same soft skin, with forces, markers and rewards computed as in the full
// mode; about twice as fast (2.5 ms steps), for the DMP panel's live
// re-simulation while a DMP is edited.
enum class BedBathingPhysics { kFull, kPreview };
const char* bedBathingPhysicsName(BedBathingPhysics physics);
// "full" | "preview"; throws UserError "FILE: PLACE: ..." otherwise.
BedBathingPhysics ParseBedBathingPhysics(const std::string& text, const std::string& file, const std::string& place);
// The preview's wrist: the Sawyer arm under its servos as felt at the cloth,
// a mass on a spring-damper (N/m and N m/rad, N s/m and N m s/rad, kg). Fitted
// to the full physics over both arms and tau 1.5, 2, 3 (the max and mean force
// of every motion; the issue note has the table): a stiffer or lighter wrist
// misses the full mode's contact peaks, a heavier one bounces.
inline constexpr double kPreviewWristStiffness = 4500.0;
inline constexpr double kPreviewWristDamping = 30.0;
inline constexpr double kPreviewWristMass = 5.0;  // kg
// The preview's physics step (s): 4 per 10 ms control step (the full physics
// steps at 1 ms). The forces per motion are the same at 1, 2 and 2.5 ms
// against the full physics; 5 ms moves them.
inline constexpr double kPreviewTimestep = 0.0025;
// Sets the drive of the scene's workflow robot for `physics` (kPreview: kinematic,
// its tool link on the wrist spring).
void ApplyBedBathingPhysics(BedBathingPhysics physics, SceneDesc& desc);

}  // namespace tb
