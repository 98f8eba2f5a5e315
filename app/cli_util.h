// Small helpers shared by the command files.
#pragma once

#include <string>

namespace tb {

// Throws UserError naming --width/--height when outside 16..8192 px.
void CheckSize(int width, int height);
// Resolves a scene name or path; throws UserError when the file is missing.
std::string CheckedScenePath(const std::string& scene);
// Creates the folder that will hold `out`.
void EnsureParent(const std::string& out);

}  // namespace tb
