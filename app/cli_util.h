// Small helpers shared by the command files.
#pragma once

#include <string>

#include "engine/scene/scene.h"

namespace tb {

// Throws UserError naming --width/--height when outside 16..8192 px.
void CheckSize(int width, int height);
// CheckedScenePath (a scene name or path; UserError when the file is missing)
// is engine/scene/scene.h's.
// Creates the folder that will hold `out`.
void EnsureParent(const std::string& out);

}  // namespace tb
