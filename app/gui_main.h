// The GUI main loop: a GLFW window driving the workbench.
#pragma once

#include <string>

namespace tb {
int RunGui(const std::string& scene_path, int width, int height);
}  // namespace tb
