// The bed-bathing run's physics mode (full or preview) and how it sets up the
// scene's robot.
#pragma once

#include <string>

#include "engine/scene/scene.h"

namespace tb {

// How a bed-bathing run is simulated. kFull: the whole arm's dynamics (in
// joint coordinates, WorldOptions::stepper auto: PD servos, contacts on every
// link). kPreview: the arm's links kinematic, at the IK solution exactly; the
// tool (its links in the tool's contact group) rides on a wrist that is the
// servoed arm itself: a shadow of the dynamic arm (the same link inertias,
// servo and gains; RobotOptions::wrist_from_arm) carries it against the same
// soft skin, with forces, markers and rewards computed as in the full mode.
// Only the tool collides, and the step is 2.5 ms with the servo implicit:
// about twice as fast as the full mode, with every motion's max and mean
// force within 15 % or 1 N of the full mode's (both arms, tau 1.5, 2, 3).
enum class BedBathingPhysics { kFull, kPreview };
const char* bedBathingPhysicsName(BedBathingPhysics physics);
// "full" | "preview"; throws UserError "FILE: PLACE: ..." otherwise.
BedBathingPhysics ParseBedBathingPhysics(const std::string& text, const std::string& file, const std::string& place);
// The full physics' step (s); the preview's wrist takes its servo gains at it.
inline constexpr double kFullPhysicsTimestep = 0.001;
// The preview's physics step (s): 4 per 10 ms control step. The forces per
// motion are within the bound at 2.5 ms and at 1 ms against the full physics
// (the implicit servo is what moves them: explicit at 1 ms they are the full
// mode's exactly).
inline constexpr double kPreviewTimestep = 0.0025;
// Where a scene makes the world step with ODE (a free body), the preview's
// tool hangs on a plain spring-damper instead (N/m and N m/rad, N s/m and
// N m s/rad); the forces are then only indicative.
inline constexpr double kPreviewFallbackWristStiffness = 4500.0;
inline constexpr double kPreviewFallbackWristDamping = 30.0;
// Sets the drive of the scene's workflow robot for `physics` (kPreview:
// kinematic, its tool on the arm wrist).
void ApplyBedBathingPhysics(BedBathingPhysics physics, SceneDesc& desc);

}  // namespace tb
